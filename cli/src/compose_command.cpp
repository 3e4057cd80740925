#include <fmt/core.h>
#include <fmt/format.h>

#include <filesystem>

#include "commands.h"
#include "common.h"
#include "trajex/core/error.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/kinematics.h"
#include "trajex/ops/compose.h"

namespace trajex::cli {

Action addComposeCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "compose", "Build a scene of several characters and write their BVHs and positions");
  auto scenePath = std::make_shared<std::string>();
  auto outDir = std::make_shared<std::string>();
  cmd->add_option("SCENE", *scenePath, "Scene JSON (see docs/scene.schema.json)")->required();
  cmd->add_option("-o,--output", *outDir,
                  "Folder for <name>.bvh of every character and positions.csv")
      ->required();
  return [scenePath, outDir] {
    const scene::Scene s = scene::readScene(*scenePath);
    const ops::ComposeResult result = ops::compose(s);
    std::error_code ec;
    std::filesystem::create_directories(*outDir, ec);
    if (ec) throw core::InputError(*outDir, 0, "cannot create the folder: " + ec.message());
    std::string csv = "character,frame,time,joint,x,y,z\n";
    for (const ops::ComposedCharacter& c : result.characters) {
      const std::string bvh = (std::filesystem::path(*outDir) / (c.name + ".bvh")).string();
      core::io::writeBvh(bvh, c.take.skeleton, c.take.motion);
      const core::Trajectories p = core::jointPositions(c.take.skeleton, c.take.motion);
      const double dt = c.take.motion.frameTime();
      for (int f = 0; f < p.frameCount(); ++f)
        for (int j = 0; j < p.jointCount(); ++j) {
          const Eigen::Vector3d v = p.position(j, f);
          fmt::format_to(std::back_inserter(csv), "{},{},{:.10g},{},{:.10g},{:.10g},{:.10g}\n",
                         c.name, f, f * dt, c.take.skeleton.name(j), v.x(), v.y(), v.z());
        }
      fmt::print("{}: {} ({} frames) -> {}\n", c.name, c.summary, c.take.motion.frameCount(), bvh);
    }
    const std::string positions = (std::filesystem::path(*outDir) / "positions.csv").string();
    core::io::writeFileAtomically(positions, csv);
    for (const ops::ContactReport& c : result.contacts)
      fmt::print("contact {}: gap {:.3g} mean, {:.3g} max (before: {:.3g} mean, {:.3g} max)\n",
                 c.description, c.gapAfterMean, c.gapAfterMax, c.gapBeforeMean, c.gapBeforeMax);
    fmt::print("wrote {} ({} characters)\n", positions, result.characters.size());
    return 0;
  };
}

}  // namespace trajex::cli
