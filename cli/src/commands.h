#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace trajex::cli {

// Each subcommand registers itself and returns the action to run when it was chosen.
using Action = std::function<int()>;

Action addInfoCommand(CLI::App& app);
Action addPositionsCommand(CLI::App& app);
Action addConvertCommand(CLI::App& app);
Action addFilterCommand(CLI::App& app);
Action addStretchCommand(CLI::App& app);
Action addExaggerateCommand(CLI::App& app);
Action addRetargetCommand(CLI::App& app);
Action addComposeCommand(CLI::App& app);
Action addSegmentCommand(CLI::App& app);
Action addSegmentEvalCommand(CLI::App& app);
Action addSegmentBenchmarkCommand(CLI::App& app);
Action addBatchCommand(CLI::App& app);
#ifdef TRAJEX_HAS_VIS
Action addRenderCommand(CLI::App& app);
Action addPlotCommand(CLI::App& app);
#endif

}  // namespace trajex::cli
