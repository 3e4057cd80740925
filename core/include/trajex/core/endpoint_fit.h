#pragma once

// Reaching a chosen end point by σ interpolation and a rigid rotation (the exaggeration paper).
//
// For joint k over frames [a, b], the seed filter (trajectory_filter.h) of the joint's trajectory
// is taken at two widths and both results are translated to start at j_k(a). Their end
// displacements d1 = s1(b) − j(a) and d2 = s2(b) − j(a) lie near one line through the start (see
// measureEndPointLine), so blending the curves, f = (1 − w)·s1 + w·s2, moves the end point along
// that line. w is chosen so |d(w)| = |P − j(a)|, then f is rotated rigidly about j(a) by the
// smallest rotation that turns d(w) onto P − j(a). So f(a) = j(a) and f(b) = P, and the shape
// changes only by the blend and the rotation.
//
// Which two widths. By default they are chosen per joint to bracket the target, so the end point
// is always interpolated, never extrapolated: the seed's gain on a smooth path is about
// √(2π)/σ (σ in frames), so a target K chords away (K = |P − j(a)| / |j(b) − j(a)|) is bracketed
// by the input itself (gain 1, the family's anchor: K = 1 gives the input back exactly) and the
// width whose gain is 2K (K > 1) or K/2 (K < 1), narrowed or widened until its measured gain lies
// beyond K. Narrow widths sharpen little and wide ones smooth the path, so the result stays close
// to a scaled copy of the input for K from 1/4 to 10. The frames around the range are the filter's
// context (the motion goes on there); the boundary rule applies only at the take's ends.
// With FitOptions::sigmaRange set, the two widths are the given ones instead (the paper's 0.4 and
// 1.0 frames), and the seed sees only the range, padded by the boundary rule.
//
// Method reported per joint:
//   interpolate — w in [0, 1];
//   extrapolate — w outside [0, 1] but within [−limit, 1 + limit] (FitOptions::extrapolation);
//   fallback    — no such w: w is clamped to that bound and the curve is also scaled about j(a)
//                 by |P − j(a)| / |d(w)|, which changes the shape; the scale is reported.
//   unchanged   — the target is the joint's own end point: the input is kept.
//
// Joints without a target keep their input trajectories: the edit is the targets' alone, and the
// IK that follows lets the rest of the body give way as far as the bones require.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "trajex/core/choices.h"
#include "trajex/core/convolution.h"
#include "trajex/core/frame_range.h"
#include "trajex/core/log_kernel.h"
#include "trajex/core/trajectories.h"

namespace trajex::core {

struct EndPointTarget {
  int joint = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

// What the frames after an edited range do.
enum class AfterEdit {
  Return,  // ease back to the input over FitOptions::blendS (C¹): the edit stays local
  Carry,   // keep the end point's displacement for the rest of the take
};
using AfterEditRow = ChoiceRow<AfterEdit>;
inline constexpr AfterEditRow kAfterEdits[] = {
    {AfterEdit::Return, "return", "ease back to the input motion over --blend (a local edit)"},
    {AfterEdit::Carry, "carry", "keep the end point's displacement for the rest of the take"},
};
template <>
struct Choices<AfterEdit> {
  static constexpr std::string_view what = "after-edit mode";
  static std::span<const AfterEditRow> rows() { return kAfterEdits; }
};

// Two seed widths in one unit.
struct SigmaRange {
  Sigma first{0.4, SigmaUnit::Frames};
  Sigma second{1.0, SigmaUnit::Frames};
};

struct FitOptions {
  std::optional<SigmaRange> sigmaRange;  // empty: two widths bracketing each target (above)
  Boundary boundary = Boundary::Hold;
  double extrapolation = 1.0;  // w may go this far beyond [0, 1] before the fallback
  // The edit's offset from the input eases in over the range's first easeInS seconds
  // (smoothstep: no velocity jump at a) and, with AfterEdit::Return, eases out over blendS
  // seconds after b (a cubic Hermite that starts with the offset's own velocity at b: C¹).
  double easeInS = 0.1;
  double blendS = 0.3;
  AfterEdit after = AfterEdit::Return;
  std::vector<std::string> jointNames;  // to name joints in messages; by index when empty
};

enum class FitMethod { Interpolate, Extrapolate, Fallback, Unchanged };
const char* fitMethodName(FitMethod m);

struct JointFit {
  int joint = 0;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  FitMethod method = FitMethod::Interpolate;
  // The two widths blended: `fromInput` when the first is the input itself (gain 1).
  bool fromInput = false;
  Sigma sigma1, sigma2;
  double weight = 0;       // w of the σ blend
  double rotationDeg = 0;  // angle of the rigid rotation about the start point
  Eigen::Vector3d rotationAxis = Eigen::Vector3d::UnitZ();
  double scale = 1;             // only the fallback scales
  double endError = 0;          // |f(b) − P| in file units
  double gain1 = 0, gain2 = 0;  // |d1|, |d2| over the chord length |j(b) − j(a)|
  double goalGain = 0;          // |P − j(a)| over the chord: K for a stretch
};

struct SegmentFit {
  FrameRange range;
  std::vector<JointFit> joints;
};

struct FitResult {
  Trajectories positions;  // every joint, every frame of the take
  std::vector<SegmentFit> segments;
};

// One segment with absolute targets; joints without one keep their trajectories. Frames before a
// keep their positions; after b they return to the input over the blend (or carry the end
// displacement), see FitOptions.
FitResult fitEndPoints(const Trajectories& positions, double fps, const FrameRange& range,
                       std::span<const EndPointTarget> targets, const FitOptions& options = {});

// Moves joint `joint`'s end point at range.last by `shift`, eased as the fit's edits are: a
// smoothstep from zero at range.first to `shift` at range.last, then back to zero over the
// blend (AfterEdit::Return) or kept (Carry). C¹ everywhere. This is how a miss after IK is
// handed back to a fitted curve, so the next solve lands on the end point.
void shiftEndPoint(Trajectories& positions, double fps, int joint, const FrameRange& range,
                   const Eigen::Vector3d& shift, const FitOptions& options = {});
// The frames shiftEndPoint changes in a take of `frames` frames: range.first to the end of the
// return (or of the take, when the edit is carried on).
FrameRange shiftedFrames(const FitOptions& options, double fps, const FrameRange& range,
                         int frames);

// Targets P_k = j_k(a) + K·(j_k(b) − j_k(a)) for the given joints (all joints when empty),
// applied to each range in turn; each range starts where the previous result left the body.
FitResult stretch(const Trajectories& positions, double fps, std::span<const FrameRange> ranges,
                  std::span<const int> joints, double factor, const FitOptions& options = {});

// The claim that makes the fit work, measured: translated end points of the seed filter for
// `steps` widths evenly spaced in [σ1, σ2] (same unit), their largest distance from the best
// fitting line through them divided by the chord length |j(b) − j(a)|, and the gains along the
// chord ((e − j(a))·c / |c|²).
struct EndPointLine {
  std::vector<double> sigmas;
  std::vector<Eigen::Vector3d> endPoints;
  std::vector<double> gains;
  double maxDistanceOverChord = 0;
  double chord = 0;
};
EndPointLine measureEndPointLine(const Trajectories& positions, double fps, int joint,
                                 const FrameRange& range, const Sigma& sigma1, const Sigma& sigma2,
                                 int steps = 7, Boundary boundary = Boundary::Hold);

}  // namespace trajex::core
