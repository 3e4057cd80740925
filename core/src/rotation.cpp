#include "trajex/core/rotation.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "trajex/core/error.h"

namespace trajex::core {

EulerOrder EulerOrder::fromString(const std::string& s) {
  if (s.size() != 3) throw InputError("rotation order must have 3 letters: " + s);
  EulerOrder order;
  for (int i = 0; i < 3; ++i) {
    switch (std::toupper(static_cast<unsigned char>(s[i]))) {
      case 'X':
        order.axes[i] = Axis::X;
        break;
      case 'Y':
        order.axes[i] = Axis::Y;
        break;
      case 'Z':
        order.axes[i] = Axis::Z;
        break;
      default:
        throw InputError("rotation order letters must be X, Y or Z: " + s);
    }
  }
  if (!order.valid()) throw InputError("rotation order repeats an axis: " + s);
  return order;
}

std::string EulerOrder::toString() const {
  std::string s;
  for (Axis a : axes) s += "XYZ"[static_cast<int>(a)];
  return s;
}

bool EulerOrder::valid() const {
  return axes[0] != axes[1] && axes[1] != axes[2] && axes[0] != axes[2];
}

Eigen::Quaterniond axisRotation(Axis axis, double radians) {
  const double h = 0.5 * radians;
  const double s = std::sin(h);
  Eigen::Quaterniond q(std::cos(h), 0, 0, 0);
  q.coeffs()[static_cast<int>(axis)] = s;  // coeffs() is (x, y, z, w)
  return q;
}

Eigen::Quaterniond eulerToQuaternion(const Eigen::Vector3d& radians, const EulerOrder& order) {
  return axisRotation(order.axes[0], radians[0]) * axisRotation(order.axes[1], radians[1]) *
         axisRotation(order.axes[2], radians[2]);
}

namespace {

constexpr double kPi = std::numbers::pi;

double nearestTurn(double angle, double near) {
  return angle + 2 * kPi * std::round((near - angle) / (2 * kPi));
}

// The angle c of R = R_k(c), read from a matrix known to be a rotation about axis k.
double angleAbout(int k, const Eigen::Matrix3d& r) {
  const int k1 = (k + 1) % 3;
  const int k2 = (k + 2) % 3;
  return std::atan2(r(k2, k1), r(k1, k1));
}

}  // namespace

Eigen::Vector3d quaternionToEuler(const Eigen::Quaterniond& q, const EulerOrder& order,
                                  const Eigen::Vector3d& near) {
  const int i = static_cast<int>(order.axes[0]);
  const int j = static_cast<int>(order.axes[1]);
  const int k = static_cast<int>(order.axes[2]);
  // +1 for the cyclic orders XYZ, YZX, ZXY; -1 for the others.
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();

  const double b = std::asin(std::clamp(s * r(i, k), -1.0, 1.0));
  double a;
  double c;
  if (std::abs(r(i, k)) < 1.0 - 1e-12) {
    a = std::atan2(-s * r(j, k), r(k, k));
    c = std::atan2(-s * r(i, j), r(i, i));
  } else {
    // Gimbal lock: only a ± c is determined. Keep a where the caller had it and solve for c.
    a = near[0];
    const Eigen::Matrix3d rest = (axisRotation(order.axes[0], a) * axisRotation(order.axes[1], b))
                                     .toRotationMatrix()
                                     .transpose() *
                                 r;
    c = angleAbout(k, rest);
  }

  // The two Tait-Bryan solutions: (a, b, c) and (a + π, π − b, c + π).
  Eigen::Vector3d first(nearestTurn(a, near[0]), nearestTurn(b, near[1]), nearestTurn(c, near[2]));
  Eigen::Vector3d second(nearestTurn(a + kPi, near[0]), nearestTurn(kPi - b, near[1]),
                         nearestTurn(c + kPi, near[2]));
  return (first - near).squaredNorm() <= (second - near).squaredNorm() ? first : second;
}

}  // namespace trajex::core
