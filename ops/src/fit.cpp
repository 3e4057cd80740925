#include "trajex/ops/fit.h"

#include <set>

#include "trajex/core/error.h"

namespace trajex::ops {

FitResult fitEndPoints(const core::io::Take& take, const core::Trajectories& positions,
                       const FitRequest& request) {
  const int frames = take.motion.frameCount();
  if (frames < 2)
    throw core::InputError(take.motionPath, 0, "the take has a single frame; nothing to stretch");
  if (!request.given())
    throw core::InputError(
        "--target", 0, "give end points with --target JOINT=x,y,z or a factor with --stretch K");
  if (request.options.sigma1.unit != request.options.sigma2.unit)
    throw core::InputError("--sigma-range", 0, "give both widths in the same unit");
  const std::vector<core::FrameRange> ranges =
      request.ranges.empty() ? std::vector<core::FrameRange>{{0, frames - 1}} : request.ranges;
  checkFrameRanges(ranges, frames, "--frames");
  const double fps = take.motion.fps();
  FitResult out;
  core::FitResult fit;
  try {
    if (!request.targets.empty()) {
      if (ranges.size() != 1)
        throw core::InputError(
            "--target", 0, "end-point targets apply to one frame range; use --stretch for several");
      std::vector<core::EndPointTarget> targets;
      std::set<int> seen;
      for (const NamedTarget& t : request.targets) {
        const int j = findJoint(take.skeleton, t.joint, "--target");
        if (!seen.insert(j).second)
          throw core::InputError("--target", 0, "joint '" + t.joint + "' has two targets");
        if (!t.point.allFinite())
          throw core::InputError("--target", 0, "the target of '" + t.joint + "' is not finite");
        targets.push_back({j, t.point});
      }
      fit = core::fitEndPoints(positions, fps, ranges.front(), targets, request.options);
    } else {
      if (!std::isfinite(request.stretch))
        throw core::InputError("--stretch", 0, "expected a finite stretch factor");
      const std::vector<int> joints = findJoints(take.skeleton, request.joints, "--joints");
      fit = core::stretch(positions, fps, ranges, joints, request.stretch, request.options);
    }
  } catch (const core::InputError& e) {
    throw e.within(take.motionPath);
  }
  out.positions = std::move(fit.positions);
  out.segments = std::move(fit.segments);
  FitReport& r = out.report;
  r.options = request.options;
  for (const core::SegmentFit& s : out.segments) {
    FitSegmentReport seg{s.range, s.bodyWeight, {}};
    for (const core::JointFit& j : s.joints) {
      const core::EndPointLine line =
          core::measureEndPointLine(positions, fps, j.joint, s.range, request.options.sigma1,
                                    request.options.sigma2, 7, request.options.boundary);
      seg.joints.push_back({take.skeleton.name(j.joint), j, line.maxDistanceOverChord});
      r.maxEndError = std::max(r.maxEndError, j.endError);
    }
    r.segments.push_back(std::move(seg));
  }
  return out;
}

}  // namespace trajex::ops
