#pragma once

// An independent reader of the glTF files trajex writes, for tests: tinygltf's loader parses the
// container; everything after it — accessor decoding, animation sampling, node forward
// kinematics, skinning — is this file's own code, written from the glTF 2.0 specification and
// sharing nothing with trajex's writer.

#include <tiny_gltf.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace trajex::test {

// Accessor values as doubles, `count × components` in order (float, unsigned byte and short).
std::vector<double> accessorValues(const tinygltf::Model& model, int accessor);
int components(const tinygltf::Model& model, int accessor);

// A character as the file lays it out: a root node of the scene with joints below it, and the
// mesh node that is skinned to those joints (-1 when it has none).
struct GltfFigure {
  std::string name;
  int node = -1;
  std::vector<int> joints;  // node indices, depth first in file order (children in order)
  int meshNode = -1;
  int skin = -1;
  std::vector<double> keyTimes;  // of the samplers that animate its joints
};

struct SkinnedVertex {
  Eigen::Vector3d bind;     // POSITION as stored
  Eigen::Vector3d skinned;  // after skinning with the world transforms given
  int joint = -1;           // the skin's joint with the largest weight (index into skin.joints)
  double weight = 0;        // its weight
  double weightSum = 0;
};

// The animated values of one node property: key times and values.
struct GltfTrack {
  std::vector<double> times, values;
  bool step = false;
};

class GltfFile {
 public:
  // Loads .glb or .gltf (by the first bytes); throws std::runtime_error with tinygltf's errors
  // and warnings.
  explicit GltfFile(const std::string& path);

  const tinygltf::Model& model() const { return model_; }
  const std::vector<GltfFigure>& figures() const { return figures_; }

  // Every node's world transform at time t of animation 0 (LINEAR: slerp / lerp between keys,
  // STEP: the key before; clamped outside the keys).
  std::vector<Eigen::Matrix4d> worldTransforms(double t) const;

  // The vertices of a figure's mesh skinned with `world` (worldTransforms at some time).
  std::vector<SkinnedVertex> skinnedVertices(const GltfFigure& figure,
                                             const std::vector<Eigen::Matrix4d>& world) const;

 private:
  tinygltf::Model model_;
  std::map<std::pair<int, std::string>, GltfTrack> tracks_;  // (node, path) → track
  std::vector<GltfFigure> figures_;
};

}  // namespace trajex::test
