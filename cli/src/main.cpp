// trajex: command line for motion-capture analysis and stylisation.

#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <exception>

#include "app.h"
#include "common.h"
#ifdef TRAJEX_HANDS_ON_TO_FULL
#include "full_program.h"
#endif
#include "trajex/core/error.h"

int main(int argc, char** argv) {
  using namespace trajex::cli;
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
