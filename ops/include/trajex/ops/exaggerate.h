#pragma once

// Rigid exaggeration: a whole-take filter or an end-point fit, then IK puts the bones back to
// their lengths. The desktop application, scenes, batch and `trajex exaggerate` all run this.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "trajex/core/ik.h"
#include "trajex/core/io/take.h"
#include "trajex/ops/filter.h"
#include "trajex/ops/fit.h"

namespace trajex::ops {

// The IK weight of joints whose end points were set, relative to the rest of the body: twice
// any other joint's over the range, so a stretch the arm cannot reach bends the body at the
// waist instead of pulling it off its feet into one diagonal line; the end frame itself weighs
// kEndPointWeightGain times more (see below).
inline constexpr double kMovedJointWeight = 2;
// The IK weight of the joints a moved one carries along (below it, without targets of their own).
inline constexpr double kCarriedJointWeight = 0.1;

struct ExaggerateRequest {
  std::optional<FilterRequest> filter;  // a whole-take filter, or
  std::optional<FitRequest> fit;        // moved end points
  bool keepFeet = false;
  bool jointLimits = false;
  int threads = 0;  // IK threads; 0: TBB's default
  double movedJointWeight = kMovedJointWeight;
  // A preview: the IK solved only around these frames (core::IkOptions::solveOnly), where it is
  // the whole solve's; the result elsewhere is the input's pose and the report covers the
  // frames solved. The end frames are solved too where the passes that meet the end points
  // re-aim frames there, so those run as in the whole solve (whether held feet then take the
  // plain weights is decided on the frames solved).
  std::optional<core::FrameRange> previewFrames;
  // Chunks of IK frames done and their total; returning false cancels (core::IkCancelled).
  std::function<bool(int done, int total)> progress;
};

// A reachable end point is met after IK within this distance; the IK is run again on the
// edited frames, with the miss handed back to the curve, up to kEndPointPasses times in all.
inline constexpr double kEndPointToleranceMetres = 1e-3;
inline constexpr int kEndPointPasses = 6;
// With held feet, no foot joint may move faster than this × the input's fastest move of it; an
// end point that would need more is left short (see exaggerate).
inline constexpr double kHeldFootMoveLimit = 1.2;
// How much more an end point weighs on its own frame than the moved joint elsewhere: at first,
// and at most. A lighter swell keeps the frames around the end frame smooth (CMU 02_05's punch
// ×5: the body jolted at 2 × the seam bound with 1000, 0.9 × with 100, once it leans into the
// end pose); a pass that closes in on the end point by less than kEndPointSlowClosing of its
// miss raises it tenfold.
inline constexpr double kEndPointFirstWeightGain = 100;
inline constexpr double kEndPointWeightGain = 1000;
inline constexpr double kEndPointSlowClosing = 0.5;
// The least share of a shift of its curve that a moved joint is taken to follow (the secant step
// of the passes that meet end points divides the miss by the share it followed last).
inline constexpr double kEndPointLeastFollowed = 0.2;

struct EndPointAfterIk {
  std::string joint;
  int frame = 0;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double error = 0;        // file units
  double errorMetres = 0;  // the shortfall, when not reached
  bool reached = false;    // within kEndPointToleranceMetres
};

struct IkSummary {
  double boneChangeBeforeIk = 0;  // largest relative bone-length change of the targets
  core::IkReport ik;
  double trackingRms = 0;  // over all joints, file units
  std::vector<EndPointAfterIk> endPoints;
  int endPointPasses = 0;  // IK solves run to meet the end points
  bool keepFeet = false;
};

struct ExaggerateReport {
  std::string file;
  double metresPerUnit = 1;
  std::optional<FilterReport> filter;
  std::optional<FitReport> fit;
  IkSummary ik;
};

struct ExaggerateResult {
  core::Skeleton skeleton;       // BVH-compatible: the input's for BVH, the CMU layout for ASF
  core::Motion motion;           // after IK
  core::Trajectories targets;    // what the IK followed (the filtered or fitted trajectories)
  core::Trajectories positions;  // after IK
  ExaggerateReport report;
};

// `positions` are the take's own (ops::positions).
ExaggerateResult exaggerate(const core::io::Take& take, const core::Trajectories& positions,
                            const ExaggerateRequest& request);

// The trajectories an exaggeration asks the IK to follow, without the IK, and the joints whose
// end points it moves.
struct ExaggerationTargets {
  core::Trajectories targets;
  std::optional<FilterReport> filter;
  std::optional<FitResult> fit;
  std::vector<int> movedJoints;
};
ExaggerationTargets exaggerationTargets(const core::io::Take& take,
                                        const core::Trajectories& positions,
                                        const ExaggerateRequest& request);

}  // namespace trajex::ops
