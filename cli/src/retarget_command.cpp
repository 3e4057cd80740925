#include <fmt/core.h>

#include "commands.h"
#include "common.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/take_writer.h"
#include "trajex/ops/report_json.h"
#include "trajex/ops/retarget.h"

namespace trajex::cli {

namespace {
struct RetargetCommandArgs {
  ops::LoadRequest take;
  ops::RetargetArgs retarget;
  std::string units = "file";
  std::string output;
  std::string report;
};
}  // namespace

Action addRetargetCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "retarget", "Retarget a take to a child's proportions (naive, velocity or sync)");
  auto a = std::make_shared<RetargetCommandArgs>();
  addTakeOptions(*cmd, a->take);
  cmd->add_option("--to", a->retarget.to,
                  "Target character: child, or a skeleton file (.bvh or .asf)")
      ->required();
  cmd->add_option("--map", a->retarget.map,
                  "Joint map JSON for a skeleton file: {\"source joint\": \"target joint\", ...}");
  auto* age = cmd->add_option("--age", a->retarget.age, "The child's age in years (2 to 99)")
                  ->check(finiteNumber());
  auto* height = cmd->add_option("--height", a->retarget.height,
                                 "The child's stature in metres (0.865 to 1.768)")
                     ->check(finiteNumber());
  age->excludes(height);
  addChoiceOption<core::RetargetMethod>(*cmd, "--method", a->retarget.method,
                                        "How the child keeps pace:")
      ->capture_default_str();
  cmd->add_option("--velocity-ratio", a->retarget.velocityRatio,
                  "v_child / v_adult for --method velocity; time is scaled by leg ratio / R "
                  "(default: Froude, R = the square root of the leg ratio)")
      ->check(numberFrom(ops::kVelocityRatioBounds));
  cmd->add_option(
         "--source-height", a->retarget.sourceHeight,
         "The source actor's stature in metres, for the report (default: measured from the "
         "head top; the motion is scaled by the ratio of the legs' bones)")
      ->check(numberFrom(ops::kSourceHeightBounds));
  cmd->add_option("-o,--output", a->output,
                  "Take to write: .bvh, or .glb/.gltf (glTF 2.0, in metres)")
      ->required();
  addUnitsOption(*cmd, a->units, kTakeUnitsWhat);
  cmd->add_option("--report", a->report,
                  "JSON report: proportions, stance-foot slide, contact onsets, progress gap");
  return [a] {
    const core::OutputUnits units = takeUnits(parseUnits(a->units), a->output);
    const ops::RetargetRequest request = ops::retargetRequest(a->retarget);
    const core::io::Take take = ops::load(a->take);
    std::vector<std::string> inputs = ops::inputsOf(take);
    inputs.push_back(request.skeletonFile);
    inputs.push_back(request.mapFile);
    ops::checkOutputs({output(a->output, core::io::OutputKind::Take, "--output"),
                       output(a->report, core::io::OutputKind::Report, "--report")},
                      inputs);
    const ops::RetargetResult r = ops::retarget(take, request);
    core::io::writeTake(a->output, r.skeleton, r.motion, unitsScale(units, r.skeleton));
    if (!a->report.empty()) {
      nlohmann::json report = ops::toJson(r.report);
      report["output"] = ops::lengthOutputJson(a->output, units, r.skeleton.lengthUnit());
      core::io::writeFileAtomically(a->report, ops::dump(report));
    }
    if (!r.report.toChild) {
      const core::SkeletonRetargetReport& s = r.report.skeleton;
      fmt::print("wrote {} ({} joint pairs, scale {:.3f}, tracking RMS {:.3g})\n", a->output,
                 s.pairs.size(), s.scale, s.trackingRms);
      return 0;
    }
    const core::RetargetReport& p = r.report.child;
    fmt::print(
        "wrote {} (child {:.3f} m, leg ratio {:.3f}, {}, speed x{:.3f}, time x{:.3f})\n"
        "  stance-foot slide {:.3f} m/s (source {:.3f}), stance feet {:+.3f} m off the floor\n"
        "  contact onsets {} (source {}; {} unmatched, offset max {:.1f} mean {:.1f} frames)\n"
        "  progress gap at the end {:.3f} m (max {:.3f})",
        a->output, p.childStandingStature, p.legRatio, core::choiceName(request.method),
        p.velocityRatio, p.timeScale, p.child.footSkate, p.source.footSkate, p.stanceHover,
        p.child.contactOnsets, p.source.contactOnsets, p.onsetsUnmatched, p.onsetOffsetMaxFrames,
        p.onsetOffsetMeanFrames, p.progressGapEnd, p.progressGapMax);
    if (p.progressGap10s >= 0) fmt::print(", after 10 s {:.3f} m", p.progressGap10s);
    fmt::print("\n");
    return 0;
  };
}

}  // namespace trajex::cli
