#pragma once

// A character's body: a closed triangle mesh around its skeleton in a pose of its own (the bind
// pose), each vertex bound to at most four joints, and the skinning that carries it along with
// the joints. The mesh is built by trajex::body (VTK); this header is what every consumer needs
// without VTK: the scene views, the desktop application and the exports pose it from the same
// joint positions the skeleton is drawn with.
//
// How a pose is read from joint positions (the motion a view draws may be filtered and carries
// no rotations): a joint's rotation from the bind pose is the best rotation (Kabsch) taking its
// bind-pose bone vectors (to its child joints) to the current ones when it has two or more
// children that are not in line (pelvis, chest, hand with fingers and thumb); with one child it
// is the parent's rotation followed by the shortest turn that takes the bone onto its current
// direction (no twist about the bone: the limbs of the body are round); with none, the parent's
// rotation. So a bone that ends only in an end site (a CMU head, the toes) turns with its parent.

#include <Eigen/Geometry>
#include <array>
#include <span>
#include <string_view>
#include <vector>

#include "trajex/core/choices.h"
#include "trajex/core/trajectories.h"

namespace trajex::core {

struct BodyMesh {
  // The skeleton the body was built on: its parents, and its joint positions in the pose the
  // body was built in (the bind pose), in the skeleton's length unit. That pose is the
  // skeleton's pose for bindChannels (one frame: rotations 0, translations as the take's) with
  // each joint turned by bindTurns (world axes): trajex::body puts the arms and legs apart
  // whatever the file's rest pose.
  std::vector<int> parents;
  std::vector<Eigen::Vector3f> restJoints;
  std::vector<double> bindChannels;
  std::vector<Eigen::Quaternionf> bindTurns;
  // The surface in the bind pose, in the same unit, with outward unit normals.
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3f> normals;
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
  // Up to four joints per vertex and their weights: largest first, sum 1, unused slots last with
  // weight 0 and joint 0.
  std::vector<std::array<int, 4>> joints;
  std::vector<std::array<float, 4>> weights;

  int vertexCount() const { return static_cast<int>(vertices.size()); }
  int triangleCount() const { return static_cast<int>(triangles.size()); }
};

// A joint's motion from the bind pose: a point x there goes to rotation · x + translation.
struct JointPose {
  Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();
  Eigen::Vector3f translation = Eigen::Vector3f::Zero();
};

// The joints' poses at `frame` of `positions` (one trajectory per joint of the body's
// skeleton), read as the header says. `scale` takes the body's unit to the positions' (a take
// shown beside another in that one's unit).
std::vector<JointPose> posesFromPositions(const BodyMesh& body, const Trajectories& positions,
                                          int frame, double scale = 1);

enum class Skinning { DualQuaternion, Linear };
using SkinningRow = ChoiceRow<Skinning>;
inline constexpr SkinningRow kSkinnings[] = {
    {Skinning::DualQuaternion, "dual-quaternion",
     "blend rigid motions (Kavan et al. 2007): elbows and knees keep their volume (the default)"},
    {Skinning::Linear, "linear",
     "blend the joints' matrices: the classic linear-blend skinning, whose bent joints collapse"},
};
template <>
struct Choices<Skinning> {
  static constexpr std::string_view what = "skinning";
  static std::span<const SkinningRow> rows() { return kSkinnings; }
};

// The skinned surface for the joints' poses: positions and normals (unit) of every vertex;
// positions only when `normals` is empty.
void skin(const BodyMesh& body, std::span<const JointPose> poses, Skinning method,
          std::span<Eigen::Vector3f> positions, std::span<Eigen::Vector3f> normals);

}  // namespace trajex::core
