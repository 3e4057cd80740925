#pragma once

// The options of the operations as users type them — widths and durations with their unit
// ("0.1s", "6f"), frame ranges ("300:420"), joint lists, names from the choice tables — with the
// command line's defaults and bounds, and the requests they make. The command line binds its
// options to these structs and the Python module its keyword arguments, so both read a value
// the same way and refuse the same values, with errors that name the option (--sigma-range).

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "trajex/core/filter_modes.h"
#include "trajex/ops/exaggerate.h"
#include "trajex/ops/filter.h"
#include "trajex/ops/fit.h"
#include "trajex/ops/retarget.h"
#include "trajex/ops/surface.h"
#include "trajex/segmentation/segment_take.h"

namespace trajex::ops {

// The range a number option takes, inclusive.
struct Bounds {
  double lo, hi;
};
inline constexpr Bounds kExtrapolationBounds{0, 100};
inline constexpr Bounds kThreadsBounds{0, 1024};
inline constexpr Bounds kVelocityRatioBounds{1e-3, 10};
inline constexpr Bounds kSourceHeightBounds{0.3, 3};
inline constexpr Bounds kFrameRateBounds{1e-3, 1e5};
inline constexpr Bounds kWindowBounds{1e-3, 3600};
inline constexpr Bounds kSpreadFloorBounds{1e-6, 100};  // --spread-floor and --pose-floor
inline constexpr Bounds kCutScoreBounds{0, 1e3};        // --threshold and --prominence
inline constexpr Bounds kVotesBounds{0, 100};
inline constexpr Bounds kPcaKSigmaBounds{1e-3, 1e3};
inline constexpr Bounds kPpcaRiseBounds{1e-3, 1e9};

// `value` when it is within `bounds` (NaN never is), else an InputError naming the option:
// "expected a number from lo to hi, found v".
double numberWithin(double value, Bounds bounds, const std::string& option);

// A duration that may be zero ("0", "0s": no ease, an immediate return), else as parseSeconds.
double parseDurationOrZero(const std::string& text, const std::string& option);

// One frame range a:b (`filter --frames`), or an InputError naming the option.
core::FrameRange parseFrameRange(const std::string& text, const std::string& option);

// End points (`stretch`, `exaggerate`): --target, --targets-json, --stretch, --joints, --frames,
// --sigma-range, --boundary, --extrapolation, --after, --blend, --ease-in.
struct FitArgs {
  std::vector<std::string> targets;  // JOINT=x,y,z in file units
  std::string targetsJson;           // {"targets": {"JOINT": [x, y, z], ...}}
  // Targets given as values rather than text (the Python module's dict), kept as they are.
  std::vector<NamedTarget> targetPoints;
  double factor = std::numeric_limits<double>::quiet_NaN();  // --stretch K; NaN: not given
  std::string joints;                                        // for --stretch, comma separated
  std::string frames;                                        // a:b[,c:d]
  std::string sigmaRange;  // two widths, "0.4f,1.0f"; empty: chosen to bracket each target
  std::string boundary = "hold";
  double extrapolation = 1.0;
  std::string after = "return";
  std::string blend = "0.3s";
  std::string easeIn = "0.1s";

  bool given() const {
    return !targets.empty() || !targetsJson.empty() || !targetPoints.empty() || !std::isnan(factor);
  }
};
FitRequest fitRequest(const FitArgs& args);

// A whole-take filter (`filter`, `exaggerate`, `render`, `plot`): --mode, --sigma, --amount,
// --boundary.
struct FilterArgs {
  std::string mode;  // empty: not given
  std::string sigma = "0.1s";
  double amount = std::numeric_limits<double>::quiet_NaN();  // NaN: the mode's default
  std::string boundary = "reflect";
};
// The mode defaults to `defaultMode` when not given.
FilterRequest filterRequest(const FilterArgs& args,
                            core::FilterMode defaultMode = core::FilterMode::Cartoon);

// `exaggerate --surface`: the body's surface filtered instead of the joints.
struct SurfaceArgs {
  bool surface = false;
  bool keepVolume = false;
  std::string skinning{core::choiceRow(core::Skinning::DualQuaternion).name};
  std::string mesh;  // --mesh: the body's triangles as OBJ
  double age = 0;    // --age: a child's body; 0: an adult's
};

// `exaggerate`: end points or a whole-take filter (exactly one), then IK; or, with --surface,
// the whole-take filter on the body's surface.
struct ExaggerateArgs {
  FitArgs fit;
  FilterArgs filter;
  bool keepFeet = false;
  bool jointLimits = false;
  int threads = 0;  // 0: all cores
  SurfaceArgs surface;
};
ExaggerateRequest exaggerateRequest(const ExaggerateArgs& args);
// The filter (--mode, --sigma, --amount, --boundary; required) over --frames a:b or the whole
// take; an InputError naming an option that has no meaning for a surface (end points, IK).
SurfaceRequest surfaceRequest(const ExaggerateArgs& args);

// `retarget`: --to child (with --age or --height) or --to a skeleton file (with --map).
struct RetargetArgs {
  std::string to;              // "child" or a .bvh/.asf file
  std::string map;             // a joint map for a skeleton file
  double age = 0, height = 0;  // 0: not given
  std::string method = "sync";
  double velocityRatio = 0;  // 0: Froude
  double sourceHeight = 0;   // 0: measured
};
RetargetRequest retargetRequest(const RetargetArgs& args);

// How a take is segmented (`segment`, `segment-eval --benchmark`): --method, --sigma, --window,
// --spread-floor, --pose-floor, --min-length, --threshold, --prominence, --vote, --votes,
// --pca-ksigma, --ppca-rise.
struct SegmentMethodArgs {
  std::string method{core::choiceRow(segmentation::SegmentRequest{}.method).name};
  std::vector<std::string> sigmas{"0.1s"};
  std::vector<double> windows = segmentation::CueOptions{}.windowsS;
  double spreadFloor = segmentation::CueOptions{}.spreadFloor;
  double poseFloor = segmentation::CueOptions{}.poseFloor;
  std::string minLength = "1s";
  double threshold = segmentation::CutOptions{}.threshold;
  double prominence = segmentation::CutOptions{}.prominence;
  bool vote = false;
  int votes = 0;
  bool keepTransitions = !segmentation::TransitionOptions{}.join;
  segmentation::PcaOptions pca;
  segmentation::PpcaOptions ppca;
};
segmentation::SegmentRequest segmentRequest(const SegmentMethodArgs& args);

}  // namespace trajex::ops
