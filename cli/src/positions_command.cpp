#include <fmt/core.h>

#include "commands.h"
#include "common.h"
#include "trajex/core/io/positions_csv.h"
#include "trajex/core/kinematics.h"

namespace trajex::cli {

Action addPositionsCommand(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("positions", "World positions of every joint on every frame, as CSV");
  auto options = std::make_shared<TakeOptions>();
  auto output = std::make_shared<std::string>();
  auto units = std::make_shared<std::string>("file");
  addTakeOptions(*cmd, *options);
  cmd->add_option("--units", *units, "Length unit of the output: the file's own, or metres")
      ->check(CLI::IsMember({"file", "m"}))
      ->capture_default_str();
  cmd->add_option("-o,--output", *output, "CSV to write (frame,time,joint,x,y,z; frames 0-based)")
      ->required();
  return [options, output, units] {
    const core::io::Take take = loadTake(*options);
    checkOutputIsNotInput(*output, take);
    const core::Trajectories positions = core::jointPositions(take.skeleton, take.motion);
    std::vector<std::string> names;
    for (int j = 0; j < take.skeleton.jointCount(); ++j) names.push_back(take.skeleton.name(j));
    core::io::PositionsCsvOptions csv;
    if (*units == "m") {
      csv.scale = take.skeleton.lengthUnit().metresPerUnit;
      if (!take.skeleton.lengthUnit().known)
        fmt::print(stderr, "trajex: note: the file does not state its length unit; using {}\n",
                   take.skeleton.lengthUnit().description);
    }
    core::io::writePositionsCsv(*output, names, positions, take.motion.frameTime(), csv);
    fmt::print("wrote {} ({} joints x {} frames)\n", *output, positions.jointCount(),
               positions.frameCount());
    return 0;
  };
}

}  // namespace trajex::cli
