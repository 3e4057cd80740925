#include "trajex/core/retarget.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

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

TEST_F(RetargetWalk, NaiveKeepsTheAdultsTravel) {
  const RetargetResult naive = run(RetargetMethod::Naive, childProportions(6));
  // The child's leg is Winter's thigh + shank scaled by the table's leg/H, whatever the source.
  EXPECT_NEAR(naive.report.childLegLength, 0.491 * 0.459 / 0.476 * 1.157, 1e-9);
  EXPECT_NEAR(naive.report.legRatio, naive.report.childLegLength / naive.report.sourceLegLength,
              1e-12);
  const Trajectories adult = jointPositions(take.skeleton, take.motion);
  const Trajectories child = jointPositions(naive.skeleton, naive.motion);
  const int root = *take.skeleton.find("root");
  ASSERT_EQ(child.frameCount(), adult.frameCount());
  for (int f = 0; f < adult.frameCount(); ++f) {
    EXPECT_NEAR(child.position(root, f).x(), adult.position(root, f).x(), 1e-9);
    EXPECT_NEAR(child.position(root, f).z(), adult.position(root, f).z(), 1e-9);
  }
  EXPECT_LT(naive.report.progressGapEnd, 1e-9);
}

// The three methods on takes of three actors (CMU 02 as ASF/AMC, CMU 131 as cgspeed BVH, Bandai
// Namco), retargeted to a 6-year-old: what each must show.
struct RealWalk {
  const char* path;
};
class RetargetMethods : public ::testing::TestWithParam<RealWalk> {};

TEST_P(RetargetMethods, MeetTheirGoals) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const RealWalk walk = GetParam();
  const io::Take take = io::readTake(dir + "/" + walk.path);
  auto run = [&](RetargetMethod m) {
    RetargetOptions o;
    o.method = m;
    return retargetToProportions(take.skeleton, take.motion, childProportions(6), o);
  };
  const RetargetResult naive = run(RetargetMethod::Naive);
  const RetargetResult velocity = run(RetargetMethod::Velocity);
  const RetargetResult sync = run(RetargetMethod::Sync);
  for (const RetargetResult* r : {&naive, &velocity, &sync}) {
    const RetargetReport& p = r->report;
    std::printf(
        "[%s] %-8s k %.3f time x%.3f | slide %.3f m/s (adult %.3f) | hover %+.4f m | onsets %d "
        "(adult %d, %d unmatched, max %.1f mean %.2f frames) | gap end %.3f m max %.3f m\n",
        walk.path,
        r == &naive      ? "naive"
        : r == &velocity ? "velocity"
                         : "sync",
        p.legRatio, p.timeScale, p.child.footSkate, p.source.footSkate, p.stanceHover,
        p.child.contactOnsets, p.source.contactOnsets, p.onsetsUnmatched, p.onsetOffsetMaxFrames,
        p.onsetOffsetMeanFrames, p.progressGapEnd, p.progressGapMax);
  }
  const double adultSlide = sync.report.source.footSkate;
  // naive: the baseline that slides (131_01 is mostly shuffling in place, where it slides least).
  EXPECT_GT(naive.report.child.footSkate, 1.1 * adultSlide);
  EXPECT_LT(naive.report.progressGapEnd, 1e-6);
  // velocity: the child's usual speed, √k of the adult's, in √k of the time per step.
  EXPECT_NEAR(velocity.report.velocityRatio, std::sqrt(velocity.report.legRatio), 1e-12);
  EXPECT_NEAR(velocity.report.timeScale, std::sqrt(velocity.report.legRatio), 1e-12);
  EXPECT_LE(velocity.report.child.footSkate, 1.2 * adultSlide);
  // sync: the adult's step timing and place.
  EXPECT_LE(sync.report.child.footSkate, 1.2 * adultSlide);
  // CMU 131_01 is a stylised walk whose feet shuffle at the contact detector's speed threshold:
  // its flags of 3-6 frames are not steps, in the adult or the child.
  EXPECT_GT(sync.report.source.contactOnsets, 0);
  EXPECT_EQ(sync.report.child.contactOnsets, sync.report.source.contactOnsets);
  EXPECT_EQ(sync.report.onsetsUnmatched, 0);
  EXPECT_LE(sync.report.onsetOffsetMaxFrames, 2);
  EXPECT_LE(std::abs(sync.report.stanceHover), 0.01);
  EXPECT_LE(sync.report.progressGapEnd, 0.05);
  EXPECT_LE(sync.report.boneLengthError, 1e-9);
  EXPECT_EQ(sync.motion.frameCount(), take.motion.frameCount());
}

INSTANTIATE_TEST_SUITE_P(
    RealTakes, RetargetMethods,
    ::testing::Values(RealWalk{"asf-amc/02/02_01.amc"}, RealWalk{"bvh/cmu-cgspeed/131_01.bvh"},
                      RealWalk{"bvh/bandai-namco/dataset-1_walk_normal_001.bvh"}),
    [](const auto& param) {
      return std::string(param.index == 0 ? "Cmu02_01" : param.index == 1 ? "Cmu131_01" : "Bandai");
    });

// Same age, same child: the child's stature and proportions come from the tables, not from the
// actor of the take.
TEST(RetargetChild, SameAgeGivesTheSameChildWhateverTheActor) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  std::vector<double> statures, legs;
  for (const char* path : {"asf-amc/02/02_01.amc", "bvh/cmu-cgspeed/131_01.bvh",
                           "bvh/bandai-namco/dataset-1_walk_normal_001.bvh"}) {
    SCOPED_TRACE(path);
    const io::Take take = io::readTake(dir + "/" + path);
    RetargetOptions o;
    o.method = RetargetMethod::Naive;
    const RetargetResult r =
        retargetToProportions(take.skeleton, take.motion, childProportions(6), o);
    // Measured on the child's rest skeleton the same way as on any other.
    statures.push_back(standingStature(r.skeleton));
    legs.push_back(r.report.childLegLength);
    std::printf(
        "[%s] source stature %.3f m (head top), %.3f m (standing, bones); child %.4f m, leg "
        "%.4f m, k %.3f\n",
        path, r.report.sourceStature, r.report.sourceStandingStature, statures.back(), legs.back(),
        r.report.legRatio);
    EXPECT_NEAR(statures.back(), 1.157, 0.01 * 1.157);
    EXPECT_GT(r.report.sourceStature, 1.4);
    EXPECT_LT(r.report.sourceStature, 2.0);
  }
  const auto [lo, hi] = std::minmax_element(statures.begin(), statures.end());
  EXPECT_LE(*hi / *lo - 1, 0.01);
  const auto [llo, lhi] = std::minmax_element(legs.begin(), legs.end());
  EXPECT_LE(*lhi / *llo - 1, 0.01);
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
