// trajex: command line for motion-capture analysis and stylisation.

#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <string>
#include <vector>

#include "commands.h"
#include "common.h"
#include "trajex/core/error.h"
#include "trajex/core/version.h"

int main(int argc, char** argv) {
  using namespace trajex::cli;
  // Named, so that usage lines (and the man page made from --help) say "trajex" whatever path
  // it was started by.
  CLI::App app{"trajex: load, analyse and stylise motion-capture takes (BVH, ASF/AMC)", "trajex"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("trajex ") + trajex::kVersion);
  std::vector<std::pair<CLI::App*, Action>> actions;
  auto add = [&](Action (*adder)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    Action action = adder(app);
    actions.emplace_back(app.get_subcommands({})[before], std::move(action));
  };
  add(addInfoCommand);
  add(addPositionsCommand);
  add(addConvertCommand);
  add(addFilterCommand);
  add(addStretchCommand);
  add(addExaggerateCommand);
  add(addRetargetCommand);
  add(addComposeCommand);
  add(addSegmentCommand);
  add(addSegmentEvalCommand);
  add(addBatchCommand);
#ifdef TRAJEX_HAS_VIS
  add(addRenderCommand);
  add(addPlotCommand);
#endif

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
    for (auto& [command, action] : actions)
      if (command->parsed()) return action();
  } catch (const trajex::core::InputError& e) {
    fmt::print(stderr, "trajex: {}\n", e.what());
    return kExitInputError;
  } catch (const std::exception& e) {
    fmt::print(stderr, "trajex: internal error: {}\n", e.what());
    return 1;
  }
  return 1;
}
