#pragma once

// What a render or a plot shows, computed without any drawing: the characters (one take, maybe
// filtered or stretched and put back together by IK, takes side by side, or a scene), their
// trajectories and targets, and the series of each kind of plot. trajex::vis draws them.

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "trajex/core/choices.h"
#include "trajex/core/endpoint_fit.h"
#include "trajex/core/surface_filter.h"
#include "trajex/core/trajectory_filter.h"
#include "trajex/ops/filter.h"
#include "trajex/ops/load.h"
#include "trajex/segmentation/segmentation.h"

namespace trajex::ops {

struct ShowRequest {
  LoadRequest take;                 // a take, or a scene .json
  std::vector<std::string> more;    // more takes beside the first
  std::vector<std::string> joints;  // trajectories of these; empty: the hands and feet
  std::optional<FilterRequest> filter;
  double stretch = std::numeric_limits<double>::quiet_NaN();  // end-point stretch K of joints
  std::vector<core::FrameRange> stretchRanges;
  bool ik = false;  // put the skeleton back together after filtering or stretching
  // The filter is for the body's surface (core/surface_filter.h), not the joints: the joints
  // are shown as captured and each character carries the filter in `surfaceFilter`.
  bool surface = false;
  bool keepVolume = false;  // with surface: each frame's volume restored
};

struct ShownCharacter {
  std::string name;
  core::Skeleton skeleton;  // of `shown`
  core::Trajectories shown;
  // The motion before filtering or stretching, on `originalSkeleton`, when it was modified.
  std::optional<core::Trajectories> original;
  core::Skeleton originalSkeleton;
  std::vector<std::string> trajectoryJoints;
  int pathFirst = 0, pathLast = 0;  // frames the trajectories and ghosts span
  std::vector<Eigen::Vector3d> targets;
  double metresPerUnit = 1;  // of `shown` (a take beside another is shown in that one's unit)
  double ageYears = 0;       // a child retargeted by its scene; 0: an adult
  // The first frame of `skeleton`'s motion, as raw channels (a body keeps its translations).
  std::vector<double> firstFrame;
  // The surface exaggeration its body is drawn with (ShowRequest::surface), checked against
  // the take.
  std::optional<core::SurfaceFilterOptions> surfaceFilter;
};

struct ShowInput {
  std::vector<ShownCharacter> characters;
  double frameTime = 1.0 / 120;
  std::vector<std::string> inputPaths;
  int frameCount() const;
};

ShowInput showInput(const ShowRequest& request);

// The take's frame shown at each frame of a video of frames [first, last] played in real time
// at `videoFps`.
std::vector<int> videoFrames(int first, int last, double frameTime, double videoFps);

enum class PlotKind { Trajectory, Response, BoneLength, Segments };
using PlotKindRow = core::ChoiceRow<PlotKind>;
inline constexpr PlotKindRow kPlotKinds[] = {
    {PlotKind::Trajectory, "trajectory", "x, y, z of joints over time (filtered solid)"},
    {PlotKind::Response, "response", "|LoG response| per joint and summed"},
    {PlotKind::BoneLength, "bone-length", "relative bone-length change, before and after IK"},
    {PlotKind::Segments, "segments", "the segmentation cue with cuts and segment bands"},
};

struct PlotRequest {
  PlotKind kind = PlotKind::Trajectory;
  std::vector<std::string> joints;      // empty: hands and feet (bone-length: the five that change)
  std::optional<FilterRequest> filter;  // trajectory: none unless given; bone-length: cartoon
  bool ik = true;                       // bone-length: also after IK
  std::string segmentsFile;             // segments: a CSV from `trajex segment`; empty: segment
};

struct PlotData {
  PlotKind kind = PlotKind::Trajectory;
  std::string title;
  std::vector<std::string> jointNames;
  double frameTime = 1.0 / 120;
  double metresPerUnit = 1;
  std::vector<int> joints;
  core::Trajectories positions;
  std::optional<core::Trajectories> filtered;                      // trajectory
  core::Trajectories response;                                     // response
  std::optional<core::BoneLengthSignals> bonesBefore, bonesAfter;  // bone-length
  segmentation::Cue cue;                                           // segments
  std::vector<segmentation::Segment> segments;
};

PlotData plotData(const core::io::Take& take, const PlotRequest& request);

}  // namespace trajex::ops

namespace trajex::core {
template <>
struct Choices<ops::PlotKind> {
  static constexpr std::string_view what = "plot kind";
  static std::span<const ops::PlotKindRow> rows() { return ops::kPlotKinds; }
};
}  // namespace trajex::core
