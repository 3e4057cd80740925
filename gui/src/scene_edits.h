#pragma once

// What the desktop application's edits and views compute, without Qt or widgets: each edit of
// the scene or of the segments as a function from the state before to the state after (nullopt:
// the edit does nothing, so no undo step is made), the joint selected by default, where the
// original take and the end-point handles stand in the scene, the frames a video shows, the
// segmentation of the first take and its score against labels. The panels call these; the
// undo commands carry their results. Kept free of Qt so trajex::ops can take them over.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "build.h"
#include "trajex/scene/scene.h"
#include "trajex/segmentation/segmentation.h"

namespace trajex::gui::edits {

// ---- the scene ----------------------------------------------------------------------------

// The first character cartoon- or seed-filtered over the whole take (σ in seconds).
std::optional<scene::Scene> withExaggeration(const scene::Scene& scene, const std::string& mode,
                                             double sigmaS, double amount, bool keepFeet);

// How the end points are moved: the two widths (frames) they interpolate between, the feet.
struct EndPointOptions {
  double sigma1Frames = 0, sigma2Frames = 0;  // 0: widths chosen to bracket each target
  bool keepFeet = true;
};
// The end points of `joints` over frames [first, last] moved to `factor` times their chord.
std::optional<scene::Scene> withStretch(const scene::Scene& scene,
                                        const std::vector<std::string>& joints, int first, int last,
                                        double factor, const EndPointOptions& options);
using Targets = std::vector<std::pair<std::string, Eigen::Vector3d>>;
// End-point targets in the take's own coordinates over frames [first, last].
std::optional<scene::Scene> withTargets(const scene::Scene& scene, const Targets& targets,
                                        int first, int last, const EndPointOptions& options);
std::optional<scene::Scene> withoutExaggeration(const scene::Scene& scene);

// `base`, or `base 2`, `base 3`…: a character name no other character in the scene has.
std::string uniqueName(const scene::Scene& scene, const std::string& base);
// A child of the first take (retargeted by `method`), about 0.8 m to its side; lengths in the
// take's units, `metresPerUnit` of them to a metre.
std::optional<scene::Scene> withChild(const scene::Scene& scene, double age,
                                      const std::string& method, double metresPerUnit);
// Another take (an absolute path; `skeleton` the ASF of an AMC, empty to find it beside the
// take), a metre behind the last character.
std::optional<scene::Scene> withTake(const scene::Scene& scene, const std::string& file,
                                     const std::string& skeleton, const std::string& name,
                                     double metresPerUnit);
std::optional<scene::Scene> withPlacement(const scene::Scene& scene, int index, double dx,
                                          double dz, double headingDeg, double timeOffsetS);
// Any character but the first, with its contacts.
std::optional<scene::Scene> withoutCharacter(const scene::Scene& scene, int index);

// ---- what the views show ------------------------------------------------------------------

// The joint shown and plotted when a take is opened: the right wrist under any of its usual
// names, else the last joint.
std::string defaultJoint(const core::Skeleton& skeleton);

// `positions` (a take's own coordinates) placed as the scene places `character`
// (scene::placement): the original path drawn under an exaggerated character.
core::Trajectories placed(const scene::CharacterSpec& character,
                          const core::Trajectories& positions);

// An end point the 3D view lets the user drag: which joint it moves, where it is in the scene.
struct Handle {
  std::string joint;
  Eigen::Vector3d point;
  int first = 0, last = 0;  // the frames the edit moves (the handle is shown over them)
};
// Where the first character's moved joints end (before IK), placed like the character; none
// unless its exaggeration moves end points.
std::vector<Handle> endPointHandles(const scene::CharacterSpec& first, const Build& build);
// The handles (scene coordinates) as targets in the first take's own coordinates.
Targets targetsOf(const scene::CharacterSpec& first, const std::vector<Handle>& handles);

// The frames of a video of frames [first, last] at the take's rate, or 30 fps for takes faster
// than 60 (CMU's 120 fps): one take frame per video frame, in real time.
struct VideoSchedule {
  double fps = 30;
  std::vector<int> frames;
};
VideoSchedule videoSchedule(int first, int last, double frameTime);

// ---- segments -----------------------------------------------------------------------------

// The first take cut by `method` (segmentation::segmentTake), segments named "segment N".
// Runs for a while on long takes: call it off the UI thread.
struct Segmentation {
  segmentation::Cue cue;
  std::vector<SegmentEntry> segments;
};
Segmentation segmentPrimary(const Build& build, const std::string& method, double minLengthS,
                            double threshold, bool joinTransitions = true);

using Segments = std::vector<SegmentEntry>;
std::optional<Segments> mergedWithNext(const Segments& segments, int index);
// The segment holding `frame` cut in two, the second starting there.
std::optional<Segments> splitAt(const Segments& segments, int frame);
// A segment's frames go to its neighbour: segments always cover the take.
std::optional<Segments> withoutSegment(const Segments& segments, int index);
std::optional<Segments> renamed(const Segments& segments, int index, const std::string& label);
std::vector<segmentation::Segment> asSegments(const Segments& segments);
// The last frame of every segment but the last: where the segments cut the take.
std::vector<int> cutsOf(const Segments& segments);
// "STEM_NN_LABEL.bvh", the file the clip of segment `index` (NN from 01, as the panel's rows)
// labelled `label` is written to; the label's characters that are no use in a file name on
// any system become '_'.
std::string clipFileName(const std::string& stem, std::size_t index, const std::string& label);

// The segments' cuts scored against trial `trial` of a label file (cmu86_segments.csv) within
// `toleranceS`, the trial's cuts to `truthCuts` when given. Throws core::InputError when the
// trial's length is neither the take's nor the scene's.
segmentation::Evaluation evaluateAgainstLabels(const Segments& segments, const std::string& labels,
                                               const std::string& trial, double toleranceS,
                                               int takeFrames, int sceneFrames, double frameTime,
                                               std::vector<int>* truthCuts = nullptr);

}  // namespace trajex::gui::edits
