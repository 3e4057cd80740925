#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "common.h"
#include "filter_options.h"
#include "trajex/core/error.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/positions_csv.h"
#include "trajex/core/kinematics.h"

namespace trajex::cli {

namespace {
struct StretchArgs {
  TakeOptions take;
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
  cmd->add_option("-o,--output", a->output, "Trajectory CSV (frame,time,joint,x,y,z)")->required();
  cmd->add_option("--report", a->report,
                  "JSON report: method, σ weight, rotation and end-point error per joint");
  return [a] {
    const core::io::Take take = loadTake(a->take);
    checkOutputIsNotInput(a->output, take);
    if (!a->report.empty()) checkOutputIsNotInput(a->report, take);
    if (!a->fit.given())
      throw core::InputError(
          "stretch", 0, "give end points with --target JOINT=x,y,z or a factor with --stretch K");
    const core::Trajectories positions = core::jointPositions(take.skeleton, take.motion);
    core::FitOptions options;
    const core::FitResult result = runFit(take, positions, a->fit, options);
    double worst = 0;
    for (const auto& s : result.segments)
      for (const auto& j : s.joints) worst = std::max(worst, j.endError);
    const nlohmann::json report = {
        {"file", take.motionPath},
        {"frames_are_zero_based", true},
        {"sigma_range", {options.sigma1.toString(), options.sigma2.toString()}},
        {"boundary", core::boundaryName(options.boundary)},
        {"segments", fitReport(take, positions, result, options)},
        {"max_end_point_error", worst}};
    core::io::writePositionsCsv(a->output, jointNames(take.skeleton), result.positions,
                                take.motion.frameTime());
    if (!a->report.empty()) core::io::writeFileAtomically(a->report, report.dump(2) + "\n");
    fmt::print("wrote {} ({} segment(s), largest end-point error {:.3g})\n", a->output,
               result.segments.size(), worst);
    return 0;
  };
}

}  // namespace trajex::cli
