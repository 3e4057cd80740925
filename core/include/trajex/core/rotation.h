#pragma once

// Euler angles and quaternions.
//
// One convention is used everywhere in trajex: an EulerOrder lists axes in *matrix order*, the
// order in which BVH writes its rotation channels. For the order (a0, a1, a2) and angles
// (t0, t1, t2) the rotation is
//     R = R_a0(t0) · R_a1(t1) · R_a2(t2)
// so a vector is turned about a2 first. "CHANNELS 3 Zrotation Xrotation Yrotation" is the order
// (Z, X, Y). ASF/AMC lists dofs in the order the rotations are *applied* (rx ry rz means x first,
// so R = Rz·Ry·Rx); the ASF reader reverses its lists into this convention.

#include <Eigen/Geometry>
#include <array>
#include <string>

namespace trajex::core {

enum class Axis : int { X = 0, Y = 1, Z = 2 };

struct EulerOrder {
  std::array<Axis, 3> axes{Axis::Z, Axis::Y, Axis::X};

  static EulerOrder fromString(const std::string& s);  // "XYZ", "zxy", ... (matrix order)
  std::string toString() const;
  bool valid() const;  // three distinct axes (Tait-Bryan)
  bool operator==(const EulerOrder&) const = default;
};

inline constexpr std::array<EulerOrder, 6> kAllEulerOrders{{
    {{Axis::X, Axis::Y, Axis::Z}},
    {{Axis::X, Axis::Z, Axis::Y}},
    {{Axis::Y, Axis::X, Axis::Z}},
    {{Axis::Y, Axis::Z, Axis::X}},
    {{Axis::Z, Axis::X, Axis::Y}},
    {{Axis::Z, Axis::Y, Axis::X}},
}};

// Rotation by `radians` about one coordinate axis (right-handed).
Eigen::Quaterniond axisRotation(Axis axis, double radians);

// R = R_a0(angles[0]) · R_a1(angles[1]) · R_a2(angles[2]), angles in radians.
Eigen::Quaterniond eulerToQuaternion(const Eigen::Vector3d& radians, const EulerOrder& order);

// The angles (radians, matrix order) of a rotation. Of the two solutions and their 2π
// multiples, the one nearest `near` is returned, so a sequence of frames converted with the
// previous frame's angles as `near` has no jumps. At gimbal lock (middle angle ±90°) the first
// angle is kept at its `near` value.
Eigen::Vector3d quaternionToEuler(const Eigen::Quaterniond& q, const EulerOrder& order,
                                  const Eigen::Vector3d& near = Eigen::Vector3d::Zero());

constexpr double degToRad(double d) {
  return d * 0.017453292519943295769;
}
constexpr double radToDeg(double r) {
  return r * 57.295779513082320877;
}

}  // namespace trajex::core
