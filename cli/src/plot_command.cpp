#include <fmt/core.h>

#include "commands.h"
#include "common.h"
#include "filter_options.h"
#include "image_output.h"
#include "render_input.h"
#include "trajex/core/error.h"
#include "trajex/core/ik.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/trajectory_filter.h"
#include "trajex/segmentation/segmentation.h"
#include "trajex/vis/chart_view.h"
#include "trajex/vis/display.h"
#include "trajex/vis/offscreen.h"
#include "trajex/vis/plots.h"

namespace trajex::cli {

namespace {
struct PlotArgs {
  TakeOptions take;
  std::string kind;
  std::string joints;
  std::string mode;
  std::string sigma = "0.1s";
  double amount = std::numeric_limits<double>::quiet_NaN();
  std::string boundary = "reflect";
  bool noIk = false;
  std::string segments;
  std::string size = "1280x720";
  double scale = 1;
  std::string output;
  CompareOptions compare;
};

// The after-IK bone signals in the columns of `before` (bones matched by their child joint's
// name: the IK skeleton of an ASF take is laid out as its BVH export).
core::BoneLengthSignals alignBones(const core::BoneLengthSignals& before,
                                   const core::Skeleton& beforeSkeleton,
                                   const core::BoneLengthSignals& after,
                                   const core::Skeleton& afterSkeleton) {
  core::BoneLengthSignals out;
  out.bones = before.bones;
  out.length = Eigen::MatrixXd::Zero(before.length.rows(), before.length.cols());
  out.relative = out.length;
  for (std::size_t b = 0; b < before.bones.size(); ++b) {
    const auto j = afterSkeleton.find(beforeSkeleton.name(before.bones[b]));
    if (!j) continue;
    const auto it = std::find(after.bones.begin(), after.bones.end(), *j);
    if (it == after.bones.end()) continue;
    const Eigen::Index c = it - after.bones.begin();
    out.length.col(static_cast<Eigen::Index>(b)) = after.length.col(c);
    out.relative.col(static_cast<Eigen::Index>(b)) = after.relative.col(c);
  }
  return out;
}
}  // namespace

Action addPlotCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("plot",
                                 "Plot trajectories, LoG responses, bone-length change or "
                                 "segments of a take to a PNG");
  auto a = std::make_shared<PlotArgs>();
  addTakeOptions(*cmd, a->take);
  cmd->add_option("--kind", a->kind, "trajectory, response, bone-length or segments")
      ->required()
      ->check(CLI::IsMember({"trajectory", "response", "bone-length", "segments"}));
  cmd->add_option("--joints", a->joints,
                  "Joints to plot, comma-separated (default: hands and feet; bone-length: the "
                  "five bones that change most)");
  cmd->add_option("--mode", a->mode,
                  "Filter: seed or cartoon (trajectory: default none; "
                  "bone-length: default cartoon)")
      ->check(CLI::IsMember({"seed", "cartoon"}));
  cmd->add_option("--sigma", a->sigma, "Filter width with its unit")->capture_default_str();
  cmd->add_option("--amount", a->amount, "Cartoon amplitude A in s² (default σ²)");
  cmd->add_option("--boundary", a->boundary, "reflect, hold, mirror or linear")
      ->capture_default_str();
  cmd->add_flag("--no-ik", a->noIk, "bone-length: leave out the after-IK curves");
  cmd->add_option("--segments", a->segments,
                  "segments: a segments CSV from trajex segment (default: segment now)");
  cmd->add_option("--size", a->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--scale", a->scale, "Font and line scale: 1 for 100 %, 2 for 200 %")
      ->check(CLI::Range(0.5, 4.0))
      ->capture_default_str();
  addImageOutputOptions(*cmd, a->output, a->compare, "PNG to write");
  return [a] {
    const auto [width, height] = parseSizeOption(a->size);
    const core::io::Take take = loadTake(a->take);
    checkOutputIsNotInput(a->output, take);
    const double fps = take.motion.fps();
    const core::Sigma sigma = parseSigmaOption("--sigma", a->sigma);
    const core::Boundary boundary = parseBoundaryOption(a->boundary);
    const core::Trajectories positions = core::jointPositions(take.skeleton, take.motion);
    auto filtered = [&](const std::string& mode) {
      return core::filterTrajectories(positions, mode, sigma, a->amount, fps, boundary);
    };
    std::vector<int> joints;
    for (const std::string& name :
         a->joints.empty() ? (a->kind == "bone-length" ? std::vector<std::string>{}
                                                       : defaultTrajectoryJoints(take.skeleton))
                           : splitNames(a->joints))
      joints.push_back(findJoint(take.skeleton, name));
    vis::PlotContext context;
    context.jointNames = jointNames(take.skeleton);
    context.frameTime = take.motion.frameTime();
    context.unit = vis::lengthUnitLabel(take.skeleton.lengthUnit().metresPerUnit);
    try {
      vis::OffscreenWindow window(width, height);
      vis::ChartView view(a->scale);
      if (a->kind == "trajectory") {
        std::optional<core::Trajectories> f;
        if (!a->mode.empty()) f = filtered(a->mode);
        context.title = a->mode.empty() ? "Joint trajectories"
                                        : fmt::format("Joint trajectories, {} filter, sigma {}",
                                                      a->mode, sigma.toString());
        vis::plotTrajectories(view, context, positions, f, joints);
      } else if (a->kind == "response") {
        context.title = fmt::format("LoG response, sigma {}", sigma.toString());
        vis::plotResponses(view, context, core::logResponse(positions, sigma, fps, boundary),
                           joints);
      } else if (a->kind == "bone-length") {
        const std::string mode = a->mode.empty() ? "cartoon" : a->mode;
        const core::Trajectories f = filtered(mode);
        const core::BoneLengthSignals before = core::boneLengths(take.skeleton, positions, f);
        std::optional<core::BoneLengthSignals> after;
        if (!a->noIk) {
          const core::IkResult solved = core::solveIk(take.skeleton, take.motion, f);
          const core::io::Take bvh = core::io::toBvh(take);
          const core::Trajectories reference = core::jointPositions(bvh.skeleton, bvh.motion);
          after = alignBones(before, take.skeleton,
                             core::boneLengths(solved.skeleton, reference, solved.positions),
                             solved.skeleton);
        }
        context.title =
            fmt::format("Bone-length change, {} filter, sigma {}{}", mode, sigma.toString(),
                        after ? ": before IK and after (dashed)" : "");
        vis::plotBoneLengths(view, context, before, after, joints);
      } else {
        segmentation::Cue cue =
            segmentation::computeCue(take.skeleton, positions, fps, segmentation::CueOptions{});
        std::vector<int> cuts;
        if (a->segments.empty()) {
          cuts = segmentation::findCuts(cue, fps);
        } else {
          int frames = 0;
          cuts = segmentation::readPredictedCuts(a->segments, &frames);
          if (frames != take.motion.frameCount())
            throw core::InputError(a->segments, 0,
                                   fmt::format("the segments cover {} frames but the take has {}",
                                               frames, take.motion.frameCount()));
        }
        const auto segments = segmentation::segmentsFromCuts(cuts, take.motion.frameCount(), cue);
        context.title =
            fmt::format("Segmentation cue ({}), {} segments", cue.name, segments.size());
        vis::plotSegments(view, context, cue, segments);
      }
      window.show(view.renderer());
      window.render();
      view.placeLabels();
      return writeImageOutput(a->output, a->compare, window.capture(),
                              {take.motionPath, take.skeletonPath},
                              fmt::format("{}x{}, {}", width, height, a->kind));
    } catch (const vis::NoDisplayError& e) {
      throw core::InputError("plot", 0, e.what());
    } catch (const std::invalid_argument& e) {
      throw core::InputError("plot", 0, e.what());
    }
  };
}

}  // namespace trajex::cli
