#include "trajex/ops/exaggerate.h"

#include <cmath>

#include "trajex/core/error.h"

namespace trajex::ops {

ExaggerationTargets exaggerationTargets(const core::io::Take& take,
                                        const core::Trajectories& positions,
                                        const ExaggerateRequest& request) {
  if (request.filter.has_value() == request.fit.has_value())
    throw core::InputError("exaggerate", 0,
                           "choose one: --target JOINT=x,y,z, --stretch K, or a whole-take filter "
                           "(--amount A [--mode cartoon] or --mode seed, with --sigma)");
  ExaggerationTargets out;
  if (request.filter) {
    FilterResult f = filter(take, positions, *request.filter);
    out.targets = std::move(f.filtered);
    out.filter = f.report;
    return out;
  }
  FitResult fit = fitEndPoints(take, positions, *request.fit);
  out.targets = fit.positions;
  for (const core::SegmentFit& s : fit.segments)
    for (const core::JointFit& j : s.joints)
      if (std::find(out.movedJoints.begin(), out.movedJoints.end(), j.joint) ==
          out.movedJoints.end())
        out.movedJoints.push_back(j.joint);
  out.fit = std::move(fit);
  return out;
}

ExaggerateResult exaggerate(const core::io::Take& take, const core::Trajectories& positions,
                            const ExaggerateRequest& request) {
  if (!std::isfinite(request.movedJointWeight) || request.movedJointWeight <= 0)
    throw core::InputError("moved joint weight", 0, "expected a positive number");
  ExaggerationTargets t = exaggerationTargets(take, positions, request);
  core::IkOptions ik;
  ik.keepFeet = request.keepFeet;
  ik.jointLimits = request.jointLimits;
  ik.threads = request.threads;
  ik.progress = request.progress;
  if (!t.movedJoints.empty()) {
    // The joints whose end points were set matter most: the rest of the body gives way.
    ik.jointWeights.assign(static_cast<std::size_t>(take.skeleton.jointCount()), 1.0);
    for (int j : t.movedJoints) ik.jointWeights[j] = request.movedJointWeight;
  }
  core::IkResult solved;
  try {
    solved = core::solveIk(take.skeleton, take.motion, t.targets, ik);
  } catch (const core::InputError& e) {
    throw e.within(take.motionPath);
  }
  ExaggerateResult out;
  ExaggerateReport& r = out.report;
  r.file = take.motionPath;
  r.filter = t.filter;
  if (t.fit) r.fit = t.fit->report;
  IkSummary& s = r.ik;
  s.boneChangeBeforeIk = core::boneLengths(take.skeleton, positions, t.targets).maxRelative();
  s.ik = solved.report;
  s.keepFeet = request.keepFeet;
  double sum = 0;
  for (double v : solved.report.trackingRms) sum += v * v;
  s.trackingRms = std::sqrt(sum / std::max(1, take.skeleton.jointCount()));
  if (t.fit)
    for (const core::SegmentFit& seg : t.fit->segments)
      for (const core::JointFit& j : seg.joints)
        s.endPoints.push_back(
            {take.skeleton.name(j.joint), seg.range.last, j.target,
             (solved.positions.position(j.joint, seg.range.last) - j.target).norm()});
  out.skeleton = std::move(solved.skeleton);
  out.motion = std::move(solved.motion);
  out.positions = std::move(solved.positions);
  out.targets = std::move(t.targets);
  return out;
}

}  // namespace trajex::ops
