#include "trajex/core/error.h"

namespace trajex::core {

std::string InputError::format(const std::string& file, long line, const std::string& message) {
  if (file.empty()) return message;
  std::string s;
  s.reserve(file.size() + message.size() + 24);
  s.append(file);
  if (line > 0) {
    s.push_back(':');
    s.append(std::to_string(line));
  }
  s.append(": ");
  s.append(message);
  return s;
}

}  // namespace trajex::core
