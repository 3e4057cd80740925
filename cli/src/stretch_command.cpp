#include <fmt/core.h>

#include "commands.h"
#include "common.h"
#include "fit_options.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/trajectories_file.h"
#include "trajex/ops/report_json.h"

namespace trajex::cli {

namespace {
struct StretchArgs {
  ops::LoadRequest take;
  FitArgs fit;
  std::string output;
  std::string report;
};
}  // namespace

Action addStretchCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "stretch",
      "Exaggerate a take so chosen joints end at given points (σ interpolation + rigid rotation)");
  auto a = std::make_shared<StretchArgs>();
  addTakeOptions(*cmd, a->take);
  addFitOptions(*cmd, a->fit);
  cmd->add_option("-o,--output", a->output,
                  "Trajectory CSV (frame,time,joint,x,y,z) or .npy (frames x joints x 3)")
      ->required();
  cmd->add_option("--report", a->report,
                  "JSON report: method, σ weight, rotation and end-point error per joint");
  return [a] {
    const ops::FitRequest request = fitRequest(a->fit);
    const core::io::Take take = ops::load(a->take);
    std::vector<std::string> inputs = ops::inputsOf(take);
    inputs.push_back(a->fit.targetsJson);
    std::vector<ops::Output> outputs = ops::trajectoriesOutputs(a->output, "--output");
    outputs.push_back(output(a->report, core::io::OutputKind::Report, "--report"));
    ops::checkOutputs(outputs, inputs);
    const ops::FitResult result = ops::fitEndPoints(take, ops::positions(take), request);
    const nlohmann::json report = ops::stretchReport(result.report, take.motionPath);
    core::io::writeTrajectories(a->output, ops::jointNames(take.skeleton), result.positions,
                                take.motion.frameTime());
    if (!a->report.empty()) core::io::writeFileAtomically(a->report, ops::dump(report));
    fmt::print("wrote {} ({} segment(s), largest end-point error {:.3g})\n", a->output,
               result.segments.size(), result.report.maxEndError);
    return 0;
  };
}

}  // namespace trajex::cli
