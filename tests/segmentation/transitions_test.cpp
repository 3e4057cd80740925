#include "trajex/segmentation/transitions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_data.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/joint_names.h"
#include "trajex/core/kinematics.h"
#include "trajex/segmentation/segment_take.h"
#include "trajex/segmentation/segments_io.h"

namespace trajex::segmentation {
namespace {

constexpr double kFps = 120;

// A smooth step from a to b over frames [from, to].
double ramp(int f, int from, int to, double a, double b) {
  const double t = std::clamp((f - from) / double(to - from), 0.0, 1.0);
  return a + (b - a) * t * t * (3 - 2 * t);
}

// The bundled walk's skeleton with every joint at the origin but the head (1.7 m up), the toes
// (on the floor) and the pelvis, whose height follows `pelvis` (in body heights): a posture
// series made to order.
struct Posture {
  core::Skeleton skeleton;
  core::Trajectories positions;
};

// With `hand`, the right wrist's height over the pelvis too (in body heights; otherwise it
// stays at the origin).
template <typename Height>
Posture posture(int frames, Height pelvis, double (*hand)(int) = nullptr) {
  const core::io::Take take = core::io::readTake(test::projectDataDir() + "/demo/walk.bvh");
  Posture out{take.skeleton, core::Trajectories(take.skeleton.jointCount(), frames)};
  const int head = *core::landmarkJoint(take.skeleton, "head");
  const int hips = *core::landmarkJoint(take.skeleton, "pelvis");
  const int wrist = *core::landmarkJoint(take.skeleton, "right wrist");
  for (int f = 0; f < frames; ++f) {
    out.positions.setPosition(head, f, {0, 1.7, 0});
    out.positions.setPosition(hips, f, {0, 1.7 * pelvis(f), 0});
    if (hand) out.positions.setPosition(wrist, f, {0.2, 1.7 * (pelvis(f) + hand(f)), 0});
  }
  return out;
}

TEST(Transitions, ASitDownJoinsTheActivityItLeadsInto) {
  // Standing and swaying until 600, sitting down over 600–800, seated and swaying after.
  const Posture p = posture(2400, [](int f) {
    return ramp(f, 600, 800, 0.55, 0.40) + 0.01 * std::sin(2 * std::numbers::pi * f / 120.0);
  });
  const std::vector<int> cuts{590, 810, 1500};
  const std::vector<int> joined = joinTransitions(cuts, p.skeleton, p.positions, kFps, 1.0);
  ASSERT_EQ(joined.size(), 2u);
  // One cut where the body starts to sit (the height has moved a tenth of its drop), within
  // the smoothing's reach of frame 600.
  EXPECT_NEAR(joined[0], 630, 35);
  EXPECT_EQ(joined[1], 1500);
  // Asked to keep them, every cut stands.
  EXPECT_EQ(joinTransitions(cuts, p.skeleton, p.positions, kFps, 1.0, {.join = false}), cuts);
}

TEST(Transitions, BobbingAndSmallShiftsAreNotTransitions) {
  // A walk's bob of 0.03 heights with a slow drift of 0.06 over the segment: the height ends
  // lower, but its path is many times that drift.
  const Posture walk = posture(2400, [](int f) {
    return 0.55 - 0.06 * std::clamp((f - 600) / 600.0, 0.0, 1.0) +
           0.03 * std::sin(2 * std::numbers::pi * f / 60.0);
  });
  const std::vector<int> cuts{599, 1199, 1800};
  EXPECT_EQ(joinTransitions(cuts, walk.skeleton, walk.positions, kFps, 1.0), cuts);
  // A posture that only moves one way but by less than the least change (a slight crouch).
  const Posture crouch = posture(2400, [](int f) { return ramp(f, 650, 850, 0.55, 0.52); });
  EXPECT_EQ(joinTransitions(cuts, crouch.skeleton, crouch.positions, kFps, 1.0), cuts);
  // A jump goes down, up and down again: far, but it ends where it began.
  const Posture jump = posture(2400, [](int f) {
    return ramp(f, 700, 760, 0.55, 0.45) + ramp(f, 760, 820, 0, 0.2) + ramp(f, 820, 900, 0, -0.1);
  });
  EXPECT_EQ(joinTransitions(cuts, jump.skeleton, jump.positions, kFps, 1.0), cuts);
}

TEST(Transitions, AtTheTakesStartTheClosingCutMovesToTheRamp) {
  // Seated until 300, standing up over 300–500, then standing: the first segment (0–520) is a
  // transition, so the take is cut where the body starts to rise.
  const Posture p = posture(2400, [](int f) { return ramp(f, 300, 500, 0.40, 0.55); });
  std::vector<int> joined = joinTransitions({520, 1500}, p.skeleton, p.positions, kFps, 1.0);
  ASSERT_EQ(joined.size(), 2u);
  EXPECT_NEAR(joined[0], 330, 35);
  // Rising from frame 60: a first segment that short is not kept, and the cut goes.
  const Posture early = posture(2400, [](int f) { return ramp(f, 60, 260, 0.40, 0.55); });
  joined = joinTransitions({280, 1500}, early.skeleton, early.positions, kFps, 1.0);
  EXPECT_EQ(joined, std::vector<int>{1500});
  // Two transitions in a row: the second's opening cut is already gone, so it stays as it is.
  const Posture twice = posture(
      2400, [](int f) { return ramp(f, 600, 800, 0.55, 0.45) + ramp(f, 820, 1000, 0, -0.1); });
  joined = joinTransitions({590, 810, 1010, 1800}, twice.skeleton, twice.positions, kFps, 1.0);
  ASSERT_EQ(joined.size(), 3u);
  EXPECT_NEAR(joined[0], 625, 35);
  EXPECT_EQ(joined[1], 1010);
}

TEST(Transitions, SettlingIntoAPoseJoinsTheActivityItLeadsInto) {
  // Seated and still, then the right hand rises to the brow over 70–170 and stays there (86_09's
  // look-around): the take's first segment is the hand's way up, and with the cut at the ramp
  // too near the start (0.6 s) the take is one activity.
  const Posture p = posture(
      2400, [](int) { return 0.40; }, [](int f) { return ramp(f, 70, 170, 0.0, 0.5); });
  EXPECT_EQ(joinTransitions({180, 1500}, p.skeleton, p.positions, kFps, 1.0),
            std::vector<int>{1500});
  // The same hand waving up and down is an activity of its own.
  const Posture wave = posture(
      2400, [](int) { return 0.40; },
      [](int f) { return 0.25 + 0.25 * std::sin(2 * std::numbers::pi * f / 60.0); });
  EXPECT_EQ(joinTransitions({180, 1500}, wave.skeleton, wave.positions, kFps, 1.0),
            (std::vector<int>{180, 1500}));
}

TEST(Transitions, APoseReachedEarlyAndHeldIsAnActivity) {
  // Sitting down over 600–700 and then seated, still, until the cut at 1199 where the body
  // stands up again: the height moves one way, but it arrives in the segment's first fifth, so
  // the segment is the seated activity and both its cuts stand.
  const Posture p = posture(
      2400, [](int f) { return ramp(f, 600, 700, 0.55, 0.40) + ramp(f, 1200, 1300, 0.0, 0.15); });
  const std::vector<int> cuts{599, 1199, 1800};
  EXPECT_EQ(joinTransitions(cuts, p.skeleton, p.positions, kFps, 1.0), cuts);
}

TEST(Transitions, SkeletonsWithoutTheLandmarksKeepEveryCut) {
  core::Joint a;
  a.name = "a";
  const core::Skeleton stick({a}, {}, core::AngleUnit::Degrees);
  const core::Trajectories p(1, 600);
  EXPECT_EQ(joinTransitions({200, 400}, stick, p, kFps, 1.0), (std::vector<int>{200, 400}));
}

// 86_09 walks, sits down (frames 1064–1232), looks around and claps seated, stands up
// (2838–2962), claps and walks; its labels begin look_around and stand_and_clap as the body
// starts to move. With the transitions kept the default cuts the ends of both as well (F1 0.80
// at ±1 s); joined, every labelled cut is found and no other (1.00).
TEST(Transitions, SittingDownAndStandingUpIn86_09) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const core::io::Take take = core::io::readTake(dir + "/asf-amc/86/86_09.amc");
  const core::Trajectories p = core::jointPositions(take.skeleton, take.motion);
  const std::vector<int> truth = readTruthCuts(dir + "/segmentation/cmu86_segments.csv", "86_09");
  SegmentRequest request;
  request.cuts.transitions.join = false;
  const std::vector<int> kept = segmentTake(take.skeleton, take.motion, p, request).cuts;
  request.cuts.transitions.join = true;
  const std::vector<int> joined = segmentTake(take.skeleton, take.motion, p, request).cuts;
  EXPECT_EQ(kept.size(), joined.size() + 2);
  const Evaluation e = evaluateCuts(truth, joined, 120);
  EXPECT_EQ(e.fp, 0) << ::testing::PrintToString(joined);
  EXPECT_EQ(e.fn, 0) << ::testing::PrintToString(joined);
  // The cut into look_around is where the body starts to sit, not after it sat.
  ASSERT_FALSE(joined.empty());
  EXPECT_LT(joined[0], 1100);
}

}  // namespace
}  // namespace trajex::segmentation
