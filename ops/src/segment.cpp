#include "trajex/ops/segment.h"

#include <algorithm>
#include <cmath>

#include "trajex/core/error.h"
#include "trajex/core/limits.h"
#include "trajex/segmentation/segments_io.h"

namespace trajex::ops {

SegmentResult segment(const core::io::Take& take, const core::Trajectories& positions,
                      const segmentation::SegmentRequest& request) {
  const segmentation::CutOptions& c = request.cuts;
  // A minimum longer than the take only means no cut (one segment); findCuts clamps it to the
  // take's frames, so no length overflows.
  if (!(c.minSegmentS >= 0 && c.minSegmentS <= core::kMaxFrames * core::kMaxFrameTime))
    throw core::InputError("--min-length", 0, "expected a duration of 0 s or more");
  if (request.cue.windowsS.empty())
    throw core::InputError("--window", 0, "give at least one window length");
  for (double w : request.cue.windowsS)
    if (!(std::isfinite(w) && w > 0 && w <= core::kMaxFrames * core::kMaxFrameTime))
      throw core::InputError("--window", 0, "expected a positive number of seconds");
  if (!(std::isfinite(request.cue.spreadFloor) && request.cue.spreadFloor > 0))
    throw core::InputError("--spread-floor", 0, "expected a positive number");
  if (!(std::isfinite(request.cue.poseFloor) && request.cue.poseFloor > 0))
    throw core::InputError("--pose-floor", 0, "expected a positive number");
  if (request.cue.sigmas.empty()) throw core::InputError("--sigma", 0, "give a filter width");
  segmentation::SegmentResult r;
  try {
    r = segmentation::segmentTake(take.skeleton, take.motion, positions, request);
  } catch (const core::InputError& e) {
    throw e.within(take.motionPath);
  }
  SegmentResult out;
  out.segments = segmentation::segmentsFromCuts(r.cuts, take.motion.frameCount(), r.cue);
  out.cue = std::move(r.cue);
  out.cuts = std::move(r.cuts);
  return out;
}

EvaluateReport evaluate(const EvaluateRequest& request, const std::vector<int>& predicted,
                        int frames, const std::string& predictedSource) {
  if (!std::isfinite(request.toleranceS) || request.toleranceS < 0)
    throw core::InputError("--tolerance", 0, "expected a duration of 0 s or more");
  if (!std::isfinite(request.fps) || request.fps <= 0)
    throw core::InputError("--fps", 0, "expected a positive frame rate");
  EvaluateReport out;
  out.trial = request.trial;
  out.toleranceS = request.toleranceS;
  int trueFrames = 0;
  out.truth = segmentation::readTruthCuts(request.labels, request.trial, &trueFrames);
  if (frames != trueFrames)
    throw core::InputError(predictedSource, 0,
                           "the segments cover " + std::to_string(frames) + " frames but trial " +
                               request.trial + " has " + std::to_string(trueFrames));
  if (!(request.toleranceS > 0 && std::isfinite(request.toleranceS)))
    throw core::InputError("--tolerance", 0, "expected a positive duration");
  // In frames, at most the take's: any wider tolerance matches the same cuts.
  const int tolerance = static_cast<int>(
      std::clamp(std::round(request.toleranceS * request.fps), 0.0, static_cast<double>(frames)));
  out.evaluation = segmentation::evaluateCuts(out.truth, predicted, tolerance);
  return out;
}

EvaluateReport evaluateFile(const EvaluateRequest& request, const std::string& segmentsCsv) {
  int frames = 0;
  const std::vector<int> predicted = segmentation::readPredictedCuts(segmentsCsv, &frames);
  return evaluate(request, predicted, frames, segmentsCsv);
}

}  // namespace trajex::ops
