#include "scene_edits.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "trajex/core/error.h"
#include "trajex/core/joint_names.h"
#include "trajex/ops/segment.h"
#include "trajex/ops/show.h"
#include "trajex/segmentation/segment_take.h"
#include "trajex/segmentation/segments_io.h"

namespace trajex::gui::edits {

namespace {

// Widths as the scene file writes them: "0.4f" (frames), "0.1s" (seconds), six digits.
std::string width(double value, char unit) {
  std::ostringstream out;
  out.precision(6);
  out << value << unit;
  return out.str();
}

}  // namespace

std::optional<scene::Scene> withExaggeration(const scene::Scene& scene, const std::string& mode,
                                             double sigmaS, double amount, bool keepFeet) {
  if (scene.characters.empty()) return std::nullopt;
  scene::Scene after = scene;
  scene::ExaggerateSpec e;
  e.mode = core::parseChoice<core::FilterMode>(mode, "filter");
  e.sigma = width(sigmaS, 's');
  e.amount = core::choiceRow(e.mode).takesAmount ? amount : 0;
  e.keepFeet = keepFeet;
  after.characters[0].exaggerate = e;
  return after;
}

std::optional<scene::Scene> withStretch(const scene::Scene& scene,
                                        const std::vector<std::string>& joints, int first, int last,
                                        double factor, const EndPointOptions& options) {
  if (scene.characters.empty() || joints.empty()) return std::nullopt;
  scene::Scene after = scene;
  scene::ExaggerateSpec e;
  e.keepFeet = options.keepFeet;
  e.stretch = factor;
  if (options.sigma1Frames > 0 && options.sigma2Frames > 0) {
    e.sigma1 = width(options.sigma1Frames, 'f');
    e.sigma2 = width(options.sigma2Frames, 'f');
  }
  e.joints = joints;
  e.first = first;
  e.last = last;
  after.characters[0].exaggerate = e;
  return after;
}

std::optional<scene::Scene> withTargets(const scene::Scene& scene, const Targets& targets,
                                        int first, int last, const EndPointOptions& options) {
  if (scene.characters.empty() || targets.empty()) return std::nullopt;
  scene::Scene after = scene;
  scene::ExaggerateSpec e;
  e.keepFeet = options.keepFeet;
  e.first = first;
  e.last = last;
  if (options.sigma1Frames > 0 && options.sigma2Frames > 0) {
    e.sigma1 = width(options.sigma1Frames, 'f');
    e.sigma2 = width(options.sigma2Frames, 'f');
  }
  for (const auto& [joint, p] : targets) e.targets.push_back({joint, {p.x(), p.y(), p.z()}});
  after.characters[0].exaggerate = e;
  return after;
}

std::optional<scene::Scene> withoutExaggeration(const scene::Scene& scene) {
  if (scene.characters.empty() || !scene.characters[0].exaggerate) return std::nullopt;
  scene::Scene after = scene;
  after.characters[0].exaggerate.reset();
  return after;
}

std::string uniqueName(const scene::Scene& scene, const std::string& base) {
  for (int i = 1;; ++i) {
    const std::string name = i == 1 ? base : base + " " + std::to_string(i);
    if (std::none_of(scene.characters.begin(), scene.characters.end(),
                     [&](const scene::CharacterSpec& c) { return c.name == name; }))
      return name;
  }
}

std::optional<scene::Scene> withChild(const scene::Scene& scene, double age,
                                      const std::string& method, double metresPerUnit) {
  if (scene.characters.empty()) return std::nullopt;
  scene::Scene after = scene;
  scene::CharacterSpec child = after.characters[0];
  child.exaggerate.reset();
  child.name = uniqueName(after, "child");
  scene::RetargetSpec r;
  r.age = age;
  r.method = core::parseChoice<core::RetargetMethod>(method, "method");
  child.retarget = r;
  const auto& first = after.characters[0];
  child.offset = {first.offset[0], 0, first.offset[2] - 0.8 / metresPerUnit};
  after.characters.push_back(child);
  return after;
}

std::optional<scene::Scene> withTake(const scene::Scene& scene, const std::string& file,
                                     const std::string& skeleton, const std::string& name,
                                     double metresPerUnit) {
  scene::Scene after = scene;
  scene::CharacterSpec c;
  c.file = file;
  c.skeleton = skeleton;
  c.name = uniqueName(after, name);
  c.offset = {0, 0, -1.0 * static_cast<double>(after.characters.size()) / metresPerUnit};
  after.characters.push_back(c);
  return after;
}

std::optional<scene::Scene> withPlacement(const scene::Scene& scene, int index, double dx,
                                          double dz, double headingDeg, double timeOffsetS) {
  if (index < 0 || index >= static_cast<int>(scene.characters.size())) return std::nullopt;
  scene::Scene after = scene;
  auto& c = after.characters[index];
  c.offset = {dx, c.offset[1], dz};
  c.headingDeg = headingDeg;
  c.timeOffsetS = timeOffsetS;
  return after;
}

std::optional<scene::Scene> withoutCharacter(const scene::Scene& scene, int index) {
  if (index <= 0 || index >= static_cast<int>(scene.characters.size())) return std::nullopt;
  scene::Scene after = scene;
  const std::string name = after.characters[index].name;
  after.characters.erase(after.characters.begin() + index);
  std::erase_if(after.contacts,
                [&](const scene::ContactSpec& c) { return c.a == name || c.b == name; });
  return after;
}

std::string defaultJoint(const core::Skeleton& skeleton) {
  return skeleton.jointCount() > 0 ? skeleton.name(core::defaultJoint(skeleton)) : std::string();
}

core::Trajectories placed(const scene::CharacterSpec& character,
                          const core::Trajectories& positions) {
  const Eigen::Isometry3d where = scene::placement(character);
  core::Trajectories out = positions;
  for (int f = 0; f < out.frameCount(); ++f)
    for (int k = 0; k < out.jointCount(); ++k) out.setPosition(k, f, where * out.position(k, f));
  return out;
}

std::vector<Handle> endPointHandles(const scene::CharacterSpec& first, const Build& build) {
  std::vector<Handle> handles;
  if (!first.exaggerate || !first.exaggerate->movesEndPoints() || !build.filterTargets)
    return handles;
  const auto& e = *first.exaggerate;
  const int last = e.last < 0 ? build.filterTargets->frameCount() - 1 : e.last;
  std::vector<std::string> joints = e.joints;
  if (!e.targets.empty()) {
    joints.clear();
    for (const auto& t : e.targets) joints.push_back(t.first);
  }
  const Eigen::Isometry3d where = scene::placement(first);
  for (const std::string& name : joints)
    if (const auto j = build.primary.skeleton.find(name))
      handles.push_back({name, where * build.filterTargets->position(*j, last), e.first, last});
  return handles;
}

Targets targetsOf(const scene::CharacterSpec& first, const std::vector<Handle>& handles) {
  // The scene turns and offsets the character; undo that.
  const Eigen::Isometry3d fromScene = scene::placement(first).inverse();
  Targets targets;
  for (const Handle& h : handles) targets.emplace_back(h.joint, fromScene * h.point);
  return targets;
}

VideoSchedule videoSchedule(int first, int last, double frameTime) {
  VideoSchedule s;
  s.fps = 1 / frameTime > 60 ? 30 : 1 / frameTime;
  s.frames = ops::videoFrames(first, last, frameTime, s.fps);
  return s;
}

Segmentation segmentPrimary(const Build& build, const std::string& method, double minLengthS,
                            double threshold, bool joinTransitions) {
  segmentation::SegmentRequest request;
  request.method = core::parseChoice<segmentation::SegmentMethod>(method, "method");
  request.cuts.minSegmentS = minLengthS;
  request.cuts.threshold = threshold;
  request.cuts.transitions.join = joinTransitions;
  ops::SegmentResult r = ops::segment(build.primary, build.primaryPositions, request);
  Segmentation out;
  for (const auto& s : r.segments)
    // Numbered from 1, as the Segments panel's rows.
    out.segments.push_back({s.first, s.last, "segment " + std::to_string(out.segments.size() + 1)});
  out.cue = std::move(r.cue);
  return out;
}

std::optional<Segments> mergedWithNext(const Segments& segments, int index) {
  if (index < 0 || index + 1 >= static_cast<int>(segments.size())) return std::nullopt;
  Segments after = segments;
  after[index].last = after[index + 1].last;
  after.erase(after.begin() + index + 1);
  return after;
}

std::optional<Segments> splitAt(const Segments& segments, int frame) {
  for (std::size_t i = 0; i < segments.size(); ++i)
    if (frame > segments[i].first && frame <= segments[i].last) {
      Segments after = segments;
      SegmentEntry second{frame, after[i].last, after[i].label + " (2)"};
      after[i].last = frame - 1;
      after.insert(after.begin() + static_cast<std::ptrdiff_t>(i) + 1, second);
      return after;
    }
  return std::nullopt;
}

std::optional<Segments> withoutSegment(const Segments& segments, int index) {
  if (index < 0 || index >= static_cast<int>(segments.size()) || segments.size() < 2)
    return std::nullopt;
  Segments after = segments;
  if (index > 0)
    after[index - 1].last = after[index].last;
  else
    after[1].first = after[0].first;
  after.erase(after.begin() + index);
  return after;
}

std::optional<Segments> renamed(const Segments& segments, int index, const std::string& label) {
  if (index < 0 || index >= static_cast<int>(segments.size()) || segments[index].label == label)
    return std::nullopt;
  Segments after = segments;
  after[index].label = label;
  return after;
}

std::vector<int> cutsOf(const Segments& segments) {
  std::vector<int> cuts;
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) cuts.push_back(segments[i].last);
  return cuts;
}

