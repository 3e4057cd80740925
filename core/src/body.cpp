#include "trajex/core/body.h"

#include <Eigen/SVD>
#include <cassert>
#include <cmath>
#include <optional>

namespace trajex::core {

namespace {

// Child vectors shorter than this (in the body's unit) give no direction.
constexpr double kShortBone = 1e-9;

// The rotation R minimising Σ |R u − v|² (Kabsch), or nothing when the rest vectors do not span
// a plane (children in line say nothing about the turn about that line).
std::optional<Eigen::Matrix3d> bestRotation(std::span<const Eigen::Vector3d> rest,
                                            std::span<const Eigen::Vector3d> now) {
  if (rest.size() < 2) return std::nullopt;
  bool plane = false;
  for (std::size_t a = 0; a < rest.size() && !plane; ++a)
    for (std::size_t b = a + 1; b < rest.size() && !plane; ++b)
      plane = rest[a].normalized().cross(rest[b].normalized()).norm() > 0.1;
  if (!plane) return std::nullopt;
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < rest.size(); ++i) h += rest[i] * now[i].transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixV() * d * svd.matrixU().transpose();
}

}  // namespace

std::vector<JointPose> posesFromPositions(const BodyMesh& body, const Trajectories& positions,
                                          int frame, double scale) {
  const int n = static_cast<int>(body.parents.size());
  assert(positions.jointCount() == n);
  std::vector<std::vector<int>> children(n);
  for (int j = 0; j < n; ++j)
    if (body.parents[j] >= 0) children[body.parents[j]].push_back(j);
  std::vector<Eigen::Quaterniond> rotation(n, Eigen::Quaterniond::Identity());
  std::vector<JointPose> out(n);
  std::vector<Eigen::Vector3d> rest, now;
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d restJ = body.restJoints[j].cast<double>();
    const Eigen::Vector3d nowJ = positions.position(j, frame) / scale;
    rest.clear();
    now.clear();
    // A child at the joint itself (a BVH's HipJoint at the Hips) says nothing: its children do.
    std::vector<int> below(children[j].begin(), children[j].end());
    while (!below.empty()) {
      const int c = below.back();
      below.pop_back();
      const Eigen::Vector3d u = body.restJoints[c].cast<double>() - restJ;
      const Eigen::Vector3d v = positions.position(c, frame) / scale - nowJ;
      if (u.norm() > kShortBone && v.norm() > kShortBone) {
        rest.push_back(u);
        now.push_back(v);
      } else if (u.norm() <= kShortBone) {
        below.insert(below.end(), children[c].begin(), children[c].end());
      }
    }
    const int p = body.parents[j];
    const Eigen::Quaterniond inherited = p >= 0 ? rotation[p] : Eigen::Quaterniond::Identity();
    if (const auto r = bestRotation(rest, now)) {
      rotation[j] = Eigen::Quaterniond(*r).normalized();
    } else if (!rest.empty()) {
      // The shortest turn from where the parent carries the bone to where it is.
      const Eigen::Vector3d carried = inherited * rest[0];
      rotation[j] = (Eigen::Quaterniond::FromTwoVectors(carried, now[0]) * inherited).normalized();
    } else {
      rotation[j] = inherited;
    }
    out[j].rotation = rotation[j].cast<float>();
    out[j].translation = (nowJ - rotation[j] * restJ).cast<float>();
  }
  return out;
}

namespace {

// A rigid motion as a unit dual quaternion: real part the rotation, dual part ½ t ⊗ rotation.
struct DualQuaternion {
  Eigen::Vector4f real, dual;  // (x, y, z, w)
};

DualQuaternion toDual(const JointPose& pose) {
  const Eigen::Quaternionf& q = pose.rotation;
  const Eigen::Vector3f& t = pose.translation;
  DualQuaternion d;
  d.real = q.coeffs();
  // ½ (t, 0) ⊗ q
  d.dual = 0.5f * Eigen::Vector4f(t.x() * q.w() + t.y() * q.z() - t.z() * q.y(),
                                  -t.x() * q.z() + t.y() * q.w() + t.z() * q.x(),
                                  t.x() * q.y() - t.y() * q.x() + t.z() * q.w(),
                                  -t.x() * q.x() - t.y() * q.y() - t.z() * q.z());
  return d;
}

[[gnu::always_inline]] inline Eigen::Vector3f rotate(const Eigen::Vector4f& q,
                                                     const Eigen::Vector3f& v) {
  const Eigen::Vector3f u = q.head<3>();
  const Eigen::Vector3f t = 2.0f * u.cross(v);
  return v + q.w() * t + u.cross(t);
}

}  // namespace

void skin(const BodyMesh& body, std::span<const JointPose> poses, Skinning method,
          std::span<Eigen::Vector3f> positions, std::span<Eigen::Vector3f> normals) {
  const int vertices = body.vertexCount();
  assert(static_cast<int>(positions.size()) >= vertices);
  const bool withNormals = !normals.empty();
  assert(!withNormals || static_cast<int>(normals.size()) >= vertices);
  if (method == Skinning::DualQuaternion) {
    std::vector<DualQuaternion> dq(poses.size());
    for (std::size_t j = 0; j < poses.size(); ++j) dq[j] = toDual(poses[j]);
    for (int v = 0; v < vertices; ++v) {
      const auto& joint = body.joints[v];
      const auto& weight = body.weights[v];
      const DualQuaternion& lead = dq[joint[0]];
      Eigen::Vector4f real = weight[0] * lead.real, dual = weight[0] * lead.dual;
      // Weights come largest first: the rest are 0 after the first 0.
      for (int k = 1; k < 4 && weight[k] > 0; ++k) {
        const DualQuaternion& d = dq[joint[k]];
        // Blend on the lead joint's side of the quaternion sphere (q and −q are one rotation).
        const float w = std::copysign(weight[k], d.real.dot(lead.real));
        real += w * d.real;
        dual += w * d.dual;
      }
      const float inverse = 1.0f / std::sqrt(real.squaredNorm());
      real *= inverse;
      dual *= inverse;
      // Translation 2 · dual ⊗ conj(real), as a vector.
      const Eigen::Vector3f t = 2.0f * (real.w() * dual.head<3>() - dual.w() * real.head<3>() +
                                        real.head<3>().cross(dual.head<3>()));
      positions[v] = rotate(real, body.vertices[v]) + t;
      if (withNormals) normals[v] = rotate(real, body.normals[v]);
    }
    return;
  }
  std::vector<Eigen::Matrix3f> rotation(poses.size());
  for (std::size_t j = 0; j < poses.size(); ++j) rotation[j] = poses[j].rotation.toRotationMatrix();
  for (int v = 0; v < vertices; ++v) {
    const auto& joint = body.joints[v];
    const auto& weight = body.weights[v];
    Eigen::Matrix3f r = Eigen::Matrix3f::Zero();
    Eigen::Vector3f t = Eigen::Vector3f::Zero();
    for (int k = 0; k < 4 && weight[k] > 0; ++k) {
      r += weight[k] * rotation[joint[k]];
      t += weight[k] * poses[joint[k]].translation;
    }
    positions[v] = r * body.vertices[v] + t;
    if (!withNormals) continue;
    const Eigen::Vector3f n = r * body.normals[v];
    const float length = n.norm();
    normals[v] = length > 0 ? Eigen::Vector3f(n / length) : body.normals[v];
  }
}

}  // namespace trajex::core
