#pragma once

// Scene files: several characters side by side, read from JSON (docs/scene.schema.json),
// validated and written back. Building a scene (retargeting, exaggeration, placement, contacts)
// is trajex::ops::compose.
//
//   {"characters": [
//     {"name": "adult", "file": "02_01.amc", "skeleton": "02.asf",
//      "offset": [0, 0, 0], "heading_deg": 0, "time_offset_s": 0},
//     {"name": "child", "file": "02_01.amc", "offset": [20, 0, 0],
//      "retarget": {"to": "child", "age": 6, "method": "sync"},
//      "exaggerate": {"amount": 0.01, "sigma": "0.1s", "keep_feet": true}}]}
//
// Relative paths are relative to the scene file. `offset` is in the file's length units,
// `heading_deg` turns the character about the vertical (y) axis, `time_offset_s` delays it.
// Invalid scenes raise core::InputError naming the scene file and the field's JSON path.

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "trajex/core/filter_modes.h"
#include "trajex/core/retarget.h"

namespace trajex::scene {

struct RetargetSpec {
  std::string to = "child";
  double age = 0;     // or
  double height = 0;  // metres
  core::RetargetMethod method = core::RetargetMethod::Sync;
  double velocityRatio = 0;
  bool operator==(const RetargetSpec&) const = default;
};

struct ExaggerateSpec {
  double amount = 0;  // cartoon amplitude A (s²); 0 = σ²
  std::string sigma = "0.1s";
  core::FilterMode mode = core::FilterMode::Cartoon;
  bool keepFeet = true;
  // End points instead of the whole-take filter: the joints' end points over frames
  // [first, last] (last −1: the take's end) moved to start + stretch × (end − start), or to
  // absolute targets, by the σ interpolation of the exaggeration paper.
  double stretch = 0;
  std::vector<std::string> joints;
  int first = 0, last = -1;
  std::vector<std::pair<std::string, std::array<double, 3>>> targets;
  std::string sigma1, sigma2;  // widths the end points interpolate between; empty: chosen
  bool movesEndPoints() const { return stretch > 0 || !targets.empty(); }
  bool operator==(const ExaggerateSpec&) const = default;
};

struct CharacterSpec {
  std::string name;
  std::string file;
  std::string skeleton;
  double fps = 120;  // for AMC files
  std::array<double, 3> offset{0, 0, 0};
  double headingDeg = 0;
  double timeOffsetS = 0;
  std::optional<RetargetSpec> retarget;
  std::optional<ExaggerateSpec> exaggerate;
  bool operator==(const CharacterSpec&) const = default;
};

// A joint of one character held to a joint of another on every frame of [first, last] (an adult
// and a child hand in hand). Both characters give way half each: each joint is pulled to the
// midpoint with `weight` times the weight of the other joints, and IK keeps both bodies rigid and
// otherwise as close to their own motion as the contact allows. The pull eases in over the
// `blend_s` seconds before `first` and out over those after `last` (clamped at the take's ends).
struct ContactSpec {
  std::string a, jointA;
  std::string b, jointB;
  int first = 0, last = -1;  // scene frames, 0-based inclusive; last -1 = to the end
  double weight = 200;
  double blendS = 0.25;
  bool operator==(const ContactSpec&) const = default;
};

struct Scene {
  std::string path;
  std::vector<CharacterSpec> characters;
  std::vector<ContactSpec> contacts;
  // Equal scenes build the same characters (while their files stay as they are).
  bool operator==(const Scene&) const = default;
};

Scene readScene(const std::string& path);
Scene parseScene(const std::string& json, const std::string& path);
// The scene as JSON that parseScene reads back, file paths relative to `path`'s folder when
// they lie under it; and written there atomically.
std::string formatScene(const Scene& scene, const std::string& path);
void writeScene(const Scene& scene, const std::string& path);

// How a placed character stands in the scene: its take turned by the heading about the vertical
// through the origin, then moved by the offset (a point p of the take is at placement · p).
Eigen::Isometry3d placement(const CharacterSpec& spec);

}  // namespace trajex::scene