std::vector<segmentation::Segment> asSegments(const Segments& segments) {
  std::vector<segmentation::Segment> out;
  for (const auto& e : segments) out.push_back({e.first, e.last, 1, e.label});
  return out;
}

std::string clipFileName(const std::string& stem, std::size_t index, const std::string& label) {
  // The label as a portable file-name part: ASCII letters, digits, '-' and '.' kept, and
  // non-ASCII characters as they are; every other run of characters one '_'; at most 60 bytes.
  std::string slug;
  for (const char c : label) {
    const auto u = static_cast<unsigned char>(c);
    const bool kept = std::isalnum(u) || c == '-' || c == '.' || u >= 0x80;
    if (kept)
      slug += c;
    else if (!slug.empty() && slug.back() != '_')
      slug += '_';
  }
  while (!slug.empty() && (slug.back() == '_' || slug.back() == '.')) slug.pop_back();
  if (slug.size() > 60) {
    slug.resize(60);
    // A character cut short by that goes whole.
    std::size_t lead = slug.size();
    while (lead > 0 && (static_cast<unsigned char>(slug[lead - 1]) & 0xC0) == 0x80) --lead;
    if (lead > 0) {
      const auto c = static_cast<unsigned char>(slug[lead - 1]);
      const std::size_t length = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 1;
      if (slug.size() - (lead - 1) < length) slug.resize(lead - 1);
    }
  }
  char number[24];
  std::snprintf(number, sizeof number, "_%02zu", index + 1);
  return stem + number + (slug.empty() ? "" : "_" + slug) + ".bvh";
}

segmentation::Evaluation evaluateAgainstLabels(const Segments& segments, const std::string& labels,
                                               const std::string& trial, double toleranceS,
                                               int takeFrames, int sceneFrames, double frameTime,
                                               std::vector<int>* truthCuts) {
  int frames = 0;
  const std::vector<int> truth = segmentation::readTruthCuts(labels, trial, &frames);
  if (frames != sceneFrames && frames != takeFrames)
    throw core::InputError(labels, 0,
                           "trial " + trial + " has " + std::to_string(frames) +
                               " frames but the take has " + std::to_string(takeFrames));
  if (truthCuts) *truthCuts = truth;
  return segmentation::evaluateCuts(truth, cutsOf(segments),
                                    static_cast<int>(std::lround(toleranceS / frameTime)));
}

}  // namespace trajex::gui::edits
