#include <fmt/core.h>

#include "commands.h"
#include "common.h"
#include "fit_options.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/take_writer.h"
#include "trajex/ops/exaggerate.h"
#include "trajex/ops/report_json.h"

namespace trajex::cli {

namespace {
struct ExaggerateCommandArgs {
  ops::LoadRequest take;
  ops::ExaggerateArgs exaggerate;
  std::string units = "file";
  std::string output;
  std::string report;
};
}  // namespace

Action addExaggerateCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("exaggerate",
                                 "Exaggerate a take (end-point targets, stretch or cartoon filter) "
                                 "and keep it rigid with IK; writes BVH or glTF");
  auto a = std::make_shared<ExaggerateCommandArgs>();
  addTakeOptions(*cmd, a->take);
  addFitOptions(*cmd, a->exaggerate.fit);
  addFilterOptions(*cmd, a->exaggerate.filter, "Filter the whole take instead:", false);
  cmd->add_flag("--keep-feet", a->exaggerate.keepFeet,
                "Hold planted feet where they land (less foot sliding)");
  cmd->add_flag("--joint-limits", a->exaggerate.jointLimits,
                "Keep joints within the skeleton's dofs and limits (ASF)");
  cmd->add_option("--threads", a->exaggerate.threads, "Threads for IK (default: all cores)")
      ->check(numberFrom(ops::kThreadsBounds));
  cmd->add_option("-o,--output", a->output,
                  "Take to write: .bvh (the input's skeleton and channel layout) or .glb/.gltf "
                  "(glTF 2.0, in metres)")
      ->required();
  addUnitsOption(*cmd, a->units, kTakeUnitsWhat);
  cmd->add_option("--report", a->report, "JSON report of the filter and the IK");
  return [a] {
    const core::OutputUnits units = takeUnits(parseUnits(a->units), a->output);
    const ops::ExaggerateRequest request = ops::exaggerateRequest(a->exaggerate);
    const core::io::Take take = ops::load(a->take);
    std::vector<std::string> inputs = ops::inputsOf(take);
    inputs.push_back(a->exaggerate.fit.targetsJson);
    ops::checkOutputs({output(a->output, core::io::OutputKind::Take, "--output"),
                       output(a->report, core::io::OutputKind::Report, "--report")},
                      inputs);
    const ops::ExaggerateResult r = ops::exaggerate(take, ops::positions(take), request);
    core::io::writeTake(a->output, r.skeleton, r.motion, unitsScale(units, r.skeleton));
    if (!a->report.empty()) {
      nlohmann::json report = ops::toJson(r.report, r.skeleton);
      report["output"] = ops::lengthOutputJson(a->output, units, r.skeleton.lengthUnit());
      core::io::writeFileAtomically(a->report, ops::dump(report));
    }
    fmt::print(
        "wrote {} ({} frames); bone-length change {:.2f} % before IK, {:.1e} after; tracking RMS "
        "{:.3g}\n",
        a->output, r.motion.frameCount(), 100 * r.report.ik.boneChangeBeforeIk,
        r.report.ik.ik.boneLengthError, r.report.ik.trackingRms);
    if (!r.report.ik.endPoints.empty()) {
      int reached = 0;
      double worst = 0;
      for (const ops::EndPointAfterIk& e : r.report.ik.endPoints) {
        reached += e.reached ? 1 : 0;
        worst = std::max(worst, e.errorMetres);
      }
      fmt::print("end points after IK: {} of {} within {:g} mm; largest miss {:.3g} mm\n", reached,
                 r.report.ik.endPoints.size(), 1e3 * ops::kEndPointToleranceMetres, 1e3 * worst);
    }
    if (r.report.ik.keepFeet)
      fmt::print("feet: skate {:.3g} m/s (input {:.3g}); fastest foot move {:.2f} x the input's\n",
                 r.report.ik.ik.footSkateResult * r.report.metresPerUnit,
                 r.report.ik.ik.footSkateInput * r.report.metresPerUnit,
                 r.report.ik.ik.footMoveOverInput);
    return 0;
  };
}

}  // namespace trajex::cli
