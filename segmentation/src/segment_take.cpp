#include "trajex/segmentation/segment_take.h"

namespace trajex::segmentation {

namespace {

SegmentResult segmentByCue(const SegmentInput& in, const SegmentRequest& request, CueKind kind) {
  const double fps = in.motion.fps();
  CueOptions cueOptions = request.cue;
  cueOptions.kind = kind;
  if (!request.vote) {
    Cue cue = computeCue(in.skeleton, in.positions, fps, cueOptions);
    std::vector<int> cuts = findCuts(cue, fps, request.cuts);
    return {std::move(cue), std::move(cuts)};
  }
  std::vector<Cue> cues;
  for (const core::Sigma& sigma : cueOptions.sigmas) {
    CueOptions one = cueOptions;
    one.sigmas = {sigma};
    cues.push_back(computeCue(in.skeleton, in.positions, fps, one));
  }
  return {meanScaledCue(cues), voteCuts(cues, fps, request.cuts, request.voting)};
}

}  // namespace

SegmentResult segmentByLogCue(const SegmentInput& in, const SegmentRequest& r) {
  return segmentByCue(in, r, CueKind::Log);
}
SegmentResult segmentByBonesCue(const SegmentInput& in, const SegmentRequest& r) {
  return segmentByCue(in, r, CueKind::Bones);
}
SegmentResult segmentByCombinedCue(const SegmentInput& in, const SegmentRequest& r) {
  return segmentByCue(in, r, CueKind::Combined);
}

SegmentResult segmentTake(const core::Skeleton& skeleton, const core::Motion& motion,
                          const core::Trajectories& positions, const SegmentRequest& request) {
  return core::choiceRow(request.method).run({skeleton, motion, positions}, request);
}

}  // namespace trajex::segmentation
