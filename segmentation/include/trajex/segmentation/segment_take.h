#pragma once

// One entry point for every segmentation method, chosen from one table, so the command line,
// batch, the desktop application and reports name and run them the same way. Adding a method is
// a row here and its function in a file of its own.

#include <span>
#include <string_view>
#include <vector>

#include "trajex/core/choices.h"
#include "trajex/segmentation/barbic.h"
#include "trajex/segmentation/segmentation.h"

namespace trajex::segmentation {

enum class SegmentMethod { Body, Log, Bones, Combined, Extrema, Pca, Ppca };

struct SegmentRequest {
  SegmentMethod method = SegmentMethod::Body;
  CueOptions cue;  // the filter-response methods (cue.kind follows `method`)
  CutOptions cuts;
  bool vote = false;  // with several cue.sigmas: each width cuts on its own, cuts are voted on
  VoteOptions voting;
  PcaOptions pca;
  PpcaOptions ppca;
};

struct SegmentResult {
  Cue cue;  // what the cuts were read from, for plots
  std::vector<int> cuts;
};

struct SegmentInput {
  const core::Skeleton& skeleton;
  const core::Motion& motion;
  const core::Trajectories& positions;  // world joint positions of the motion
};

using SegmentFunction = SegmentResult (*)(const SegmentInput& input, const SegmentRequest& request);

struct SegmentMethodRow {
  SegmentMethod value;
  std::string_view name;
  std::string_view help;
  bool readsFilterResponse;  // the --sigma, --window, --min-length, --threshold options apply
  SegmentFunction run;
};

// The significance of a change in the LoG response and the body's pose (the default), in the
// response alone, in the bone-length change the cartoon filter causes, or in both
// (segment_take.cpp).
SegmentResult segmentByBodyCue(const SegmentInput& input, const SegmentRequest& request);
SegmentResult segmentByLogCue(const SegmentInput& input, const SegmentRequest& request);
SegmentResult segmentByBonesCue(const SegmentInput& input, const SegmentRequest& request);
SegmentResult segmentByCombinedCue(const SegmentInput& input, const SegmentRequest& request);
// The paper's own reading: a take is cut at extrema of its filter response and of the
// bone-length change the filter causes. Both, summed over joints and bones and smoothed over a
// quarter of the shortest window, step where the activity changes; the candidates are the
// extrema of their slope, and a candidate is a cut where the combined cue passes the same
// significance test (segment_take.cpp).
SegmentResult segmentByExtrema(const SegmentInput& input, const SegmentRequest& request);
// Barbič et al. 2004 on the joint rotations (barbic.cpp).
SegmentResult segmentByPca(const SegmentInput& input, const SegmentRequest& request);
SegmentResult segmentByPpca(const SegmentInput& input, const SegmentRequest& request);

inline constexpr SegmentMethodRow kSegmentMethods[] = {
    {SegmentMethod::Body, "body", "the LoG response and the body's pose and travel (default)", true,
     segmentByBodyCue},
    {SegmentMethod::Log, "log", "the LoG response", true, segmentByLogCue},
    {SegmentMethod::Bones, "bones", "the bone-length change the cartoon filter causes", true,
     segmentByBonesCue},
    {SegmentMethod::Combined, "combined", "log and bones features side by side", true,
     segmentByCombinedCue},
    {SegmentMethod::Extrema, "extrema",
     "the paper's reading: extrema of the response and bone change that pass the same test", true,
     segmentByExtrema},
    {SegmentMethod::Pca, "pca", "Barbic et al. 2004, PCA projection error on joint rotations",
     false, segmentByPca},
    {SegmentMethod::Ppca, "ppca", "Barbic et al. 2004, PPCA Mahalanobis distance", false,
     segmentByPpca},
};

}  // namespace trajex::segmentation

namespace trajex::core {
template <>
struct Choices<segmentation::SegmentMethod> {
  static constexpr std::string_view what = "segmentation method";
  static std::span<const segmentation::SegmentMethodRow> rows() {
    return segmentation::kSegmentMethods;
  }
};
}  // namespace trajex::core

namespace trajex::segmentation {

// Runs the request's method.
SegmentResult segmentTake(const core::Skeleton& skeleton, const core::Motion& motion,
                          const core::Trajectories& positions, const SegmentRequest& request);

}  // namespace trajex::segmentation
