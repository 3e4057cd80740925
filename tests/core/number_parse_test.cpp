// The readers' number parser must give exactly what std::from_chars gives.

#include <gtest/gtest.h>

#include <charconv>
#include <cstdio>
#include <random>

#include "io/text.h"

namespace trajex::core::io::detail {
namespace {

void expectSame(const std::string& s) {
  double fast = 0, reference = 0;
  const char* end = parseNumber(s.data(), s.data() + s.size(), fast);
  const char* first = s.data();
  if (!s.empty() && s[0] == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, s.data() + s.size(), reference);
  if (ec != std::errc()) {
    EXPECT_EQ(end, nullptr) << s;
    return;
  }
  ASSERT_NE(end, nullptr) << s;
  EXPECT_EQ(end, ptr) << s;
  EXPECT_EQ(std::signbit(fast), std::signbit(reference)) << s;
  if (std::isnan(reference))
    EXPECT_TRUE(std::isnan(fast)) << s;
  else
    EXPECT_EQ(fast, reference) << s;  // bit for bit
}

TEST(NumberParse, MatchesFromCharsExactly) {
  for (const char* s : {"0",
                        "-0",
                        "1",
                        "-1",
                        "0.5",
                        ".5",
                        "-.5",
                        "1.",
                        "12.3456",
                        "-5.4029",
                        "+2",
                        "0.0083333",
                        "123456789012345",
                        "1234567890123456",
                        "0.1234567890123456789",
                        "1e5",
                        "-2.5E-3",
                        "nan",
                        "inf",
                        "-inf",
                        "abc",
                        "-",
                        ".",
                        "",
                        "1.5x",
                        "0x10",
                        "99999999999999.9",
                        "7.62852e-016"})
    expectSame(s);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> value(-1000, 1000);
  std::uniform_int_distribution<int> decimals(0, 12);
  for (int i = 0; i < 200000; ++i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals(rng), value(rng));
    expectSame(buf);
  }
}

TEST(NumberParse, RejectsADoubleSign) {
  double v = 0;
  const std::string s = "+-3";
  EXPECT_EQ(parseNumber(s.data(), s.data() + s.size(), v), nullptr);
}

}  // namespace
}  // namespace trajex::core::io::detail
