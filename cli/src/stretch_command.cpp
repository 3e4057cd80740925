#include <fmt/core.h>

#include <nlohmann/json.hpp>
#include <set>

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
  std::vector<std::string> targets;
  double factor = std::numeric_limits<double>::quiet_NaN();
  std::string joints;
  std::string frames;
  std::string sigmaRange = "0.4f,1.0f";
  std::string boundary = "hold";
  double extrapolation = 1.0;
  std::string output;
  std::string report;
};

nlohmann::json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
}  // namespace

Action addStretchCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "stretch",
      "Exaggerate a take so chosen joints end at given points (σ interpolation + rigid rotation)");
  auto a = std::make_shared<StretchArgs>();
  addTakeOptions(*cmd, a->take);
  auto* target = cmd->add_option("--target", a->targets,
                                 "End point of a joint, JOINT=x,y,z in file units (repeat)");
  auto* factor = cmd->add_option("--stretch", a->factor,
                                 "End points at start + K × (end − start) for the joints");
  target->excludes(factor);
  cmd->add_option("--joints", a->joints, "Joints for --stretch, comma separated (default: all)")
      ->needs(factor);
  cmd->add_option("--frames", a->frames,
                  "Frame ranges a:b (0-based, inclusive), comma separated (default: all)");
  cmd->add_option("--sigma-range", a->sigmaRange,
                  "The two filter widths, e.g. 0.4f,1.0f (the paper's, in frames)")
      ->capture_default_str();
  cmd->add_option("--boundary", a->boundary,
                  "Samples beyond the range ends: hold (default), reflect, mirror, linear");
  cmd->add_option("--extrapolation", a->extrapolation,
                  "How far the σ weight may go beyond [0, 1] before the fallback")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("-o,--output", a->output, "Trajectory CSV (frame,time,joint,x,y,z)")->required();
  cmd->add_option("--report", a->report,
                  "JSON report: method, σ weight, rotation and end-point error per joint");
  return [a] {
    const core::io::Take take = loadTake(a->take);
    checkOutputIsNotInput(a->output, take);
    if (!a->report.empty()) checkOutputIsNotInput(a->report, take);
    if (a->targets.empty() && std::isnan(a->factor))
      throw core::InputError(
          "stretch", 0, "give end points with --target JOINT=x,y,z or a factor with --stretch K");
    const auto comma = a->sigmaRange.find(',');
    if (comma == std::string::npos)
      throw core::InputError("--sigma-range", 0, "expected two widths such as 0.4f,1.0f");
    core::FitOptions options;
    options.sigma1 = parseSigmaOption("--sigma-range", a->sigmaRange.substr(0, comma));
    options.sigma2 = parseSigmaOption("--sigma-range", a->sigmaRange.substr(comma + 1));
    options.boundary = parseBoundaryOption(a->boundary);
    options.extrapolation = a->extrapolation;
    const int frames = take.motion.frameCount();
    const std::vector<core::FrameRange> ranges =
        a->frames.empty() ? std::vector<core::FrameRange>{{0, frames - 1}}
                          : parseFrameRanges(a->frames, frames);
    if (ranges.front().count() < 2 && a->frames.empty())
      throw core::InputError(take.motionPath, 0, "the take has a single frame; nothing to stretch");

    const double fps = take.motion.fps();
    const core::Trajectories positions = core::jointPositions(take.skeleton, take.motion);
    core::FitResult result;
    try {
      if (!a->targets.empty()) {
        if (ranges.size() != 1)
          throw core::InputError(
              "--target", 0,
              "end-point targets apply to one frame range; use --stretch for several");
        std::vector<core::EndPointTarget> targets;
        std::set<int> seen;
        for (const std::string& t : a->targets) {
          targets.push_back(parseTarget(take.skeleton, t));
          if (!seen.insert(targets.back().joint).second)
            throw core::InputError(
                "--target", 0,
                "joint '" + take.skeleton.name(targets.back().joint) + "' has two targets");
        }
        result = core::fitEndPoints(positions, fps, ranges.front(), targets, options);
      } else {
        const std::vector<int> joints =
            a->joints.empty() ? std::vector<int>{} : parseJointList(take.skeleton, a->joints);
        result = core::stretch(positions, fps, ranges, joints, a->factor, options);
      }
    } catch (const std::invalid_argument& e) {
      throw core::InputError(take.motionPath, 0, e.what());
    }

    nlohmann::json report = {
        {"file", take.motionPath},
        {"frames_are_zero_based", true},
        {"sigma_range", {options.sigma1.toString(), options.sigma2.toString()}},
        {"boundary", core::boundaryName(options.boundary)},
        {"segments", nlohmann::json::array()}};
    double worst = 0;
    for (const core::SegmentFit& s : result.segments) {
      nlohmann::json seg = {{"first_frame", s.range.first},
                            {"last_frame", s.range.last},
                            {"body_sigma_weight", s.bodyWeight},
                            {"joints", nlohmann::json::array()}};
      for (const core::JointFit& j : s.joints) {
        worst = std::max(worst, j.endError);
        const core::EndPointLine line = core::measureEndPointLine(
            positions, fps, j.joint, s.range, options.sigma1, options.sigma2, 7, options.boundary);
        seg["joints"].push_back(
            {{"joint", take.skeleton.name(j.joint)},
             {"target", vec(j.target)},
             {"method", core::fitMethodName(j.method)},
             {"sigma_weight", j.weight},
             {"rotation_deg", j.rotationDeg},
             {"rotation_axis", vec(j.rotationAxis)},
             {"scale", j.scale},
             {"end_point_error", j.endError},
             {"gains_along_chord", {j.gain1, j.gain2}},
             {"end_point_line_max_distance_over_chord", line.maxDistanceOverChord}});
      }
      report["segments"].push_back(seg);
    }
    report["max_end_point_error"] = worst;
    core::io::writePositionsCsv(a->output, jointNames(take.skeleton), result.positions,
                                take.motion.frameTime());
    if (!a->report.empty()) core::io::writeFileAtomically(a->report, report.dump(2) + "\n");
    fmt::print("wrote {} ({} segment(s), largest end-point error {:.3g})\n", a->output,
               result.segments.size(), worst);
    return 0;
  };
}

}  // namespace trajex::cli
