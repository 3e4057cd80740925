#include "full_program.h"

#include <fmt/core.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "trajex/batch/batch.h"

namespace trajex::cli {

namespace fs = std::filesystem;

const char* needsFullProgram(int argc, char** argv) {
  // trajex's own options (--help, --version) take no values, so the first word that is not an
  // option is the subcommand.
  int command = 1;
  while (command < argc && argv[command][0] == '-') ++command;
  if (command >= argc) return nullptr;
  const std::string_view name = argv[command];
#ifdef TRAJEX_FULL_PROGRAM_RENDERS
  if (name == "render") return "render";
  if (name == "plot") return "plot";
  // Bodies are built with VTK's filters.
  if (name == "convert" || name == "compose")
    for (int i = command + 1; i < argc; ++i)
      if (std::string_view(argv[i]) == "--body")
        return name == "convert" ? "convert --body" : "compose --body";
  if (name == "exaggerate")
    for (int i = command + 1; i < argc; ++i)
      if (std::string_view(argv[i]) == "--surface") return "exaggerate --surface";
#endif
  if (name != "batch") return nullptr;
  if (batch::launchedWithSeveralRanks()) return "batch under MPI";
#ifdef TRAJEX_FULL_PROGRAM_RENDERS
  for (int i = command + 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--op=render" ||
        (arg == "--op" && i + 1 < argc && std::string_view(argv[i + 1]) == "render"))
      return "batch --op render";
  }
#endif
  return nullptr;
}

int runFullProgram(const char* what, char** argv) {
  std::vector<std::string> tried;
  if (const char* chosen = std::getenv("TRAJEX_FULL_PROGRAM"); chosen && *chosen) {
    tried.emplace_back(chosen);
  } else {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    const fs::path folder = ec ? fs::path(".") : self.parent_path();
    tried.push_back((folder / "trajex-full").string());  // the build tree
    tried.push_back((folder / TRAJEX_FULL_PROGRAM_FROM_BINDIR).lexically_normal().string());
  }
  for (const std::string& path : tried)
    if (::access(path.c_str(), X_OK) == 0) {
      ::execv(path.c_str(), argv);
      fmt::print(stderr, "trajex: {} runs in {}, which could not be started: {}\n", what, path,
                 std::strerror(errno));
      return 1;
    }
  std::string where;
  for (const std::string& path : tried) where += (where.empty() ? "" : " or ") + path;
  fmt::print(stderr,
             "trajex: {} runs in trajex-full (trajex with rendering and MPI), which is not at {}; "
             "reinstall trajex or set TRAJEX_FULL_PROGRAM\n",
             what, where);
  return 1;
}

}  // namespace trajex::cli
