#pragma once

#include <stdexcept>
#include <string>

namespace trajex::core {

// Raised for every problem with user input (a file, an option, a target). The message names the
// file and, where there is one, the 1-based line, then what was expected:
//   "walk.bvh:12: expected 3 numbers after OFFSET, found 2"
// Callers (the CLI, the GUI) show what() unchanged; the CLI exits with code 2.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, long line, const std::string& message)
      : std::runtime_error(format(file, line, message)),
        file_(std::move(file)),
        line_(line),
        message_(message) {}

  const std::string& file() const { return file_; }
  long line() const { return line_; }  // 0 when the problem is not tied to one line
  const std::string& message() const { return message_; }

 private:
  static std::string format(const std::string& file, long line, const std::string& message);

  std::string file_;
  long line_;
  std::string message_;
};

}  // namespace trajex::core
