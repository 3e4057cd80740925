#pragma once

// Text fields of the CSV files trajex writes, as RFC 4180 says: a field holding a comma, a double
// quote, a line break or white space at its ends is quoted, its quotes doubled. A field that a
// spreadsheet would run as a formula (starting with = + - @, a tab or a carriage return) gets a
// leading apostrophe, inside quotes, so opening a CSV of joint names never runs anything.

#include <string>
#include <string_view>

namespace trajex::core::io {

std::string csvField(std::string_view text);

}  // namespace trajex::core::io
