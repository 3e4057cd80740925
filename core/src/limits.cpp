#include "trajex/core/limits.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "trajex/core/error.h"

namespace trajex::core {

namespace {

std::string gibibytes(double bytes) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, std::round(bytes / double(1 << 30) * 100) / 100);
  return std::string(buf, r.ptr) + " GiB";
}

std::size_t parseBudget(std::string_view text) {
  double value = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  std::string_view suffix(ptr, text.data() + text.size() - ptr);
  double scale = 1;
  if (suffix == "K" || suffix == "k")
    scale = 1 << 10;
  else if (suffix == "M" || suffix == "m")
    scale = 1 << 20;
  else if (suffix == "G" || suffix == "g")
    scale = 1 << 30;
  else if (!suffix.empty())
    ec = std::errc::invalid_argument;
  const double bytes = value * scale;
  if (ec != std::errc() || ptr == text.data() || !(bytes >= 1 << 20) || !(bytes <= 1e15))
    throw InputError("TRAJEX_MEMORY_BUDGET", 0,
                     "expected a size from 1M to 1e15 bytes such as 8G or 512M, found '" +
                         std::string(text) + "'");
  return static_cast<std::size_t>(bytes);
}

}  // namespace

std::size_t memoryBudget() {
  const char* text = std::getenv("TRAJEX_MEMORY_BUDGET");
  return text && *text ? parseBudget(text) : kDefaultMemoryBudget;
}

void checkMemory(double bytes, const std::string& what) {
  const std::size_t budget = memoryBudget();
  if (bytes > static_cast<double>(budget))
    throw InputError(what + " would need about " + gibibytes(bytes) + " of memory, over the " +
                     gibibytes(static_cast<double>(budget)) +
                     " budget (set TRAJEX_MEMORY_BUDGET to allow more)");
}

}  // namespace trajex::core
