#include <fmt/core.h>

#include "commands.h"
#include "common.h"
#include "fit_options.h"
#include "trajex/core/error.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/bvh.h"
#include "trajex/ops/exaggerate.h"
#include "trajex/ops/report_json.h"

namespace trajex::cli {

namespace {
struct ExaggerateArgs {
  ops::LoadRequest take;
  FitArgs fit;
  FilterArgs filter;
  bool keepFeet = false;
  bool jointLimits = false;
  int threads = 0;
  std::string units = "file";
  std::string output;
  std::string report;
};
}  // namespace

Action addExaggerateCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("exaggerate",
                                 "Exaggerate a take (end-point targets, stretch or cartoon filter) "
                                 "and keep it rigid with IK; writes BVH");
  auto a = std::make_shared<ExaggerateArgs>();
  addTakeOptions(*cmd, a->take);
  addFitOptions(*cmd, a->fit);
  addFilterOptions(*cmd, a->filter, "Filter the whole take instead:", false);
  cmd->add_flag("--keep-feet", a->keepFeet,
                "Hold planted feet where they land (less foot sliding)");
  cmd->add_flag("--joint-limits", a->jointLimits,
                "Keep joints within the skeleton's dofs and limits (ASF)");
  cmd->add_option("--threads", a->threads, "Threads for IK (default: all cores)")
      ->check(numberFrom(0, 1024));
  cmd->add_option("-o,--output", a->output,
                  "BVH to write (the input's skeleton and channel layout)")
      ->required();
  addUnitsOption(*cmd, a->units, "the BVH's offsets and translations");
  cmd->add_option("--report", a->report, "JSON report of the filter and the IK");
  return [a] {
    const core::OutputUnits units = parseUnits(a->units);
    ops::ExaggerateRequest request;
    const bool whole = !std::isnan(a->filter.amount) || !a->filter.mode.empty();
    if (whole == a->fit.given())
      throw core::InputError(
          "exaggerate", 0,
          "choose one: --target JOINT=x,y,z, --stretch K, or a whole-take filter "
          "(--amount A [--mode cartoon] or --mode seed, with --sigma)");
    if (whole)
      request.filter = filterRequest(a->filter);
    else
      request.fit = fitRequest(a->fit);
    request.keepFeet = a->keepFeet;
    request.jointLimits = a->jointLimits;
    request.threads = a->threads;
    const core::io::Take take = ops::load(a->take);
    std::vector<std::string> inputs = ops::inputsOf(take);
    inputs.push_back(a->fit.targetsJson);
    ops::checkOutputs({output(a->output, core::io::OutputKind::Take, "--output"),
                       output(a->report, core::io::OutputKind::Report, "--report")},
                      inputs);
    const ops::ExaggerateResult r = ops::exaggerate(take, ops::positions(take), request);
    core::io::writeBvh(a->output, r.skeleton, r.motion,
                       {.lengthScale = unitsScale(units, r.skeleton)});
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
