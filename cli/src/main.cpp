// trajex: command line for motion-capture analysis and stylisation.

#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <system_error>

#include "app.h"
#include "common.h"
#ifdef TRAJEX_HANDS_ON_TO_FULL
#include "full_program.h"
#endif
#include "trajex/core/error.h"
#include "trajex/core/huge_pages.h"

namespace {

// Whether the command reads enough for huge pages to pay for a restart, which loads the
// libraries again (about 4 ms; `trajex --version` takes 8): files of a megabyte in all (CMU
// 86_01's 3.6 MB AMC then gives positions in 61 ms instead of 87), a folder (a batch) or a scene.
bool readsMuch(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::uintmax_t bytes = 0;
  for (int i = 1; i < argc; ++i) {
    std::error_code error;
    const fs::path path(argv[i]);
    const fs::file_status status = fs::status(path, error);
    if (error) continue;
    if (fs::is_directory(status) || path.extension() == ".json") return true;
    if (!fs::is_regular_file(status)) continue;
    const std::uintmax_t size = fs::file_size(path, error);
    if (!error) bytes += size;
  }
  return bytes >= (1u << 20);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace trajex::cli;
  // Before anything is read: the takes' buffers on huge pages (trajex/core/huge_pages.h).
  if (readsMuch(argc, argv)) trajex::core::restartWithHugePages(argv);
#ifdef TRAJEX_HANDS_ON_TO_FULL
  if (const char* what = needsFullProgram(argc, argv)) return runFullProgram(what, argv);
#endif
  const CommandLine cli = makeApp();
  CLI::App& app = *cli.app;

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitInputError;
  }

  try {
    if (const Action* action = cli.chosen()) return (*action)();
  } catch (const trajex::core::InputError& e) {
    fmt::print(stderr, "trajex: {}\n", e.what());
    return kExitInputError;
  } catch (const std::exception& e) {
    fmt::print(stderr, "trajex: internal error: {}\n", e.what());
    return 1;
  }
  return 1;
}
