#include "trajex/core/skeleton.h"

#include <gtest/gtest.h>

#include "trajex/core/error.h"

namespace trajex::core {
namespace {

Joint joint(std::string name, int parent, std::vector<Channel> channels,
            ChannelConvention convention = ChannelConvention::Bvh) {
  Joint j;
  j.name = std::move(name);
  j.parent = parent;
  j.channels = std::move(channels);
  j.convention = convention;
  j.offset = Eigen::Vector3d(0, 1, 0);
  return j;
}

TEST(Skeleton, ChannelLayoutAndLookups) {
  Skeleton s({joint("hips", -1,
                    {Channel::Xposition, Channel::Yposition, Channel::Zposition, Channel::Zrotation,
                     Channel::Xrotation, Channel::Yrotation}),
              joint("spine", 0, {Channel::Yrotation}), joint("head", 1, {}),
              joint("leg", 0, {Channel::Xrotation, Channel::Zrotation})},
             {}, AngleUnit::Degrees);
  EXPECT_EQ(s.jointCount(), 4);
  EXPECT_EQ(s.channelCount(), 9);
  EXPECT_EQ(s.channelOffset(0), 0);
  EXPECT_EQ(s.channelOffset(1), 6);
  EXPECT_EQ(s.channelOffset(2), 7);
  EXPECT_EQ(s.channelOffset(3), 7);
  EXPECT_EQ(*s.find("leg"), 3);
  EXPECT_FALSE(s.find("arm"));
  EXPECT_EQ(s.children(0), (std::vector<int>{1, 3}));
  EXPECT_EQ(s.roots(), (std::vector<int>{0}));
  EXPECT_TRUE(s.isLeaf(2));
  EXPECT_FALSE(s.isLeaf(1));
  // BVH: matrix order is the channel order.
  EXPECT_EQ(s.rotationOrder(0).toString(), "ZXY");
  EXPECT_EQ(s.rotationChannels(0), (std::array<int, 3>{3, 4, 5}));
  EXPECT_EQ(s.rotationChannelCount(1), 1);
  EXPECT_EQ(s.rotationOrder(1).axes[0], Axis::Y);
  EXPECT_EQ(s.rotationChannels(3)[0], 0);
  EXPECT_EQ(s.rotationChannels(3)[1], 1);
  EXPECT_EQ(s.rotationChannels(3)[2], -1);
  EXPECT_TRUE(s.hasAnimatedTranslation(0));
  EXPECT_FALSE(s.hasAnimatedTranslation(1));
  EXPECT_FALSE(s.isBvhCompatible());  // spine and leg have 1 and 2 rotation channels
}

TEST(Skeleton, AsfDofsAreAppliedInListedOrder) {
  // dof rx rz: x first, so R = Rz · Rx and the matrix order is Z, X.
  Skeleton s({joint("root", -1, {}, ChannelConvention::Asf),
              joint("bone", 0, {Channel::Xrotation, Channel::Zrotation}, ChannelConvention::Asf)},
             {}, AngleUnit::Degrees);
  EXPECT_EQ(s.rotationOrder(1).axes[0], Axis::Z);
  EXPECT_EQ(s.rotationOrder(1).axes[1], Axis::X);
  EXPECT_EQ(s.rotationChannels(1)[0], 1);
  EXPECT_EQ(s.rotationChannels(1)[1], 0);
}

TEST(Skeleton, RejectsStructuralErrors) {
  EXPECT_THROW(Skeleton({}, {}, AngleUnit::Degrees), InputError);
  EXPECT_THROW(Skeleton({joint("a", -1, {}), joint("a", 0, {})}, {}, AngleUnit::Degrees),
               InputError);
  EXPECT_THROW(Skeleton({joint("a", 1, {}), joint("b", -1, {})}, {}, AngleUnit::Degrees),
               InputError);
  EXPECT_THROW(
      Skeleton({joint("a", -1, {Channel::Xrotation, Channel::Xrotation})}, {}, AngleUnit::Degrees),
      InputError);
  Joint bad = joint("a", -1, {});
  bad.offset.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Skeleton({bad}, {}, AngleUnit::Degrees), InputError);
  EXPECT_THROW(Skeleton({joint("a", -1, {Channel::Length})}, {}, AngleUnit::Degrees), InputError);
}

TEST(Skeleton, GuessesLengthUnitsFromTheRestPoseSize) {
  EXPECT_DOUBLE_EQ(guessLengthUnit(1.75).metresPerUnit, 1.0);
  EXPECT_DOUBLE_EQ(guessLengthUnit(168).metresPerUnit, 0.01);
  EXPECT_DOUBLE_EQ(guessLengthUnit(1650).metresPerUnit, 0.001);
  EXPECT_DOUBLE_EQ(guessLengthUnit(67).metresPerUnit, 0.0254);
  EXPECT_DOUBLE_EQ(guessLengthUnit(30).metresPerUnit, 0.0254 / 0.45);
  EXPECT_FALSE(guessLengthUnit(30).known);
  // A child trajex wrote in centimetres (retarget --units cm; a 2-year-old's rest pose is 0.77
  // to 0.92 m across) or metres reads back so, though inches would be nearer to an adult's size.
  EXPECT_DOUBLE_EQ(guessLengthUnit(76).metresPerUnit, 0.01);
  EXPECT_DOUBLE_EQ(guessLengthUnit(106).metresPerUnit, 0.01);
  EXPECT_DOUBLE_EQ(guessLengthUnit(0.76).metresPerUnit, 1.0);
  // An adult of up to 1.9 m in inches is still inches; CMU's own units stay CMU units.
  EXPECT_DOUBLE_EQ(guessLengthUnit(74).metresPerUnit, 0.0254);
  EXPECT_DOUBLE_EQ(guessLengthUnit(24).metresPerUnit, 0.0254 / 0.45);
  EXPECT_DOUBLE_EQ(guessLengthUnit(3.2).metresPerUnit, 1.0);  // a tall figure in metres
}

}  // namespace
}  // namespace trajex::core
