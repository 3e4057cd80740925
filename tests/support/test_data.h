#pragma once

// Where tests find data: the real takes in ../shared/data/mocap (or $TRAJEX_DATA_DIR), and the
// project's own test files in tests/data.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace trajex::test {

// The real-data folder, or "" when it is absent.
inline std::string realDataDir() {
  if (const char* env = std::getenv("TRAJEX_DATA_DIR"); env && *env) {
    if (std::filesystem::is_directory(env)) return env;
    return "";
  }
  const std::string fallback = TRAJEX_DEFAULT_DATA_DIR;
  return std::filesystem::is_directory(fallback) ? fallback : "";
}

inline std::string testDataDir() {
  return TRAJEX_TEST_DATA_DIR;
}
inline std::string projectDataDir() {
  return TRAJEX_PROJECT_DATA_DIR;
}
inline bool runningInCi() {
  const char* ci = std::getenv("CI");
  return ci && *ci && std::string(ci) != "0" && std::string(ci) != "false";
}

}  // namespace trajex::test

// Skips the test on a user's machine without the real takes; fails in CI, which always has them.
#define TRAJEX_REQUIRE_REAL_DATA(dir)                                                         \
  const std::string dir = ::trajex::test::realDataDir();                                      \
  if (dir.empty()) {                                                                          \
    if (::trajex::test::runningInCi())                                                        \
      FAIL() << "real mocap data not found (set TRAJEX_DATA_DIR or put ../shared beside the " \
                "checkout); CI must have it";                                                 \
    GTEST_SKIP() << "real mocap data not found: set TRAJEX_DATA_DIR to ../shared/data/mocap"; \
  }
