#include "app.h"

#include <string>

#include "trajex/core/version.h"

namespace trajex::cli {

const Action* CommandLine::chosen() const {
  for (const auto& [command, action] : actions)
    if (command->parsed()) return &action;
  return nullptr;
}

CommandLine makeApp() {
  CommandLine cli;
  // Named, so that usage lines (and the man page made from --help) say "trajex" whatever path
  // it was started by.
  cli.app = std::make_unique<CLI::App>(
      "trajex: load, analyse and stylise motion-capture takes (BVH, ASF/AMC)", "trajex");
  CLI::App& app = *cli.app;
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("trajex ") + trajex::kVersion);
  auto add = [&](Action (*adder)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    Action action = adder(app);
    cli.actions.emplace_back(app.get_subcommands({})[before], std::move(action));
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
  add(addSegmentBenchmarkCommand);
  add(addBatchCommand);
#ifdef TRAJEX_HAS_VIS
  add(addRenderCommand);
  add(addPlotCommand);
#endif
  return cli;
}

}  // namespace trajex::cli
