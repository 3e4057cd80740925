#pragma once

// Moving chosen joints' end points (the exaggeration paper's σ interpolation and rigid
// rotation): absolute targets over one frame range, or a stretch K of the chord over several.

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "trajex/core/endpoint_fit.h"
#include "trajex/core/io/take.h"
#include "trajex/ops/options.h"

namespace trajex::ops {

// A stretch K is from −100 to 100 and not 0 (the end cannot be put back on its start by
// rotating the path). Targets lie within 100 body heights of the joint's start point.
inline constexpr double kMaxStretch = 100;
inline constexpr double kMaxTargetDistanceInHeights = 100;

struct FitRequest {
  std::vector<NamedTarget> targets;                           // absolute end points, or
  double stretch = std::numeric_limits<double>::quiet_NaN();  // K × the chord
  std::vector<std::string> joints;                            // for the stretch; empty: every joint
  std::vector<core::FrameRange> ranges;                       // empty: the whole take
  core::FitOptions options;  // widths, boundary, extrapolation, ease-in and return
  bool given() const { return !targets.empty() || !std::isnan(stretch); }
};

struct JointFitReport {
  std::string joint;
  core::JointFit fit;
  double lineStray = 0;  // how far the filtered end points stray from a line, over the chord
};
struct FitSegmentReport {
  core::FrameRange range;
  std::vector<JointFitReport> joints;
};
struct FitReport {
  core::FitOptions options;
  std::vector<FitSegmentReport> segments;
  double maxEndError = 0;  // file units
};

struct FitResult {
  core::Trajectories positions;
  std::vector<core::SegmentFit> segments;
  // Joints below a moved one, without targets of their own, that move with it (a wrist's hand).
  std::vector<int> carriedJoints;
  FitReport report;
};

FitResult fitEndPoints(const core::io::Take& take, const core::Trajectories& positions,
                       const FitRequest& request);

}  // namespace trajex::ops
