#include "trajex/ops/show.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "trajex/core/error.h"
#include "trajex/core/ik.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/joint_names.h"
#include "trajex/ops/compose.h"
#include "trajex/ops/exaggerate.h"
#include "trajex/ops/fit.h"
#include "trajex/ops/options.h"
#include "trajex/ops/segment.h"
#include "trajex/scene/scene.h"
#include "trajex/segmentation/segments_io.h"

namespace trajex::ops {

int ShowInput::frameCount() const {
  int n = 0;
  for (const auto& c : characters) n = std::max(n, c.shown.frameCount());
  return n;
}

namespace {

std::vector<std::string> namesOf(const core::Skeleton& s, const std::vector<int>& joints) {
  std::vector<std::string> out;
  for (int j : joints) out.push_back(s.name(j));
  return out;
}

ShownCharacter fromTake(const core::io::Take& take, const ShowRequest& r,
                        const std::vector<std::string>& joints, bool modify) {
  ShownCharacter c;
  c.name = std::filesystem::path(take.motionPath).stem().string();
  c.skeleton = take.skeleton;
  c.originalSkeleton = take.skeleton;
  c.metresPerUnit = take.skeleton.lengthUnit().metresPerUnit;
  const core::Trajectories p = positions(take);
  c.shown = p;
  if (take.motion.frameCount() > 0) c.firstFrame = take.motion.frameChannels(0);
  c.pathLast = p.frameCount() - 1;
  c.trajectoryJoints =
      joints.empty() ? namesOf(take.skeleton, core::handsAndFeet(take.skeleton)) : joints;
  for (const std::string& name : c.trajectoryJoints) findJoint(take.skeleton, name, "--joints");
  if (!modify) return c;
  const bool stretching = !std::isnan(r.stretch);
  if (r.surface) {
    if (!r.filter || stretching || r.ik)
      throw core::InputError("--surface", 0,
                             "the body's surface is exaggerated by a whole-take filter: give "
                             "--mode (with --sigma, --amount), without --stretch or --ik");
    core::SurfaceFilterOptions surface;
    surface.mode = r.filter->mode;
    surface.params = filterParams(take, p.frameCount(), *r.filter);
    surface.keepVolume = r.keepVolume;
    c.surfaceFilter = surface;
    return c;
  }
  if (r.filter && stretching)
    throw core::InputError("--stretch", 0, "choose a whole-take --mode filter or --stretch");
  if (!r.filter && !stretching) {
    if (r.ik)
      throw core::InputError("--ik", 0, "there is nothing to repair: give --mode or --stretch");
    return c;
  }
  ExaggerateRequest request;
  if (r.filter) {
    request.filter = *r.filter;
  } else {
    if (r.stretchRanges.empty())
      throw core::InputError("--stretch-frames", 0, "give the frames a:b to stretch over");
    checkFrameRanges(r.stretchRanges, p.frameCount(), "--stretch-frames");
    FitRequest fit;
    fit.stretch = r.stretch;
    fit.joints = c.trajectoryJoints;
    fit.ranges = r.stretchRanges;
    request.fit = fit;
    c.pathFirst = r.stretchRanges.front().first;
    c.pathLast = r.stretchRanges.back().last;
  }
  c.original = p;
  // With --ik, the same operation as `trajex exaggerate` (end points met after IK); without,
  // the trajectories it would follow.
  std::optional<FitReport> fitted;
  if (r.ik) {
    ExaggerateResult solved = exaggerate(take, p, request);
    c.skeleton = std::move(solved.skeleton);
    c.shown = std::move(solved.positions);
    if (solved.motion.frameCount() > 0) c.firstFrame = solved.motion.frameChannels(0);
    fitted = solved.report.fit;
  } else {
    ExaggerationTargets t = exaggerationTargets(take, p, request);
    c.shown = std::move(t.targets);
    if (t.fit) fitted = t.fit->report;
  }
  if (fitted)
    for (const auto& segment : fitted->segments)
      for (const auto& j : segment.joints) c.targets.push_back(j.fit.target);
  return c;
}

bool isScene(const std::string& file) {
  return core::io::extensionOf(file) == ".json";
}

}  // namespace

ShowInput showInput(const ShowRequest& r) {
  ShowInput input;
  const bool modifies = r.filter.has_value() || !std::isnan(r.stretch);
  if (isScene(r.take.file)) {
    if (modifies || !r.more.empty())
      throw core::InputError(r.take.file, 0,
                             "a scene sets its characters' filters itself; --mode, --stretch and "
                             "--add apply to takes");
    const scene::Scene s = scene::readScene(r.take.file);
    input.inputPaths.push_back(r.take.file);
    const ComposeResult composed = compose(s);
    for (std::size_t i = 0; i < composed.characters.size(); ++i) {
      const ComposedCharacter& placed = composed.characters[i];
      ShownCharacter c = fromTake(placed.take, r, r.joints, false);
      c.name = placed.name;
      c.ageYears = bodyAge(s.characters[i]);
      input.frameTime = placed.take.motion.frameTime();
      input.characters.push_back(std::move(c));
      input.inputPaths.push_back(placed.take.motionPath);
    }
    return input;
  }
  const core::io::Take first = load(r.take);
  input.frameTime = first.motion.frameTime();
  input.inputPaths = inputsOf(first);
  input.characters.push_back(fromTake(first, r, r.joints, true));
  // More takes stand beside the first, across its direction of travel, in its length unit.
  const ShownCharacter& lead = input.characters[0];
  double height = 0;
  for (int j = 0; j < lead.shown.jointCount(); ++j)
    height = std::max(height, lead.shown.position(j, 0).y() - lead.shown.position(0, 0).y());
  const Eigen::Vector3d leadStart(lead.shown.position(0, 0).x(), 0, lead.shown.position(0, 0).z());
  const double leadMetres = lead.metresPerUnit;
  for (std::size_t i = 0; i < r.more.size(); ++i) {
    const core::io::Take take = load({r.more[i], "", r.take.fps});
    for (const std::string& path : inputsOf(take)) input.inputPaths.push_back(path);
    ShownCharacter c = fromTake(take, r, {}, true);
    const double scale = c.metresPerUnit / leadMetres;
    const Eigen::Vector3d shift(0, 0, -1.2 * std::max(height, 1e-9) * static_cast<double>(i + 1));
    auto place = [&](core::Trajectories& p) {
      const Eigen::Vector3d start = p.position(0, 0) * scale;
      for (int f = 0; f < p.frameCount(); ++f)
        for (int j = 0; j < p.jointCount(); ++j)
          p.setPosition(j, f,
                        p.position(j, f) * scale - Eigen::Vector3d(start.x(), 0, start.z()) +
                            leadStart + shift);
    };
    place(c.shown);
    if (c.original) place(*c.original);
    for (auto& t : c.targets) t = t * scale + shift;
    c.metresPerUnit = leadMetres;
    input.characters.push_back(std::move(c));
  }
  return input;
}

std::vector<int> videoFrames(int first, int last, double frameTime, double videoFps) {
  if (!(videoFps > 0) || !std::isfinite(videoFps))
    throw core::InputError("--video-fps", 0, "expected a positive frame rate");
  const double span = (last - first) * frameTime;
  std::vector<int> out;
  for (int k = 0; k / videoFps <= span + 1e-9; ++k)
    out.push_back(std::min(last, first + static_cast<int>(std::lround(k / videoFps / frameTime))));
  return out;
}

namespace {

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

PlotData plotData(const core::io::Take& take, const PlotRequest& r) {
  PlotData d;
  d.kind = r.kind;
  d.jointNames = jointNames(take.skeleton);
  d.frameTime = take.motion.frameTime();
  d.metresPerUnit = take.skeleton.lengthUnit().metresPerUnit;
  d.positions = positions(take);
  const bool bones = r.kind == PlotKind::BoneLength;
  d.joints = findJoints(take.skeleton,
                        r.joints.empty() && !bones
                            ? namesOf(take.skeleton, core::handsAndFeet(take.skeleton))
                            : r.joints,
                        "--joints");
  FilterRequest f = r.filter.value_or(FilterRequest{});
  const std::string sigma = f.params.sigma.toString();
  switch (r.kind) {
    case PlotKind::Trajectory:
      if (r.filter) d.filtered = filter(take, d.positions, f).filtered;
      d.title = r.filter ? "Joint trajectories, " + std::string(core::choiceName(f.mode)) +
                               " filter, sigma " + sigma
                         : "Joint trajectories";
      break;
    case PlotKind::Response:
      d.response =
          core::logResponse(d.positions, f.params.sigma, take.motion.fps(), f.params.boundary);
      d.title = "LoG response, sigma " + sigma;
      break;
    case PlotKind::BoneLength: {
      const core::Trajectories filtered = filter(take, d.positions, f).filtered;
      d.bonesBefore = core::boneLengths(take.skeleton, d.positions, filtered);
      if (r.ik) {
        const core::IkResult solved = core::solveIk(take.skeleton, take.motion, filtered);
        const core::io::Take bvh = core::io::toBvh(take);
        d.bonesAfter = alignBones(
            *d.bonesBefore, take.skeleton,
            core::boneLengths(solved.skeleton, positions(bvh), solved.positions), solved.skeleton);
      }
      d.title = "Bone-length change, " + std::string(core::choiceName(f.mode)) + " filter, sigma " +
                sigma + (d.bonesAfter ? ": before IK and after (dashed)" : "");
      break;
    }
    case PlotKind::Segments: {
      segmentation::SegmentRequest request;
      const SegmentResult s = segment(take, d.positions, request);
      d.cue = s.cue;
      std::vector<int> cuts = s.cuts;
      if (!r.segmentsFile.empty()) {
        int frames = 0;
        cuts = segmentation::readPredictedCuts(r.segmentsFile, &frames);
        if (frames != take.motion.frameCount())
          throw core::InputError(r.segmentsFile, 0,
                                 "the segments cover " + std::to_string(frames) +
                                     " frames but the take has " +
                                     std::to_string(take.motion.frameCount()));
      }
      d.segments = segmentation::segmentsFromCuts(cuts, take.motion.frameCount(), d.cue);
      d.title = "Segmentation cue (" + d.cue.name + "), " + std::to_string(d.segments.size()) +
                " segments";
      break;
    }
  }
  return d;
}

}  // namespace trajex::ops
