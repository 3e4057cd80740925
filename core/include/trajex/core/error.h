#pragma once

#include <stdexcept>
#include <string>

namespace trajex::core {

// The one error type for every problem a user caused: a file (with the 1-based line where there
// is one), an option, a JSON field, a value. The message names where, then what was expected:
//   "walk.bvh:12: expected 3 numbers after OFFSET, found 2"
//   "--sigma: expected a width with its unit, e.g. 0.1s or 6f, found '0.1'"
//   "scene.json: /characters/1/retarget/age: expected a number from 2 to 99"
// Algorithms that cannot know which option or file a value came from throw it with the message
// alone; the operations layer (trajex::ops) adds the context with `within`. Front ends show
// what() unchanged; the CLI exits with code 2. Anything else that escapes is a bug in trajex.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, long line, const std::string& message)
      : std::runtime_error(format(file, line, message)),
        file_(std::move(file)),
        line_(line),
        message_(message) {}
  // A mistake found where the option or file is not known (yet).
  explicit InputError(const std::string& message) : InputError("", 0, message) {}

  const std::string& file() const { return file_; }  // the file, option or field; may be empty
  long line() const { return line_; }                // 0 when the problem is not tied to one line
  const std::string& message() const { return message_; }
  bool hasContext() const { return !file_.empty(); }
  // The same error named after `where` when it has no context of its own.
  InputError within(const std::string& where) const {
    return hasContext() ? *this : InputError(where, 0, message_);
  }

 private:
  static std::string format(const std::string& file, long line, const std::string& message);

  std::string file_;
  long line_;
  std::string message_;
};

}  // namespace trajex::core
