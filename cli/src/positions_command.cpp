#include <fmt/core.h>

#include "commands.h"
#include "common.h"
#include "trajex/core/io/trajectories_file.h"

namespace trajex::cli {

Action addPositionsCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "positions", "World positions of every joint on every frame, as CSV or a NumPy array");
  auto options = std::make_shared<ops::LoadRequest>();
  auto output = std::make_shared<std::string>();
  auto units = std::make_shared<std::string>("file");
  addTakeOptions(*cmd, *options);
  addUnitsOption(*cmd, *units, "the positions");
  cmd->add_option("-o,--output", *output,
                  "CSV (frame,time,joint,x,y,z; frames 0-based) or .npy (frames x joints x 3 "
                  "float64, the joint names in OUT.joints.txt) to write")
      ->required();
  return [options, output, units] {
    const core::io::Take take = ops::load(*options);
    ops::checkOutputs(ops::trajectoriesOutputs(*output, "--output"), ops::inputsOf(take));
    const core::Trajectories positions = ops::positions(take);
    core::io::writeTrajectories(*output, ops::jointNames(take.skeleton), positions,
                                take.motion.frameTime(),
                                {.scale = unitsScale(parseUnits(*units), take.skeleton)});
    fmt::print("wrote {} ({} joints x {} frames)\n", *output, positions.jointCount(),
               positions.frameCount());
    return 0;
  };
}

}  // namespace trajex::cli
