#pragma once

// What trajex reads from joint names, in one place: case folding, left/right, feet and hands,
// and the body landmarks that stand for the same place in every naming scheme trajex knows
// (CMU ASF, the cgspeed and other CMU BVH conversions, Bandai Namco). Retargeting, foot
// contacts, the default trajectories of renders and plots and the desktop application's first
// selected joint all use these.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "trajex/core/skeleton.h"

namespace trajex::core {

std::string foldCase(std::string_view name);
// True when the case-folded name contains any of the (lower-case) words.
bool nameHasAny(std::string_view name, std::initializer_list<std::string_view> words);
// −1 left, +1 right, 0 unknown (CMU lfoot, cgspeed LeftFoot, Bandai Namco Foot_L, Blender .L).
int sideOf(std::string_view name);
// Ankle, foot or toe joints.
bool isFootName(std::string_view name);

struct Landmark {
  std::string_view name;                 // "left wrist"
  std::vector<std::string_view> joints;  // candidate joint names, first match wins
};
// The 19 landmarks: pelvis, hips, knees, ankles, toes, spine, chest, neck, head, shoulders,
// elbows, wrists.
std::span<const Landmark> landmarks();
// The joint of `skeleton` that stands for the landmark, or nothing. Names two schemes use
// differently are told apart by what else the skeleton has.
std::optional<int> landmarkJoint(const Skeleton& skeleton, const Landmark& landmark);
std::optional<int> landmarkJoint(const Skeleton& skeleton, std::string_view landmarkName);

// The hands and feet (wrists and ankles), the joints whose paths show a motion best; the leaf
// joints when the skeleton names none of them.
std::vector<int> handsAndFeet(const Skeleton& skeleton);
// The joint a user looks at first: the right wrist, else the last joint.
int defaultJoint(const Skeleton& skeleton);

}  // namespace trajex::core
