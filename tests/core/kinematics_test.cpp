#include "trajex/core/kinematics.h"

#include <gtest/gtest.h>

namespace trajex::core {
namespace {

// root (translated, Zrotation) -> arm (offset +X, Xrotation) -> hand (offset +Y, no channels,
// end site +Z). Positions for frame 0 are worked out by hand in the test.
Skeleton threeJoints() {
  Joint root;
  root.name = "root";
  root.channels = {Channel::Xposition, Channel::Yposition, Channel::Zposition, Channel::Zrotation};
  Joint arm;
  arm.name = "arm";
  arm.parent = 0;
  arm.offset = {1, 0, 0};
  arm.channels = {Channel::Xrotation};
  Joint hand;
  hand.name = "hand";
  hand.parent = 1;
  hand.offset = {0, 1, 0};
  hand.endSite = Eigen::Vector3d(0, 0, 1);
  return Skeleton({root, arm, hand}, {}, AngleUnit::Degrees);
}

TEST(Kinematics, HandWorkedThreeJointChain) {
  const Skeleton s = threeJoints();
  ChannelMatrix values(2, 5);
  values << 1, 2, 3, 90, 90,  // frame 0: root at (1,2,3) turned 90° about Z, arm 90° about X
      0, 0, 0, 0, 0;          // frame 1: rest pose at the origin
  const Motion m = Motion::fromChannels(s, 1.0 / 30, values);
  const WorldMotion w = forwardKinematics(s, m, {.rotations = true});
  // Frame 0: arm = (1,2,3) + Rz90·(1,0,0) = (1,3,3).
  //          hand = arm + Rz90·Rx90·(0,1,0) = (1,3,3) + Rz90·(0,0,1) = (1,3,4).
  //          end site = hand + Rz90·Rx90·(0,0,1) = (1,3,4) + Rz90·(0,-1,0) = (2,3,4).
  EXPECT_TRUE(w.positions.position(0, 0).isApprox(Eigen::Vector3d(1, 2, 3), 1e-12));
  EXPECT_TRUE(w.positions.position(1, 0).isApprox(Eigen::Vector3d(1, 3, 3), 1e-12));
  EXPECT_TRUE(w.positions.position(2, 0).isApprox(Eigen::Vector3d(1, 3, 4), 1e-12));
  const Trajectories ends = endSitePositions(s, m, w);
  ASSERT_EQ(ends.jointCount(), 1);
  EXPECT_TRUE(ends.position(0, 0).isApprox(Eigen::Vector3d(2, 3, 4), 1e-12));
  // Frame 1: rest pose.
  EXPECT_TRUE(w.positions.position(1, 1).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  EXPECT_TRUE(w.positions.position(2, 1).isApprox(Eigen::Vector3d(1, 1, 0), 1e-12));
  EXPECT_TRUE(ends.position(0, 1).isApprox(Eigen::Vector3d(1, 1, 1), 1e-12));
}

TEST(Kinematics, TrajectoriesAreChannelContiguous) {
  const Skeleton s = threeJoints();
  ChannelMatrix values = ChannelMatrix::Zero(3, 5);
  values.col(0) << 0, 1, 2;  // root x moves
  const Motion m = Motion::fromChannels(s, 0.1, values);
  const Trajectories t = jointPositions(s, m);
  // Column 3k + c is coordinate c of joint k over time, one contiguous array.
  const double* x = t.channel(2, 0).data();
  EXPECT_EQ(x[0], 1);
  EXPECT_EQ(x[1], 2);
  EXPECT_EQ(x[2], 3);
  EXPECT_EQ(t.joint(2).rows(), 3);
  EXPECT_EQ(t.channel(2, 1).data(), x + 3);
}

TEST(Kinematics, FromPoseEncodesChannelsThatDecodeToTheSamePose) {
  Joint root;
  root.name = "root";
  root.channels = {Channel::Xposition, Channel::Yposition, Channel::Zposition,
                   Channel::Yrotation, Channel::Xrotation, Channel::Zrotation};
  Joint child;
  child.name = "child";
  child.parent = 0;
  child.offset = {0, 2, 0};
  child.channels = {Channel::Zrotation, Channel::Yrotation, Channel::Xrotation};
  child.endSite = Eigen::Vector3d(0, 1, 0);
  const Skeleton s({root, child}, {}, AngleUnit::Degrees);
  const int frames = 50;
  std::vector<Eigen::Quaterniond> rotations(2 * frames);
  std::vector<Eigen::Vector3d> translations(2 * frames);
  for (int f = 0; f < frames; ++f) {
    // A spin about Y that goes past 180°: the encoded angles must stay continuous.
    rotations[f] =
        eulerToQuaternion(Eigen::Vector3d(0.1 * f, 0.2, -0.1), EulerOrder::fromString("YXZ"));
    rotations[frames + f] =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * f, Eigen::Vector3d(1, 2, 3).normalized()));
    translations[f] = Eigen::Vector3d(f, 1, -f);
    translations[frames + f] = child.offset;
  }
  const Motion m = Motion::fromPose(s, 1.0 / 60, rotations, translations);
  for (int f = 0; f < frames; ++f) {
    EXPECT_LT(m.localRotation(0, f).angularDistance(rotations[f]), 1e-12);
    EXPECT_LT(m.localRotation(1, f).angularDistance(rotations[frames + f]), 1e-12);
    EXPECT_TRUE(m.localTranslation(0, f).isApprox(translations[f]));
    if (f > 0) {
      for (int c = 3; c < 9; ++c)  // the rotation channels
        EXPECT_LT(std::abs(m.channels()(f, c) - m.channels()(f - 1, c)), 10.0) << "frame " << f;
    }
  }
}

}  // namespace
}  // namespace trajex::core
