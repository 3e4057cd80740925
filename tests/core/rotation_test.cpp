#include "trajex/core/rotation.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "trajex/core/error.h"

namespace trajex::core {
namespace {

// R = R_a0(30°) · R_a1(45°) · R_a2(60°) for each order, multiplied out by hand from the
// elementary matrices (row-major).
struct Expected {
  const char* order;
  double m[9];
};
constexpr Expected kExpected[] = {
    {"XYZ",
     {0.353553390593, -0.612372435696, 0.707106781187, 0.926776695297, 0.126826484044,
      -0.353553390593, 0.126826484044, 0.780330085890, 0.612372435696}},
    {"XZY",
     {0.353553390593, -0.707106781187, 0.612372435696, 0.739198919740, 0.612372435696,
      0.280330085890, -0.573223304703, 0.353553390593, 0.739198919740}},
    {"YXZ",
     {0.739198919740, -0.573223304703, 0.353553390593, 0.612372435696, 0.353553390593,
      -0.707106781187, 0.280330085890, 0.739198919740, 0.612372435696}},
    {"YZX",
     {0.612372435696, 0.126826484044, 0.780330085890, 0.707106781187, 0.353553390593,
      -0.612372435696, -0.353553390593, 0.926776695297, 0.126826484044}},
    {"ZXY",
     {0.126826484044, -0.353553390593, 0.926776695297, 0.780330085890, 0.612372435696,
      0.126826484044, -0.612372435696, 0.707106781187, 0.353553390593}},
    {"ZYX",
     {0.612372435696, 0.280330085890, 0.739198919740, 0.353553390593, 0.739198919740,
      -0.573223304703, -0.707106781187, 0.612372435696, 0.353553390593}},
};

const Eigen::Vector3d kAngles(degToRad(30), degToRad(45), degToRad(60));

TEST(Rotation, ElementaryRotationsAreRightHanded) {
  // A quarter turn about Z takes +X to +Y, about X takes +Y to +Z, about Y takes +Z to +X.
  const double q = std::numbers::pi / 2;
  EXPECT_TRUE((axisRotation(Axis::Z, q) * Eigen::Vector3d::UnitX())
                  .isApprox(Eigen::Vector3d::UnitY(), 1e-15));
  EXPECT_TRUE((axisRotation(Axis::X, q) * Eigen::Vector3d::UnitY())
                  .isApprox(Eigen::Vector3d::UnitZ(), 1e-15));
  EXPECT_TRUE((axisRotation(Axis::Y, q) * Eigen::Vector3d::UnitZ())
                  .isApprox(Eigen::Vector3d::UnitX(), 1e-15));
}

TEST(Rotation, EulerToQuaternionMatchesHandComputedMatricesForAllOrders) {
  for (const Expected& e : kExpected) {
    SCOPED_TRACE(e.order);
    const Eigen::Matrix3d r =
        eulerToQuaternion(kAngles, EulerOrder::fromString(e.order)).toRotationMatrix();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(r(i, j), e.m[3 * i + j], 1e-11) << i << "," << j;
  }
}

TEST(Rotation, QuaternionToEulerRecoversTheAnglesForAllOrders) {
  for (const Expected& e : kExpected) {
    SCOPED_TRACE(e.order);
    const EulerOrder order = EulerOrder::fromString(e.order);
    const Eigen::Vector3d back = quaternionToEuler(eulerToQuaternion(kAngles, order), order);
    EXPECT_TRUE(back.isApprox(kAngles, 1e-12)) << back.transpose();
  }
}

TEST(Rotation, RandomRoundTripsReproduceTheRotation) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  for (const EulerOrder& order : kAllEulerOrders) {
    for (int i = 0; i < 500; ++i) {
      const Eigen::Vector3d a(angle(rng), angle(rng), angle(rng));
      const Eigen::Quaterniond q = eulerToQuaternion(a, order);
      const Eigen::Vector3d back = quaternionToEuler(q, order);
      EXPECT_LT(eulerToQuaternion(back, order).angularDistance(q), 1e-12) << order.toString();
    }
  }
}

TEST(Rotation, NearestSolutionAvoidsJumps) {
  // Rotating steadily about Z past 180° must not wrap back to -180°.
  const EulerOrder order = EulerOrder::fromString("ZYX");
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (int deg = 0; deg <= 720; deg += 10) {
    const Eigen::Vector3d a(degToRad(deg), 0.1, -0.2);
    previous = quaternionToEuler(eulerToQuaternion(a, order), order, previous);
    EXPECT_NEAR(previous[0], a[0], 1e-9) << deg;
  }
}

TEST(Rotation, GimbalLockKeepsTheFirstAngleAndTheRotation) {
  for (const EulerOrder& order : kAllEulerOrders) {
    const Eigen::Vector3d a(0.3, std::numbers::pi / 2, -0.5);
    const Eigen::Quaterniond q = eulerToQuaternion(a, order);
    const Eigen::Vector3d back = quaternionToEuler(q, order, Eigen::Vector3d(0.3, 1.5, 0));
    EXPECT_NEAR(back[0], 0.3, 1e-9) << order.toString();
    EXPECT_LT(eulerToQuaternion(back, order).angularDistance(q), 1e-9) << order.toString();
  }
}

TEST(Rotation, OrderStrings) {
  EXPECT_EQ(EulerOrder::fromString("zxy").toString(), "ZXY");
  EXPECT_THROW(EulerOrder::fromString("XXY"), InputError);
  EXPECT_THROW(EulerOrder::fromString("XY"), InputError);
  EXPECT_THROW(EulerOrder::fromString("XYW"), InputError);
}

}  // namespace
}  // namespace trajex::core
