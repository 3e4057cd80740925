#include "trajex/ops/fit.h"

#include <fmt/core.h>

#include <cmath>
#include <set>

#include "trajex/core/error.h"

namespace trajex::ops {

namespace {
// Joints below a moved one that have no target of their own move with their nearest moved
// ancestor: a stretched wrist carries the hand and fingers along, instead of leaving their
// targets where the hand was (the IK would then twist the hand towards them at the end frame).
std::vector<int> carryDescendants(const core::Skeleton& skeleton, const core::Trajectories& input,
                                  core::FitResult& fit) {
  std::vector<int> carried;
  const int n = skeleton.jointCount();
  std::vector<char> moved(static_cast<std::size_t>(n), 0), targeted(moved);
  for (const core::SegmentFit& s : fit.segments)
    for (const core::JointFit& j : s.joints) {
      targeted[j.joint] = 1;
      if (j.method != core::FitMethod::Unchanged) moved[j.joint] = 1;
    }
  for (int j = 0; j < n; ++j) {
    if (targeted[j]) continue;
    int carrier = skeleton.parent(j);
    while (carrier >= 0 && !moved[carrier]) carrier = skeleton.parent(carrier);
    if (carrier < 0) continue;
    fit.positions.joint(j) = input.joint(j) + (fit.positions.joint(carrier) - input.joint(carrier));
    carried.push_back(j);
  }
  return carried;
}
}  // namespace

FitResult fitEndPoints(const core::io::Take& take, const core::Trajectories& positions,
                       const FitRequest& request) {
  const int frames = take.motion.frameCount();
  if (frames < 2)
    throw core::InputError(take.motionPath, 0, "the take has a single frame; nothing to stretch");
  if (!request.given())
    throw core::InputError(
        "--target", 0, "give end points with --target JOINT=x,y,z or a factor with --stretch K");
  if (const auto& given = request.options.sigmaRange) {
    if (given->first.unit != given->second.unit)
      throw core::InputError("--sigma-range", 0, "give both widths in the same unit");
    try {
      for (const core::Sigma& s : {given->first, given->second})
        core::checkFilterWidth(s, take.motion.fps(), frames);
    } catch (const core::InputError& e) {
      throw e.within("--sigma-range");
    }
  }
  const std::vector<core::FrameRange> ranges =
      request.ranges.empty() ? std::vector<core::FrameRange>{{0, frames - 1}} : request.ranges;
  checkFrameRanges(ranges, frames, "--frames");
  const double fps = take.motion.fps();
  FitResult out;
  core::FitResult fit;
  core::FitOptions options = request.options;
  for (int j = 0; j < take.skeleton.jointCount(); ++j)
    options.jointNames.push_back(take.skeleton.name(j));
  try {
    if (!request.targets.empty()) {
      if (ranges.size() != 1)
        throw core::InputError(
            "--target", 0, "end-point targets apply to one frame range; use --stretch for several");
      std::vector<core::EndPointTarget> targets;
      std::set<int> seen;
      for (const NamedTarget& t : request.targets) {
        const int j = findJoint(take.skeleton, t.joint, t.where);
        if (!seen.insert(j).second)
          throw core::InputError(t.where, 0, "joint '" + t.joint + "' has two targets");
        if (!t.point.allFinite())
          throw core::InputError(t.where, 0, "the target of '" + t.joint + "' is not finite");
        const double reach = kMaxTargetDistanceInHeights * take.skeleton.restHeight();
        const double distance = (t.point - positions.position(j, ranges.front().first)).norm();
        if (!(distance <= reach))
          throw core::InputError(
              t.where, 0,
              fmt::format("the target of '{}' is {:.4g} units from where the joint starts; "
                          "targets lie within {} body heights ({:.4g} units)",
                          t.joint, distance, kMaxTargetDistanceInHeights, reach));
        targets.push_back({j, t.point});
      }
      fit = core::fitEndPoints(positions, fps, ranges.front(), targets, options);
    } else {
      if (!(std::abs(request.stretch) <= kMaxStretch) || request.stretch == 0)
        throw core::InputError("--stretch", 0,
                               fmt::format("expected a factor from -{0} to {0} other than 0, "
                                           "found {1}",
                                           kMaxStretch, request.stretch));
      const std::vector<int> joints = findJoints(take.skeleton, request.joints, "--joints");
      fit = core::stretch(positions, fps, ranges, joints, request.stretch, options);
    }
  } catch (const core::InputError& e) {
    throw e.within(take.motionPath);
  }
  out.carriedJoints = carryDescendants(take.skeleton, positions, fit);
  if (!fit.positions.data().allFinite())
    throw core::InputError(request.targets.empty() ? "--stretch" : "--target", 0,
                           "the end points cannot be reached with finite trajectories");
  out.positions = std::move(fit.positions);
  out.segments = std::move(fit.segments);
  FitReport& r = out.report;
  r.options = request.options;
  // The paper's claim (end points of a range of widths near one line) over the widths given, or
  // the paper's own 0.4 to 1.0 frames.
  const core::SigmaRange claim = request.options.sigmaRange.value_or(core::SigmaRange{});
  for (const core::SegmentFit& s : out.segments) {
    FitSegmentReport seg{s.range, {}};
    for (const core::JointFit& j : s.joints) {
      const double stray =
          j.method == core::FitMethod::Unchanged
              ? 0.0
              : core::measureEndPointLine(positions, fps, j.joint, s.range, claim.first,
                                          claim.second, 7, request.options.boundary)
                    .maxDistanceOverChord;
      seg.joints.push_back({take.skeleton.name(j.joint), j, stray});
      r.maxEndError = std::max(r.maxEndError, j.endError);
    }
    r.segments.push_back(std::move(seg));
  }
  return out;
}

}  // namespace trajex::ops
