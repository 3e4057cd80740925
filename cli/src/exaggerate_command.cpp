#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "common.h"
#include "filter_options.h"
#include "trajex/core/error.h"
#include "trajex/core/ik.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/kinematics.h"

namespace trajex::cli {

namespace {
struct ExaggerateArgs {
  TakeOptions take;
  FitArgs fit;
  double amount = std::numeric_limits<double>::quiet_NaN();
  std::string mode;
  std::string sigma;
  bool keepFeet = false;
  bool jointLimits = false;
  int threads = 0;
  std::string output;
  std::string report;
};

double maxRelativeBoneChange(const core::Skeleton& s, const core::Trajectories& original,
                             const core::Trajectories& filtered) {
  return core::boneLengths(s, original, filtered).maxRelative();
}
}  // namespace

Action addExaggerateCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("exaggerate",
                                 "Exaggerate a take (end-point targets, stretch or cartoon filter) "
                                 "and keep it rigid with IK; writes BVH");
  auto a = std::make_shared<ExaggerateArgs>();
  addTakeOptions(*cmd, a->take);
  addFitOptions(*cmd, a->fit);
  cmd->add_option("--amount", a->amount,
                  "Filter the whole take instead: cartoon amplitude A in s² (with --sigma)");
  cmd->add_option("--mode", a->mode, "Whole-take filter: cartoon (with --amount) or seed")
      ->check(CLI::IsMember({"seed", "cartoon"}));
  cmd->add_option("--sigma", a->sigma,
                  "Width of the whole-take filter: 0.1s or 12f (default 0.1s)");
  cmd->add_flag("--keep-feet", a->keepFeet,
                "Hold planted feet where they land (less foot sliding)");
  cmd->add_flag("--joint-limits", a->jointLimits,
                "Keep joints within the skeleton's dofs and limits (ASF)");
  cmd->add_option("--threads", a->threads, "Threads for IK (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("-o,--output", a->output,
                  "BVH to write (the input's skeleton and channel layout)")
      ->required();
  cmd->add_option("--report", a->report, "JSON report of the filter and the IK");
  return [a] {
    const core::io::Take take = loadTake(a->take);
    checkOutputIsNotInput(a->output, take);
    if (!a->report.empty()) checkOutputIsNotInput(a->report, take);
    const bool whole = !std::isnan(a->amount) || !a->mode.empty();
    if (whole == a->fit.given())
      throw core::InputError(
          "exaggerate", 0,
          "choose one: --target JOINT=x,y,z, --stretch K, or a whole-take filter "
          "(--amount A [--mode cartoon] or --mode seed, with --sigma)");
    const double fps = take.motion.fps();
    const core::Trajectories positions = core::jointPositions(take.skeleton, take.motion);
    nlohmann::json report = {{"file", take.motionPath}, {"frames_are_zero_based", true}};
    core::Trajectories targets;
    std::vector<std::pair<int, Eigen::Vector3d>>
        endPoints;  // joint, target, at the last frame of a range
    std::vector<int> endFrames;
    if (whole) {
      const std::string mode = a->mode.empty() ? "cartoon" : a->mode;
      const core::Sigma sigma = parseSigmaOption("--sigma", a->sigma.empty() ? "0.1s" : a->sigma);
      if (mode == "seed" && !std::isnan(a->amount))
        throw core::InputError("--amount", 0, "the seed filter has no amount; use --mode cartoon");
      if (mode == "seed") {
        targets = core::seedFilter(positions, sigma, fps);
      } else {
        const double amount = std::isnan(a->amount) ? std::pow(sigma.seconds(fps), 2) : a->amount;
        targets = core::cartoonFilter(positions, sigma, amount, fps);
        report["amount_s2"] = amount;
      }
      report["filter"] = {
          {"mode", mode}, {"sigma", sigma.toString()}, {"sigma_frames", sigma.frames(fps)}};
    } else {
      core::FitOptions options;
      const core::FitResult fit = runFit(take, positions, a->fit, options);
      targets = fit.positions;
      report["filter"] = {{"mode", "end-point fit"},
                          {"sigma_range", {options.sigma1.toString(), options.sigma2.toString()}},
                          {"boundary", core::boundaryName(options.boundary)}};
      report["segments"] = fitReport(take, positions, fit, options);
      for (const auto& s : fit.segments)
        for (const auto& j : s.joints) {
          endPoints.emplace_back(j.joint, j.target);
          endFrames.push_back(s.range.last);
        }
    }

    core::IkOptions ik;
    ik.keepFeet = a->keepFeet;
    ik.jointLimits = a->jointLimits;
    ik.threads = a->threads;
    const core::IkResult solved = core::solveIk(take.skeleton, take.motion, targets, ik);
    const core::IkReport& r = solved.report;
    double rms = 0;
    nlohmann::json perJoint = nlohmann::json::object();
    for (int j = 0; j < take.skeleton.jointCount(); ++j) {
      perJoint[take.skeleton.name(j)] = {{"rms", r.trackingRms[j]}, {"max", r.trackingMax[j]}};
      rms += r.trackingRms[j] * r.trackingRms[j];
    }
    rms = std::sqrt(rms / take.skeleton.jointCount());
    nlohmann::json targetErrors = nlohmann::json::array();
    for (std::size_t i = 0; i < endPoints.size(); ++i)
      targetErrors.push_back(
          {{"joint", take.skeleton.name(endPoints[i].first)},
           {"frame", endFrames[i]},
           {"end_point_error_after_ik",
            (solved.positions.position(endPoints[i].first, endFrames[i]) - endPoints[i].second)
                .norm()}});
    report["ik"] = {{"bone_length_change_before_ik_max_relative",
                     maxRelativeBoneChange(take.skeleton, positions, targets)},
                    {"bone_length_error_after_ik_max_relative", r.boneLengthError},
                    {"tracking_rms", rms},
                    {"tracking_per_joint", perJoint},
                    {"target_end_points", targetErrors},
                    {"foot_skate_before", r.footSkateTargets},
                    {"foot_skate_after", r.footSkateResult},
                    {"foot_skate_unit", "file units per second while in contact"},
                    {"keep_feet", a->keepFeet},
                    {"iterations_mean", r.meanIterations},
                    {"iterations_max", r.maxIterationsUsed}};
    core::io::writeBvh(a->output, solved.skeleton, solved.motion);
    if (!a->report.empty()) core::io::writeFileAtomically(a->report, report.dump(2) + "\n");
    fmt::print(
        "wrote {} ({} frames); bone-length change {:.2f} % before IK, {:.1e} after; tracking RMS "
        "{:.3g}\n",
        a->output, solved.motion.frameCount(),
        100 * report["ik"]["bone_length_change_before_ik_max_relative"].get<double>(),
        r.boneLengthError, rms);
    return 0;
  };
}

}  // namespace trajex::cli
