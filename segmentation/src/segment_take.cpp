#include "trajex/segmentation/segment_take.h"

#include <algorithm>
#include <cmath>

#include "trajex/core/convolution.h"

namespace trajex::segmentation {

namespace {

SegmentResult segmentByCue(const SegmentInput& in, const SegmentRequest& request, CueKind kind) {
  const double fps = in.motion.fps();
  CueOptions cueOptions = request.cue;
  cueOptions.kind = kind;
  if (!request.vote) {
    Cue cue = computeCue(in.skeleton, in.positions, fps, cueOptions);
    std::vector<int> cuts =
        joinTransitions(findCuts(cue, fps, request.cuts), in.skeleton, in.positions, fps,
                        request.cuts.minSegmentS, request.cuts.transitions);
    return {std::move(cue), std::move(cuts)};
  }
  std::vector<Cue> cues;
  for (const core::Sigma& sigma : cueOptions.sigmas) {
    CueOptions one = cueOptions;
    one.sigmas = {sigma};
    cues.push_back(computeCue(in.skeleton, in.positions, fps, one));
  }
  return {meanCue(cues),
          joinTransitions(voteCuts(cues, fps, request.cuts, request.voting), in.skeleton,
                          in.positions, fps, request.cuts.minSegmentS, request.cuts.transitions)};
}

}  // namespace

SegmentResult segmentByBodyCue(const SegmentInput& in, const SegmentRequest& r) {
  return segmentByCue(in, r, CueKind::Body);
}
SegmentResult segmentByLogCue(const SegmentInput& in, const SegmentRequest& r) {
  return segmentByCue(in, r, CueKind::Log);
}
SegmentResult segmentByBonesCue(const SegmentInput& in, const SegmentRequest& r) {
  return segmentByCue(in, r, CueKind::Bones);
}
SegmentResult segmentByCombinedCue(const SegmentInput& in, const SegmentRequest& r) {
  return segmentByCue(in, r, CueKind::Combined);
}

SegmentResult segmentByExtrema(const SegmentInput& in, const SegmentRequest& request) {
  const double fps = in.motion.fps();
  const CueOptions& cueOptions = request.cue;
  // The combined cue's features, read twice: tested as the combined cue is, and as how strongly
  // the body responds to the filter, frame by frame (their mean), smoothed so that single steps
  // or punches are not extrema of their own.
  std::vector<FeatureGroup> groups;
  groups.push_back(
      {cueFeatures(in.skeleton, in.positions, fps, CueKind::Combined, cueOptions.sigmas),
       cueOptions.spreadFloor});
  Cue cue{"extrema", meanSignificance(groups, cueOptions.windowsS, fps)};
  const Eigen::MatrixXd& features = groups.front().features;
  const int n = static_cast<int>(features.rows());
  std::vector<double> activity(static_cast<std::size_t>(n));
  for (int f = 0; f < n; ++f) activity[f] = features.cols() ? features.row(f).mean() : 0.0;
  const double shortest = *std::min_element(cueOptions.windowsS.begin(), cueOptions.windowsS.end());
  std::vector<double> smooth(activity.size());
  core::convolve(
      activity,
      core::gaussianKernel(std::clamp(0.25 * shortest * fps, 1.0, std::max(1.0, 1.0 * n))),
      core::Boundary::Hold, smooth);
  // An activity change is a step in the response, so its extremum is one of the response's
  // slope: rising into a livelier activity, falling into a calmer one. Each candidate carries
  // the significance at its frame; the strongest are kept, at least the minimum segment length
  // apart, as findCuts keeps peaks.
  std::vector<double> slope(smooth.size(), 0.0);
  for (int f = 1; f + 1 < n; ++f) slope[f] = std::abs(smooth[f + 1] - smooth[f - 1]);
  Cue candidates{cue.name, std::vector<double>(static_cast<std::size_t>(n), 0.0)};
  for (int f = 2; f + 2 < n; ++f)
    if (slope[f] >= slope[f - 1] && slope[f] > slope[f + 1]) candidates.values[f] = cue.values[f];
  CutOptions cutOptions = request.cuts;
  cutOptions.prominence = 0;  // isolated candidates: every one is its own peak
  std::vector<int> cuts =
      joinTransitions(findCuts(candidates, fps, cutOptions), in.skeleton, in.positions, fps,
                      cutOptions.minSegmentS, cutOptions.transitions);
  return {std::move(cue), std::move(cuts)};
}

SegmentResult segmentTake(const core::Skeleton& skeleton, const core::Motion& motion,
                          const core::Trajectories& positions, const SegmentRequest& request) {
  return core::choiceRow(request.method).run({skeleton, motion, positions}, request);
}

}  // namespace trajex::segmentation
