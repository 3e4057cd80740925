#include <fmt/core.h>

#include "commands.h"
#include "common.h"
#include "trajex/core/io/bvh.h"

namespace trajex::cli {

Action addConvertCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("convert", "Write a take (BVH or ASF/AMC) as BVH");
  auto options = std::make_shared<ops::LoadRequest>();
  auto output = std::make_shared<std::string>();
  auto units = std::make_shared<std::string>("file");
  addTakeOptions(*cmd, *options);
  cmd->add_option("-o,--output", *output, "BVH file to write")->required();
  addUnitsOption(*cmd, *units, "the BVH's offsets and translations");
  return [options, output, units] {
    const core::io::Take take = ops::load(*options);
    ops::checkOutputs({{*output, core::io::OutputKind::Take, "--output"}}, ops::inputsOf(take));
    const double scale = unitsScale(parseUnits(*units), take.skeleton);
    const core::io::Take bvh = core::io::toBvh(take);
    core::io::writeBvh(*output, bvh.skeleton, bvh.motion, {.lengthScale = scale});
    fmt::print("wrote {} ({} joints, {} channels, {} frames)\n", *output, bvh.skeleton.jointCount(),
               bvh.skeleton.channelCount(), bvh.motion.frameCount());
    return 0;
  };
}

}  // namespace trajex::cli
