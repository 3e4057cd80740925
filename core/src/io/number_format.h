#pragma once

#include <charconv>
#include <string>

namespace trajex::core::io::detail {

// Appends a double as the shortest text that reads back to the same value (precision 0), or
// with `precision` significant digits. "-0" is written as "0".
inline void appendNumber(std::string& out, double v, int precision = 0) {
  if (v == 0) v = 0;  // drops the sign of -0
  char buf[32];
  auto r = precision > 0
               ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision)
               : std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace trajex::core::io::detail
