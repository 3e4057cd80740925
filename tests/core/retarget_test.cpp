#include "trajex/core/retarget.h"

#include <gtest/gtest.h>

#include "test_data.h"
#include "trajex/core/error.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"

namespace trajex::core {
namespace {

TEST(ChildProportions, FollowTheTabulatedRatiosAndStatures) {
  const BodyProportions six = childProportions(6);
  EXPECT_DOUBLE_EQ(six.head, 0.162);
  EXPECT_DOUBLE_EQ(six.leg, 0.459);
  EXPECT_NEAR(six.trunk, 0.541 - 0.162, 1e-12);
  EXPECT_DOUBLE_EQ(six.statureMetres, 1.157);
  const BodyProportions seven = childProportions(7);  // halfway between 6 and 8
  EXPECT_NEAR(seven.leg, (0.459 + 0.469) / 2, 1e-12);
  EXPECT_NEAR(seven.statureMetres, (1.157 + 1.281) / 2, 1e-12);
  EXPECT_DOUBLE_EQ(childProportions(30).leg, 0.476);  // adult
  EXPECT_THROW(childProportions(1), InputError);
  const BodyProportions byHeight = childProportionsForStature(1.281);
  EXPECT_NEAR(byHeight.ageYears, 8, 1e-9);
  EXPECT_THROW(childProportionsForStature(0.5), InputError);
  EXPECT_EQ(parseChoice<RetargetMethod>("sync", "--method"), RetargetMethod::Sync);
  EXPECT_THROW(parseChoice<RetargetMethod>("magic", "--method"), InputError);
}

class RetargetWalk : public ::testing::Test {
 protected:
  void SetUp() override {
    TRAJEX_REQUIRE_REAL_DATA(dir);
    take = io::readTake(dir + "/asf-amc/02/02_01.amc");
  }
  RetargetResult run(RetargetMethod m, const BodyProportions& p) {
    RetargetOptions o;
    o.method = m;
    return retargetToProportions(take.skeleton, take.motion, p, o);
  }
  io::Take take;
};

TEST_F(RetargetWalk, BodyPartsOfTheCmuSkeleton) {
  const io::Take bvh = io::toBvh(take);
  auto part = [&](const char* joint) {
    return bodyPartOf(bvh.skeleton, *bvh.skeleton.find(joint));
  };
  EXPECT_EQ(part("ltibia"), BodyPart::Leg);  // the femur, hip to knee
  EXPECT_EQ(part("lfoot"), BodyPart::Leg);   // the tibia, knee to ankle
  EXPECT_EQ(part("ltoes"), BodyPart::Foot);
  EXPECT_EQ(part("lfemur"), BodyPart::Hips);  // the pelvis half
  EXPECT_EQ(part("lradius"), BodyPart::Arm);  // the humerus
  EXPECT_EQ(part("lhumerus"), BodyPart::Shoulders);
  EXPECT_EQ(part("lhand"), BodyPart::Hand);
  EXPECT_EQ(part("head"), BodyPart::Head);
  EXPECT_EQ(part("thorax"), BodyPart::Trunk);
}

TEST_F(RetargetWalk, SameProportionsGiveTheSameTake) {
  RetargetOptions o;
  o.method = RetargetMethod::Naive;
  o.sourceStatureMetres = 1.7;
  const RetargetResult r =
      retargetToProportions(take.skeleton, take.motion, adultProportions(1.7), o);
  EXPECT_DOUBLE_EQ(r.report.legRatio, 1.0);
  const Trajectories a = jointPositions(take.skeleton, take.motion);
  const Trajectories b = jointPositions(r.skeleton, r.motion);
  EXPECT_LT((a.data() - b.data()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(RetargetWalk, SyncKeepsPaceWithoutSliding) {
  const BodyProportions child = childProportions(6);
  const RetargetResult naive = run(RetargetMethod::Naive, child);
  const RetargetResult velocity = run(RetargetMethod::Velocity, child);
  const RetargetResult sync = run(RetargetMethod::Sync, child);
  // The child's bones follow the table: its leg is leg/H · H_child.
  EXPECT_NEAR(naive.report.legRatio, 0.459 * 1.157 / (0.476 * naive.report.sourceStature), 1e-12);
  EXPECT_NEAR(naive.report.velocityRatio, std::sqrt(naive.report.legRatio), 1e-12);
  const Trajectories adult = jointPositions(take.skeleton, take.motion);
  const int root = *take.skeleton.find("root");
  const double travel =
      (adult.position(root, adult.frameCount() - 1) - adult.position(root, 0)).norm();
  // The miniature falls behind by about (1 − k) of the distance; sync stays within 2 %.
  EXPECT_GT(naive.report.progressGapEnd, 0.2 * travel);
  EXPECT_LT(velocity.report.progressGapEnd, naive.report.progressGapEnd);
  EXPECT_LT(sync.report.progressGapEnd, 0.02 * travel);
  EXPECT_LT(sync.report.progressGapMax, 0.05 * travel);
  // Speeding the miniature up makes it slide; the synchronised child slides least.
  EXPECT_GT(velocity.report.footSkate, naive.report.footSkate);
  EXPECT_LT(sync.report.footSkate, naive.report.footSkate);
  EXPECT_LE(sync.report.boneLengthError, 1e-9);
  EXPECT_EQ(sync.motion.frameCount(), take.motion.frameCount());
}

TEST_F(RetargetWalk, OntoItsOwnSkeletonTheLandmarksStayPut) {
  const SkeletonRetargetResult r = retargetToSkeleton(take.skeleton, take.motion, take.skeleton);
  EXPECT_NEAR(r.report.scale, 1.0, 1e-12);
  ASSERT_EQ(r.report.pairs.size(), 19u);
  const Trajectories a = jointPositions(take.skeleton, take.motion);
  const Trajectories b = jointPositions(r.skeleton, r.motion);
  for (const auto& [from, to] : r.report.pairs) {
    const int j = *take.skeleton.find(from);
    for (int f = 0; f < a.frameCount(); f += 5)
      EXPECT_LT((a.position(j, f) - b.position(j, f)).norm(), 1e-5) << from << " frame " << f;
  }
  EXPECT_LE(r.report.boneLengthError, 1e-9);
}

TEST_F(RetargetWalk, OntoOtherSkeletonFiles) {
  const std::string dir = test::realDataDir();
  for (const char* path :
       {"bvh/cmu-cgspeed/131_01.bvh", "bvh/bandai-namco/dataset-1_walk_normal_001.bvh"}) {
    SCOPED_TRACE(path);
    const io::Take other = io::readTake(dir + "/" + path);
    const SkeletonRetargetResult r = retargetToSkeleton(take.skeleton, take.motion, other.skeleton);
    EXPECT_EQ(r.report.pairs.size(), 19u);
    EXPECT_LE(r.report.boneLengthError, 1e-9);
    const Trajectories p = jointPositions(r.skeleton, r.motion);
    const int head = *r.skeleton.find("Head");
    const int hips = *r.skeleton.find("Hips");
    double lowest = 1e300;
    for (int j = 0; j < p.jointCount(); ++j) lowest = std::min(lowest, p.channel(j, 1).minCoeff());
    const double legs = p.position(hips, 0).y() - lowest;
    for (int f = 0; f < p.frameCount(); ++f)
      ASSERT_GT(p.position(head, f).y(), p.position(hips, f).y()) << f;
    EXPECT_LT(std::abs(lowest), 0.05 * legs);      // the feet stay on the ground
    EXPECT_LT(r.report.trackingRms, 0.06 * legs);  // landmarks followed within a few centimetres
  }
  EXPECT_THROW(retargetToSkeleton(take.skeleton, take.motion, take.skeleton, {{"nope", "root"}}),
               InputError);
}

}  // namespace
}  // namespace trajex::core
