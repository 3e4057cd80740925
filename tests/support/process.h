#pragma once

// What the end-to-end tests share: a fresh folder per test, and programs (trajex, ffprobe,
// python3) run through the shell with their exit code, stdout and stderr captured.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace trajex::test {

struct ProcessResult {
  int code = -1;  // the exit code, -1 when the program did not exit (a signal)
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `command` through the shell, its stdout and stderr captured in files inside `dir`.
inline ProcessResult runShell(const std::string& command, const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "stdout.txt";
  const std::filesystem::path err = dir / "stderr.txt";
  const int status = std::system((command + " >" + out.string() + " 2>" + err.string()).c_str());
  ProcessResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// A fresh, empty folder for the running test: trajex-<prefix>-<test>-<pid> in the temporary
// folder, so tests that run at once never share one.
inline std::filesystem::path freshTestFolder(const std::string& prefix) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("trajex-" + prefix + "-" +
       std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
       std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace trajex::test
