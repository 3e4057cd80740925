#include "trajex/core/joint_names.h"

namespace trajex::core {

std::string foldCase(std::string_view name) {
  std::string s(name);
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool nameHasAny(std::string_view name, std::initializer_list<std::string_view> words) {
  const std::string n = foldCase(name);
  for (std::string_view w : words)
    if (n.find(w) != std::string::npos) return true;
  return false;
}

int sideOf(std::string_view name) {
  const std::string n = foldCase(name);
  if (n.find("left") != std::string::npos || n.starts_with('l') || n.ends_with("_l") ||
      n.ends_with(".l"))
    return -1;
  if (n.find("right") != std::string::npos || n.starts_with('r') || n.ends_with("_r") ||
      n.ends_with(".r"))
    return 1;
  return 0;
}

bool isFootName(std::string_view name) {
  return nameHasAny(name, {"foot", "ankle", "toe"});
}

std::span<const Landmark> landmarks() {
  static const std::vector<Landmark> kLandmarks = {
      {"pelvis", {"root", "Hips"}},
      {"left hip", {"lfemur", "LeftHip", "LeftUpLeg", "UpperLeg_L"}},
      {"left knee", {"ltibia", "LeftKnee", "LeftLeg", "LowerLeg_L"}},
      {"left ankle", {"lfoot", "LeftAnkle", "LeftFoot", "Foot_L"}},
      {"left toe", {"ltoes", "LeftToe", "LeftToeBase", "Toes_L"}},
      {"right hip", {"rfemur", "RightHip", "RightUpLeg", "UpperLeg_R"}},
      {"right knee", {"rtibia", "RightKnee", "RightLeg", "LowerLeg_R"}},
      {"right ankle", {"rfoot", "RightAnkle", "RightFoot", "Foot_R"}},
      {"right toe", {"rtoes", "RightToe", "RightToeBase", "Toes_R"}},
      {"spine", {"upperback", "Chest", "Spine"}},
      {"chest", {"thorax", "Chest2", "Spine1", "Chest"}},
      {"neck", {"lowerneck", "Neck"}},
      {"head", {"head", "Head"}},
      {"left shoulder", {"lhumerus", "LeftShoulder", "LeftArm", "UpperArm_L"}},
      {"left elbow", {"lradius", "LeftElbow", "LeftForeArm", "LowerArm_L"}},
      {"left wrist", {"lwrist", "LeftWrist", "LeftHand", "Hand_L"}},
      {"right shoulder", {"rhumerus", "RightShoulder", "RightArm", "UpperArm_R"}},
      {"right elbow", {"rradius", "RightElbow", "RightForeArm", "LowerArm_R"}},
      {"right wrist", {"rwrist", "RightWrist", "RightHand", "Hand_R"}},
  };
  return kLandmarks;
}

std::optional<int> landmarkJoint(const Skeleton& s, const Landmark& l) {
  // The other CMU converter's LeftShoulder is the clavicle (its shoulder joint is LeftArm) and
  // its Spine is the spine; Bandai Namco's Chest is the chest.
  const bool otherConverter = s.find("LeftArm") && s.find("LeftForeArm");
  const bool bandai = s.find("joint_Root").has_value();
  for (std::string_view n : l.joints) {
    if (otherConverter && (n == "LeftShoulder" || n == "RightShoulder" || n == "Chest")) continue;
    if (bandai && n == "Chest" && l.name == "spine") continue;
    if (!otherConverter && !bandai && n == "Spine") continue;
    if (auto j = s.find(std::string(n))) return *j;
  }
  return std::nullopt;
}

std::optional<int> landmarkJoint(const Skeleton& s, std::string_view name) {
  for (const Landmark& l : landmarks())
    if (l.name == name) return landmarkJoint(s, l);
  return std::nullopt;
}

std::vector<int> handsAndFeet(const Skeleton& s) {
  std::vector<int> out;
  for (std::string_view name : {"left wrist", "right wrist", "left ankle", "right ankle"})
    if (const auto j = landmarkJoint(s, name)) out.push_back(*j);
  if (out.empty())
    for (int j = 0; j < s.jointCount(); ++j)
      if (s.isLeaf(j)) out.push_back(j);
  return out;
}

int defaultJoint(const Skeleton& s) {
  if (const auto j = landmarkJoint(s, "right wrist")) return *j;
  return s.jointCount() - 1;
}

}  // namespace trajex::core
