#pragma once

// Filtering every joint trajectory of a take (no IK): the seed or cartoon filter, the LoG
// response and the bone-length change the filter causes.

#include <optional>

#include "trajex/core/endpoint_fit.h"
#include "trajex/core/filter_modes.h"
#include "trajex/core/io/take.h"
#include "trajex/core/trajectory_filter.h"

namespace trajex::ops {

// The cartoon amount A is limited to ±100·σ² (s²): the filter's peak gain is 1 + 0.74·A/σ².
inline constexpr double kMaxAmountOverSigmaSquared = 100;

struct FilterRequest {
  core::FilterMode mode = core::FilterMode::Cartoon;
  core::FilterParams params;  // σ, amount (NaN: the mode's default), boundary; fps from the take
  bool response = false;      // also the LoG response j ⊗ G''_σ
  bool boneLengths = false;   // also the filtered bones' lengths
  // Only these frames, filtered as a clip of their own (the boundary at its ends; the seed filter
  // translated to start where each joint is at the range's first frame), as the exaggeration
  // paper filters a motion segment. Empty: the whole take.
  std::optional<core::FrameRange> range;
};

struct FilterReport {
  core::FilterMode mode = core::FilterMode::Cartoon;
  core::Sigma sigma;
  double sigmaFrames = 0;
  double amount = 0;  // the cartoon amplitude used (s²); NaN for modes without one
  core::Boundary boundary = core::Boundary::Reflect;
  double maxBoneChange = 0;  // largest relative bone-length change before any IK
};

struct FilterResult {
  int firstFrame = 0;  // the take's frame of row 0 (the range's first frame)
  core::Trajectories filtered;
  std::optional<core::Trajectories> response;
  std::optional<core::BoneLengthSignals> bones;
  FilterReport report;
};

// The filter's parameters for `take` (its frame rate) over `frames` frames, after the checks
// every filter of a take makes: σ against the frames (--sigma), the amount's bound and a mode
// that takes none (--amount).
core::FilterParams filterParams(const core::io::Take& take, int frames,
                                const FilterRequest& request);
// The report of a filter run with `params` (without the bone-length change).
FilterReport describeFilter(const FilterRequest& request, const core::FilterParams& params);

FilterResult filter(const core::io::Take& take, const core::Trajectories& positions,
                    const FilterRequest& request);

}  // namespace trajex::ops
