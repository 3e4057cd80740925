#include <fmt/core.h>

#include "commands.h"
#include "common.h"
#include "trajex/core/io/take_writer.h"

namespace trajex::cli {

Action addConvertCommand(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("convert", "Write a take (BVH or ASF/AMC) as BVH or glTF (.glb, .gltf)");
  auto options = std::make_shared<ops::LoadRequest>();
  auto output = std::make_shared<std::string>();
  auto units = std::make_shared<std::string>("file");
  addTakeOptions(*cmd, *options);
  cmd->add_option("-o,--output", *output,
                  "File to write, by its extension: .bvh, or .glb/.gltf (glTF 2.0: a skinned "
                  "figure and its animation, in metres)")
      ->required();
  addUnitsOption(*cmd, *units, kTakeUnitsWhat);
  return [options, output, units] {
    const core::OutputUnits chosen = takeUnits(parseUnits(*units), *output);
    const core::io::Take take = ops::load(*options);
    ops::checkOutputs({{*output, core::io::OutputKind::Take, "--output"}}, ops::inputsOf(take));
    core::io::writeTake(*output, take.skeleton, take.motion, unitsScale(chosen, take.skeleton));
    fmt::print("wrote {} ({} joints, {} frames)\n", *output, take.skeleton.jointCount(),
               take.motion.frameCount());
    return 0;
  };
}

}  // namespace trajex::cli
