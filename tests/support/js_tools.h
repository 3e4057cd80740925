#pragma once

// The glTF tests' node tools: the Khronos glTF-Validator and three.js, npm packages that
// scripts/setup-js-tools installs into a folder of the build (TRAJEX_JS_TOOLS_DIR, or
// $TRAJEX_JS_TOOLS), run by the scripts in tests/js. Without node or the folder a test that
// needs them is skipped, except under CI, where it fails (TRAJEX_REQUIRE_JS_TOOLS).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "test_data.h"

namespace trajex::test {

inline std::string jsTools() {
  if (const char* env = std::getenv("TRAJEX_JS_TOOLS"); env && *env) return env;
  return TRAJEX_JS_TOOLS_DIR;
}

inline bool haveJsTools() {
  namespace fs = std::filesystem;
  return std::string(TRAJEX_NODE).size() > 0 &&
         fs::exists(fs::path(jsTools()) / "node_modules" / "gltf-validator") &&
         fs::exists(fs::path(jsTools()) / "node_modules" / "three");
}

// For the shell (the paths the tests use have no quotes of their own).
inline std::string shellQuoted(const std::string& s) {
  std::string out(1, '\'');
  out.append(s).push_back('\'');
  return out;
}

// `node tests/js/SCRIPT ARGS` with the tools folder in its environment: the exit code and what
// it printed on stdout (stderr goes to the test's own).
struct NodeRun {
  int code = -1;
  std::string out;
};
inline NodeRun runNode(const std::string& script, const std::string& args) {
  std::string command = "TRAJEX_JS_TOOLS=" + shellQuoted(jsTools()) + " ";
  command.append(TRAJEX_NODE).append(" ");
  command.append(shellQuoted(std::string(TRAJEX_JS_SCRIPTS_DIR) + "/" + script));
  command.append(" ").append(args);
  NodeRun run;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return run;
  std::array<char, 4096> buffer;
  for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;)
    run.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

// The validator on the files at once: exit 0 (no error, no warning in any of them) and a line
// "FILE: 0 errors, 0 warnings, ..." for each. Prints its report (infos and hints included).
inline void expectValidGltf(const std::vector<std::string>& files) {
  std::string args;
  for (const std::string& f : files) args.append(" ").append(shellQuoted(f));
  const NodeRun r = runNode("validate_gltf.mjs", args);
  EXPECT_EQ(r.code, 0) << r.out;
  for (const std::string& f : files)
    EXPECT_NE(r.out.find(f + ": 0 errors, 0 warnings"), std::string::npos) << r.out;
  std::cout << r.out;
}

}  // namespace trajex::test

#define TRAJEX_REQUIRE_JS_TOOLS()                                                               \
  if (!::trajex::test::haveJsTools()) {                                                         \
    if (::trajex::test::runningInCi())                                                          \
      FAIL() << "node or the npm tools are missing in " << ::trajex::test::jsTools()            \
             << " (run scripts/setup-js-tools BUILD_DIR); CI must have them";                   \
    GTEST_SKIP() << "node or the glTF tools are missing: run scripts/setup-js-tools BUILD_DIR " \
                    "or set TRAJEX_JS_TOOLS";                                                   \
  }
