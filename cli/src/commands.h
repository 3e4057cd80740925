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
// What render and plot do, for their --help here and in the programs that hand them on.
inline constexpr const char* kRenderDescription =
    "Render characters, trajectories and ghosts offscreen to PNG, PNGs or video";
inline constexpr const char* kPlotDescription =
    "Plot trajectories, LoG responses, bone-length change or segments of a take to a PNG";
#ifdef TRAJEX_HAS_VIS
Action addRenderCommand(CLI::App& app);
Action addPlotCommand(CLI::App& app);
#endif

}  // namespace trajex::cli
