#include "trajex/ops/exaggerate.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "trajex/core/easing.h"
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
  ik.footSpeedLimit = core::kExaggeratedFootSpeedLimit;
  ik.jointLimits = request.jointLimits;
  ik.threads = request.threads;
  ik.progress = request.progress;
  // Each pass solves from the same input: its positions and planted feet found once.
  ik.inputPositions = &positions;
  if (request.keepFeet)
    ik.contacts = core::detectFootContacts(take.skeleton, positions, take.motion.fps());
  if (request.previewFrames) {
    ik.solveOnly = {*request.previewFrames};
    // The passes that meet the end points re-aim a moved joint from its range's first frame to
    // the end of its return (or of the take, when the edit is carried on): when that reaches
    // the chunks previewed (their run-in included), their end frames are solved too, so the
    // passes run as in the whole solve.
    if (t.fit) {
      const int frames = take.motion.frameCount();
      const int chunk = core::kIkChunkFrames;
      const int from =
          std::max(0, request.previewFrames->first) / chunk * chunk - core::kIkRunInFrames;
      const int to = (std::min(frames - 1, request.previewFrames->last) / chunk + 1) * chunk - 1;
      for (const core::SegmentFit& seg : t.fit->segments) {
        const core::FrameRange shifted =
            core::shiftedFrames(request.fit->options, take.motion.fps(), seg.range, frames);
        if (shifted.first <= to && std::max(shifted.last, seg.range.last) >= from)
          ik.solveOnly.push_back({seg.range.last, seg.range.last});
      }
    }
  }
  std::vector<double> plainWeights;  // the moved joints' weight without the end frames' swell
  if (t.fit) {
    // The joints whose end points were set matter most: the rest of the body gives way. Around
    // each end frame their weight swells smoothly (by kEndPointFirstWeightGain, then more while
    // the end point is missed), so the end point itself is all but a constraint while the
    // frames around it stay smooth.
    const int n = take.skeleton.jointCount();
    const int frames = take.motion.frameCount();
    ik.frameWeights.assign(static_cast<std::size_t>(n) * frames, 1.0);
    for (const core::SegmentFit& seg : t.fit->segments)
      for (const core::JointFit& j : seg.joints)
        for (int f = 0; f < frames; ++f) {
          double& w = ik.frameWeights[static_cast<std::size_t>(f) * n + j.joint];
          w = std::max(w, request.movedJointWeight);
        }
    // The joints a moved one carries along (its hand and fingers, ops::fitEndPoints) follow it
    // without pulling: at full weight, five joints a stretch cannot reach drag the body after
    // them.
    for (int d : t.fit->carriedJoints)
      for (int f = 0; f < frames; ++f)
        ik.frameWeights[static_cast<std::size_t>(f) * n + d] = kCarriedJointWeight;
    plainWeights = ik.frameWeights;
  }
  // The moved joints' weights with a swell of `gain` around each end frame.
  auto swellWeights = [&](double gain) {
    const int n = take.skeleton.jointCount();
    const int frames = take.motion.frameCount();
    const int reach = std::max(
        1, static_cast<int>(std::lround(request.fit->options.easeInS * take.motion.fps())));
    ik.frameWeights = plainWeights;
    for (const core::SegmentFit& seg : t.fit->segments)
      for (const core::JointFit& j : seg.joints)
        for (int f = std::max(0, seg.range.last - reach);
             f <= std::min(frames - 1, seg.range.last + reach); ++f) {
          double& w = ik.frameWeights[static_cast<std::size_t>(f) * n + j.joint];
          const double u = 1 - std::abs(f - seg.range.last) / static_cast<double>(reach);
          // Geometric, so the weight grows by the same ratio each frame: a jump from 2 to 40
          // in one frame would make the IK's solution jump too.
          if (u > 0)
            w = std::max(w, request.movedJointWeight * std::pow(gain, core::smoothstep(u)));
        }
  };
  double gain = kEndPointFirstWeightGain;
  if (t.fit) swellWeights(gain);
  const double metresPerUnit = take.skeleton.lengthUnit().metresPerUnit;
  // A pass after the first re-solves only the chunks of frames whose goals it changed.
  auto solve = [&](const core::Trajectories& targets, const core::IkResult* previous = nullptr) {
    ik.previous = previous;
    try {
      return core::solveIk(take.skeleton, take.motion, targets, ik);
    } catch (const core::InputError& e) {
      throw e.within(take.motionPath);
    }
  };
  // The fitted end points, where the IK put them: the largest miss, file units (of the end
  // points solved, in a preview).
  auto worstMiss = [&](const core::IkResult& r) {
    double worst = 0;
    if (t.fit)
      for (const core::SegmentFit& seg : t.fit->segments)
        for (const core::JointFit& j : seg.joints)
          if (r.solved[seg.range.last])
            worst =
                std::max(worst, (r.positions.position(j.joint, seg.range.last) - j.target).norm());
    return worst;
  };
  core::IkResult solved = solve(t.targets);
  int passes = 1;
  if (t.fit) {
    // The body pulls a moved joint short of its end point. Each miss is handed back to the
    // joint's curve (eased like the edit) and the edited frames solved again, while that helps.
    const double tolerance = kEndPointToleranceMetres / metresPerUnit;
    const core::FitOptions& fitOptions = request.fit->options;
    core::Trajectories aimed = t.targets;
    // The rest of the body leans into the end pose over the whole edit: every joint without an
    // end point gets the place the first solve gave it on the end frame, eased in like the edit.
    // Otherwise the body bends only while the end frame's weight swells, and a point at the
    // limit of reach is met with a dart in the last frames (CMU 86_01's wrist ×2 over
    // 1000–1400: 1.8 units in a frame against 0.3 around it).
    for (const core::SegmentFit& seg : t.fit->segments) {
      std::vector<char> moved(static_cast<std::size_t>(take.skeleton.jointCount()), 0);
      for (const core::JointFit& j : seg.joints) moved[j.joint] = 1;
      for (int j = 0; j < take.skeleton.jointCount(); ++j)
        if (!moved[j])
          core::shiftEndPoint(
              aimed, take.motion.fps(), j, seg.range,
              solved.positions.position(j, seg.range.last) - aimed.position(j, seg.range.last),
              fitOptions);
    }
    const core::Trajectories leaned = aimed;
    solved = solve(aimed, &solved);
    ++passes;
    double worst = worstMiss(solved);
    // The best result so far, when the passes went on from another (a heavier end frame).
    std::optional<core::IkResult> best;
    double bestMiss = worst;
    // Each miss is handed back to the joint's curve, divided by how much of the last shift the
    // IK followed (a secant step: a joint at the edge of reach follows a fraction of it).
    std::vector<Eigen::Vector3d> lastShift, lastReached;
    while (passes < kEndPointPasses && worst > tolerance) {
      core::Trajectories next = aimed;
      std::vector<Eigen::Vector3d> shifts, reached;
      for (const core::SegmentFit& seg : t.fit->segments)
        for (const core::JointFit& j : seg.joints) {
          const Eigen::Vector3d at = solved.positions.position(j.joint, seg.range.last);
          Eigen::Vector3d shift = j.target - at;
          const std::size_t k = shifts.size();
          if (k < lastShift.size() && lastShift[k].squaredNorm() > 0)
            shift /=
                std::clamp((at - lastReached[k]).dot(lastShift[k]) / lastShift[k].squaredNorm(),
                           kEndPointLeastFollowed, 1.0);
          shifts.push_back(shift);
          reached.push_back(at);
          core::shiftEndPoint(next, take.motion.fps(), j.joint, seg.range, shift, fitOptions);
        }
      core::IkResult again = solve(next, &solved);
      ++passes;
      const double missed = worstMiss(again);
      const bool closing = missed < 0.9 * worst;
      const bool slow = !(missed < kEndPointSlowClosing * worst);
      if (closing) {
        solved = std::move(again);
        aimed = std::move(next);
        lastShift = std::move(shifts);
        lastReached = std::move(reached);
        worst = missed;
      }
      if (!slow) continue;
      if (gain >= kEndPointWeightGain) {
        if (!closing) break;  // the rest is out of reach
        continue;
      }
      // Closing in slowly or not at all: the end frames weigh ten times more, from the leaned
      // targets again (the shifts handed back so far were sized for the lighter end frames).
      if (!best || worst < bestMiss) {
        best = solved;
        bestMiss = worst;
      }
      gain = std::min(kEndPointWeightGain, gain * 10);
      swellWeights(gain);
      lastShift.clear();
      lastReached.clear();
      aimed = leaned;
      solved = solve(aimed, &solved);
      ++passes;
      worst = worstMiss(solved);
    }
    if (best && bestMiss < worst) solved = std::move(*best);
    // Held feet come first: an end point the body can meet only by dragging its planted feet
    // is out of reach. Then the moved joints keep their plain weight and the shortfall is
    // reported.
    if (request.keepFeet && solved.report.footMoveOverInput > kHeldFootMoveLimit) {
      ik.frameWeights = plainWeights;
      solved = solve(t.targets, &solved);
      ++passes;
    }
  }
  ExaggerateResult out;
  ExaggerateReport& r = out.report;
  r.file = take.motionPath;
  r.metresPerUnit = metresPerUnit;
  r.filter = t.filter;
  if (t.fit) r.fit = t.fit->report;
  IkSummary& s = r.ik;
  s.boneChangeBeforeIk = core::boneLengths(take.skeleton, positions, t.targets).maxRelative();
  s.ik = solved.report;
  s.keepFeet = request.keepFeet;
  s.endPointPasses = passes;
  double sum = 0;
  for (double v : solved.report.trackingRms) sum += v * v;
  s.trackingRms = std::sqrt(sum / std::max(1, take.skeleton.jointCount()));
  if (t.fit)
    for (const core::SegmentFit& seg : t.fit->segments)
      for (const core::JointFit& j : seg.joints) {
        const double error = (solved.positions.position(j.joint, seg.range.last) - j.target).norm();
        s.endPoints.push_back({take.skeleton.name(j.joint), seg.range.last, j.target, error,
                               error * metresPerUnit,
                               error * metresPerUnit <= kEndPointToleranceMetres});
      }
  out.skeleton = std::move(solved.skeleton);
  out.motion = std::move(solved.motion);
  out.positions = std::move(solved.positions);
  out.targets = std::move(t.targets);
  return out;
}

}  // namespace trajex::ops
