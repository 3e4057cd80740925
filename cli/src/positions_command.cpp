#include <fmt/core.h>

#include "commands.h"
#include "common.h"
#include "trajex/core/io/positions_csv.h"

namespace trajex::cli {

Action addPositionsCommand(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("positions", "World positions of every joint on every frame, as CSV");
  auto options = std::make_shared<ops::LoadRequest>();
  auto output = std::make_shared<std::string>();
  auto units = std::make_shared<std::string>("file");
  addTakeOptions(*cmd, *options);
  cmd->add_option("--units", *units, "Length unit of the output: the file's own, or metres")
      ->check(CLI::IsMember({"file", "m"}))
      ->capture_default_str();
  cmd->add_option("-o,--output", *output, "CSV to write (frame,time,joint,x,y,z; frames 0-based)")
      ->required();
  return [options, output, units] {
    const core::io::Take take = ops::load(*options);
    ops::checkOutputs({{*output, core::io::OutputKind::Trajectories, "--output"}},
                      ops::inputsOf(take));
    const core::Trajectories positions = ops::positions(take);
    core::io::PositionsCsvOptions csv;
    if (*units == "m") {
      csv.scale = take.skeleton.lengthUnit().metresPerUnit;
      if (!take.skeleton.lengthUnit().known)
        fmt::print(stderr, "trajex: note: the file does not state its length unit; using {}\n",
                   take.skeleton.lengthUnit().description);
    }
    core::io::writePositionsCsv(*output, ops::jointNames(take.skeleton), positions,
                                take.motion.frameTime(), csv);
    fmt::print("wrote {} ({} joints x {} frames)\n", *output, positions.jointCount(),
               positions.frameCount());
    return 0;
  };
}

}  // namespace trajex::cli
