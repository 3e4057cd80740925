// IK on real takes from ../shared/data/mocap.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include "test_data.h"
#include "trajex/core/endpoint_fit.h"
#include "trajex/core/ik.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/trajectory_filter.h"

namespace trajex::core {
namespace {

TEST(IkRealData, ReportsProgressAndCanBeCancelled) {
  // The bundled walk: 960 frames, eight chunks of 120.
  const io::Take take = io::readTake(test::projectDataDir() + "/demo/walk.bvh");
  const Trajectories p = jointPositions(take.skeleton, take.motion);
  std::atomic<int> calls{0}, lastTotal{0};
  IkOptions options;
  options.threads = 2;
  options.progress = [&](int done, int total) {
    ++calls;
    lastTotal = total;
    EXPECT_LE(done, total);
    return true;
  };
  const IkResult whole = solveIk(take.skeleton, take.motion, p, options);
  const int chunks = (take.motion.frameCount() + kIkChunkFrames - 1) / kIkChunkFrames;
  EXPECT_EQ(take.motion.frameCount(), 960);
  EXPECT_EQ(calls, chunks);
  EXPECT_EQ(lastTotal, chunks);
  // Two threads and a progress callback change nothing in the result.
  IkOptions plain;
  plain.threads = 1;
  EXPECT_EQ(solveIk(take.skeleton, take.motion, p, plain).positions.data(), whole.positions.data());
  options.progress = [](int done, int) { return done < 2; };
  EXPECT_THROW(solveIk(take.skeleton, take.motion, p, options), IkCancelled);
}

TEST(IkRealData, IdentityTargetsReturnTheTake) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  for (const char* path :
       {"asf-amc/02/02_01.amc", "bvh/bandai-namco/dataset-1_walk_normal_001.bvh"}) {
    SCOPED_TRACE(path);
    const io::Take take = io::readTake(dir + "/" + path);
    const Trajectories p = jointPositions(take.skeleton, take.motion);
    const IkResult r = solveIk(take.skeleton, take.motion, p);
    EXPECT_LT((r.positions.data() - p.data()).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LE(r.report.boneLengthError, 1e-9);
  }
}

// The solver stops a frame once its steps are small (IkOptions::settledStep) instead of after a
// fixed count. On full-body cartoon targets it must be as close to a solve run to convergence as
// four iterations per frame are (each joint's tracking RMS, and the 99th percentile of the
// joints' distance to the converged ones), within 2 mm, in fewer iterations.
TEST(IkRealData, SettledSolveIsAsCloseToConvergedAsFixedIterations) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  for (const std::string& path :
       {test::projectDataDir() + "/demo/walk.bvh", dir + "/asf-amc/86/86_01.amc"}) {
    SCOPED_TRACE(path);
    io::Take take = io::readTake(path);
    take.motion = take.motion.slice(0, std::min(1200, take.motion.frameCount()));
    const Trajectories p = jointPositions(take.skeleton, take.motion);
    const Trajectories targets =
        cartoonFilter(p, {0.1, SigmaUnit::Seconds}, 0.01, take.motion.fps());
    auto solve = [&](double settledStep, int iterations) {
      IkOptions options;
      options.settledStep = settledStep;
      options.maxIterations = iterations;
      return solveIk(take.skeleton, take.motion, targets, options);
    };
    const IkResult settled = solve(IkOptions{}.settledStep, 4);
    const IkResult fixed = solve(0, 4);
    const IkResult converged = solve(0, 40);
    // Largest relative difference of a joint's tracking RMS, and the 99th percentile distance.
    auto distance = [&](const IkResult& r, double& rms, double& p99) {
      rms = 0;
      for (std::size_t j = 0; j < r.report.trackingRms.size(); ++j)
        rms = std::max(rms, std::abs(r.report.trackingRms[j] - converged.report.trackingRms[j]) /
                                (converged.report.trackingRms[j] + 1e-12));
      std::vector<double> gap;
      for (int j = 0; j < p.jointCount(); ++j)
        for (int f = 0; f < p.frameCount(); ++f)
          gap.push_back((r.positions.position(j, f) - converged.positions.position(j, f)).norm());
      const auto at = gap.begin() + static_cast<std::ptrdiff_t>(gap.size() * 99 / 100);
      std::nth_element(gap.begin(), at, gap.end());
      p99 = *at;
    };
    double settledRms = 0, settledP99 = 0, fixedRms = 0, fixedP99 = 0;
    distance(settled, settledRms, settledP99);
    distance(fixed, fixedRms, fixedP99);
    const double twoMillimetres = 0.002 / take.skeleton.lengthUnit().metresPerUnit;
    EXPECT_LT(settledRms, 1.5 * fixedRms + 1e-3);
    EXPECT_LT(settledP99, std::max(1.5 * fixedP99, twoMillimetres));
    EXPECT_LE(settled.report.boneLengthError, 1e-9);
    EXPECT_LT(settled.report.meanIterations, 0.8 * fixed.report.meanIterations);
  }
}

TEST(IkRealData, BonesAreExactAfterExaggeration) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  for (const char* path :
       {"asf-amc/02/02_01.amc", "asf-amc/02/02_05.amc", "bvh/cmu-cgspeed/131_03.bvh",
        "bvh/bandai-namco/dataset-1_punch_normal_001.bvh"}) {
    SCOPED_TRACE(path);
    const io::Take take = io::readTake(dir + "/" + path);
    const Trajectories p = jointPositions(take.skeleton, take.motion);
    const Sigma sigma{0.1, SigmaUnit::Seconds};
    const Trajectories targets = cartoonFilter(p, sigma, 0.01, take.motion.fps());
    ASSERT_GT(boneLengths(take.skeleton, p, targets).maxRelative(),
              0.05);  // the filter stretched bones
    const IkResult r = solveIk(take.skeleton, take.motion, targets);
    EXPECT_LE(r.report.boneLengthError, 1e-9);
    EXPECT_TRUE(r.positions.data().allFinite());
    // The result follows the targets: on average much closer than the original was.
    double before = 0, after = 0;
    for (int j = 0; j < p.jointCount(); ++j) {
      before += (p.joint(j) - targets.joint(j)).rowwise().norm().mean();
      after += (r.positions.joint(j) - targets.joint(j)).rowwise().norm().mean();
    }
    EXPECT_LT(after, 0.6 * before);
  }
}

TEST(IkRealData, ExaggeratedTakeWrittenAsBvhReadsBackTheSame) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  for (const char* path :
       {"asf-amc/02/02_05.amc", "bvh/bandai-namco/dataset-1_walk_childish_001.bvh"}) {
    SCOPED_TRACE(path);
    const io::Take take = io::readTake(dir + "/" + path);
    const Trajectories p = jointPositions(take.skeleton, take.motion);
    const IkResult r =
        solveIk(take.skeleton, take.motion,
                cartoonFilter(p, {0.1, SigmaUnit::Seconds}, 0.01, take.motion.fps()));
    const io::Take back = io::parseBvh(io::formatBvh(r.skeleton, r.motion), "exaggerated.bvh");
    EXPECT_LT((jointPositions(back.skeleton, back.motion).data() - r.positions.data())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-6);
  }
}

TEST(IkRealData, NoPopsBetweenFrames) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  for (const char* path : {"asf-amc/02/02_01.amc", "asf-amc/02/02_05.amc"}) {
    SCOPED_TRACE(path);
    const io::Take take = io::readTake(dir + "/" + path);
    const Trajectories p = jointPositions(take.skeleton, take.motion);
    const Trajectories targets =
        cartoonFilter(p, {0.1, SigmaUnit::Seconds}, 0.01, take.motion.fps());
    const IkResult r = solveIk(take.skeleton, take.motion, targets);
    const io::Take original = io::toBvh(take);
    // Frame to frame, no joint turns more than 0.05 rad beyond what it turns in the take itself
    // (02_05 crosses a chunk seam at frame 240 and several more).
    for (int j = 0; j < r.skeleton.jointCount(); ++j)
      for (int f = 1; f < r.motion.frameCount(); ++f) {
        const double step =
            r.motion.localRotation(j, f).angularDistance(r.motion.localRotation(j, f - 1));
        const double before = original.motion.localRotation(j, f).angularDistance(
            original.motion.localRotation(j, f - 1));
        ASSERT_LT(step, before + 0.05) << r.skeleton.name(j) << " frame " << f;
      }
  }
}

// After IK too, a local edit leaves the frames outside it as they were: frames whose targets are
// the input's positions keep the input pose, so no correction is carried past the return.
TEST(IkRealData, LocalEditLeavesOtherFramesAsTheyWere) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const io::Take take = io::readTake(dir + "/asf-amc/02/02_05.amc");
  const Trajectories p = jointPositions(take.skeleton, take.motion);
  const FrameRange range{300, 420};
  const std::vector<FrameRange> ranges{range};
  const std::vector<int> joints{*take.skeleton.find("rwrist")};
  const FitOptions options;
  const FitResult fit = stretch(p, take.motion.fps(), ranges, joints, 3.0, options);
  const IkResult r = solveIk(take.skeleton, take.motion, fit.positions);
  const int blendEnd =
      range.last + static_cast<int>(std::round(options.blendS * take.motion.fps()));
  double outside = 0;
  for (int j = 0; j < p.jointCount(); ++j)
    for (int f = 0; f < p.frameCount(); ++f)
      if (f < range.first || f >= blendEnd)
        outside = std::max(outside, (r.positions.position(j, f) - p.position(j, f)).norm());
  EXPECT_LT(outside, 1e-6);
}

// The largest distance between two takes' joints over frames [first, last).
double largestGap(const Trajectories& a, const Trajectories& b, int first, int last) {
  double worst = 0;
  for (int f = first; f < last; ++f)
    for (int j = 0; j < a.jointCount(); ++j)
      worst = std::max(worst, (a.position(j, f) - b.position(j, f)).norm());
  return worst;
}

// CMU 86_01 (4,579 frames, 39 IK chunks), its positions and its cartoon-filtered trajectories.
class IkOn86_01 : public testing::Test {
 protected:
  void SetUp() override {
    TRAJEX_REQUIRE_REAL_DATA(dir);
    take = io::readTake(dir + "/asf-amc/86/86_01.amc");
    p = jointPositions(take.skeleton, take.motion);
    targets = cartoonFilter(p, {0.1, SigmaUnit::Seconds}, 0.01, take.motion.fps());
  }
  io::Take take;
  Trajectories p, targets;
};

// A preview solves only the chunks of frames around the one on screen (IkOptions::solveOnly)
// and gets there exactly what the whole solve gets, held feet and all (their holds are planned
// over the whole take first); the other frames keep the input's pose and stay out of the report.
TEST_F(IkOn86_01, SolvingSomeFramesGivesTheWholeSolvesFramesThere) {
  IkOptions options;
  options.keepFeet = true;
  options.footSpeedLimit = kExaggeratedFootSpeedLimit;
  const IkResult whole = solveIk(take.skeleton, take.motion, targets, options);
  std::atomic<int> chunks{0};
  options.progress = [&](int, int total) {
    chunks = total;
    return true;
  };
  options.solveOnly = {{1970, 2030}};  // within chunk 16: frames 1920–2039
  const int first = 1970 / kIkChunkFrames * kIkChunkFrames, last = first + kIkChunkFrames;
  ASSERT_LT(2030, last);
  const IkResult some = solveIk(take.skeleton, take.motion, targets, options);
  EXPECT_EQ(chunks, 1);
  EXPECT_EQ(largestGap(some.positions, whole.positions, first, last), 0.0);
  // Elsewhere the input's pose, in the same layout as the whole solve's.
  EXPECT_LT(largestGap(some.positions, p, 0, first), 1e-9);
  EXPECT_LT(largestGap(some.positions, p, last, p.frameCount()), 1e-9);
  EXPECT_GT(largestGap(whole.positions, p, 0, first), 0.3) << "the edit moves those frames";
  EXPECT_EQ(std::count(some.solved.begin(), some.solved.end(), 1), kIkChunkFrames);
  // The report covers the frames solved: no jump where they meet the input's.
  EXPECT_LT(some.report.footMoveOverInput, 1.2);
  EXPECT_LE(some.report.boneLengthError, 1e-9);
}

// A second solve with some targets re-aimed (the passes that meet end points) re-solves only the
// chunks whose goals changed, and its result is what a fresh solve gives.
TEST_F(IkOn86_01, ASolveAfterAnotherReSolvesOnlyWhatChanged) {
  IkOptions options;
  options.keepFeet = true;
  const IkResult first = solveIk(take.skeleton, take.motion, targets, options);
  Trajectories aimed = targets;
  const int wrist = *take.skeleton.find("rwrist");
  for (int f = 1340; f <= 1400; ++f)
    aimed.setPosition(wrist, f, aimed.position(wrist, f) + Eigen::Vector3d(0.5, 0.2, 0));
  const IkResult fresh = solveIk(take.skeleton, take.motion, aimed, options);
  std::atomic<int> chunks{0};
  options.progress = [&](int, int total) {
    chunks = total;
    return true;
  };
  options.previous = &first;
  const IkResult again = solveIk(take.skeleton, take.motion, aimed, options);
  EXPECT_EQ(chunks, 1) << "frames 1340–1400 lie in chunk 11 (1320–1439) alone, and before "
                          "chunk 12's run-in (from 1416)";
  EXPECT_EQ(largestGap(again.positions, fresh.positions, 0, p.frameCount()), 0.0);
  for (int j = 0; j < p.jointCount(); ++j)
    for (int f = 0; f < p.frameCount(); f += 97)
      EXPECT_TRUE(
          again.motion.localRotation(j, f).isApprox(fresh.motion.localRotation(j, f), 1e-12));
  EXPECT_LT((again.motion.channels() - fresh.motion.channels()).cwiseAbs().maxCoeff(), 1e-9);
}

// The input's positions and planted feet handed in (as each pass of an edit hands them) give the
// solve it makes from its own; positions of the wrong size are refused.
TEST(IkRealData, InputPositionsAndContactsGivenAreThoseItWouldFind) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const io::Take take = io::readTake(dir + "/asf-amc/02/02_01.amc");
  const Trajectories p = jointPositions(take.skeleton, take.motion);
  const Trajectories targets = cartoonFilter(p, {0.1, SigmaUnit::Seconds}, 0.01, take.motion.fps());
  IkOptions options;
  options.keepFeet = true;
  const IkResult own = solveIk(take.skeleton, take.motion, targets, options);
  options.inputPositions = &p;
  options.contacts = detectFootContacts(take.skeleton, p, take.motion.fps());
  const IkResult given = solveIk(take.skeleton, take.motion, targets, options);
  EXPECT_EQ(given.positions.data(), own.positions.data());
  EXPECT_EQ(given.report.footSkateResult, own.report.footSkateResult);
  const Trajectories shorter(p.jointCount(), p.frameCount() - 1);
  options.inputPositions = &shorter;
  EXPECT_THROW(solveIk(take.skeleton, take.motion, targets, options), std::logic_error);
}

TEST(IkRealData, KeepingFeetPlantedReducesFootSkate) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const io::Take take = io::readTake(dir + "/asf-amc/02/02_01.amc");
  const Trajectories p = jointPositions(take.skeleton, take.motion);
  const FootContacts contacts = detectFootContacts(take.skeleton, p, take.motion.fps());
  ASSERT_EQ(contacts.feet.size(), 2u);
  int planted = 0;
  for (const auto& c : contacts.contact)
    planted += static_cast<int>(std::count(c.begin(), c.end(), 1));
  EXPECT_GT(planted, 100);  // both feet spend a good part of a walk on the ground
  const Trajectories targets = cartoonFilter(p, {0.1, SigmaUnit::Seconds}, 0.01, take.motion.fps());
  IkOptions free;
  IkOptions feet;
  feet.keepFeet = true;
  const IkResult loose = solveIk(take.skeleton, take.motion, targets, free);
  const IkResult held = solveIk(take.skeleton, take.motion, targets, feet);
  // The skate counts each release step, where a held foot starts to move again: 0.27 × loose.
  EXPECT_LT(held.report.footSkateResult, 0.4 * loose.report.footSkateResult);
  EXPECT_LT(held.report.footSkateResult, held.report.footSkateInput);
  EXPECT_LE(held.report.boneLengthError, 1e-9);
}

// Largest distance a joint moves from one frame to the next.
double largestStep(const Trajectories& p, int joint) {
  double worst = 0;
  for (int f = 1; f < p.frameCount(); ++f)
    worst = std::max(worst, (p.position(joint, f) - p.position(joint, f - 1)).norm());
  return worst;
}

// Held feet ease out of their hold: on the exaggerated walks no foot joint moves faster from one
// frame to the next than 1.2 × the input's fastest move of that joint (before the blended hold, a
// released toe jumped 2.1 units in one frame on 02_01 against the input's 0.64), and the skate
// over the stance frames, release steps included, stays below the input's. Measured: 1.14–1.17 ×,
// skate 0.002–0.012 m/s against the input's 0.041–0.088. The jump (02_04) and the dance's kick
// (05_06) need the solve's second look at fast feet: without it 1.25 × and 2.48 ×; with it
// 1.19 × and 1.18 ×.
TEST(IkRealData, HeldFeetAreReleasedWithoutAPop) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  for (const char* path : {"asf-amc/02/02_01.amc", "bvh/cmu-cgspeed/131_01.bvh",
                           "bvh/bandai-namco/dataset-1_walk_normal_001.bvh", "asf-amc/02/02_04.amc",
                           "bvh/cmu-other/05_06.bvh"}) {
    SCOPED_TRACE(path);
    const io::Take take = io::readTake(dir + "/" + path);
    const Trajectories p = jointPositions(take.skeleton, take.motion);
    const Trajectories targets =
        cartoonFilter(p, {0.1, SigmaUnit::Seconds}, 0.01, take.motion.fps());
    IkOptions feet;
    feet.keepFeet = true;
    feet.footSpeedLimit = kExaggeratedFootSpeedLimit;
    const IkResult held = solveIk(take.skeleton, take.motion, targets, feet);
    const FootContacts contacts = detectFootContacts(take.skeleton, p, take.motion.fps());
    ASSERT_EQ(contacts.feet.size(), 2u);
    double worst = 0;
    for (const auto& foot : contacts.feet)
      for (int j : foot) {
        SCOPED_TRACE(take.skeleton.name(j));
        const double ratio = largestStep(held.positions, j) / largestStep(p, j);
        EXPECT_LE(ratio, 1.2);
        worst = std::max(worst, ratio);
      }
    EXPECT_NEAR(held.report.footMoveOverInput, worst, 1e-9);
    EXPECT_LT(held.report.footSkateResult, held.report.footSkateInput);
    EXPECT_NEAR(held.report.footSkateInput, footSkate(contacts, p, take.motion.fps()), 1e-12);
    EXPECT_LE(held.report.boneLengthError, 1e-9);
  }
}

// The skate counts the step off each contact's last frame: a foot that slides away on release
// is seen.
TEST(IkRealData, FootSkateCountsTheReleaseStep) {
  Trajectories p(1, 4);
  for (int f = 0; f < 4; ++f) p.setPosition(0, f, {f == 3 ? 1.0 : 0.0, 0, 0});
  FootContacts c;
  c.feet = {{0}};
  c.contact = {{1, 1, 1, 0}};
  EXPECT_DOUBLE_EQ(footSkate(c, p, 10), 10.0 / 3);  // one unit in a tenth of a second, of three
}

TEST(IkRealData, JointLimitsKeepAsfDofs) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const io::Take take = io::readTake(dir + "/asf-amc/02/02_01.amc");
  const Trajectories p = jointPositions(take.skeleton, take.motion);
  const Trajectories targets = cartoonFilter(p, {0.1, SigmaUnit::Seconds}, 0.01, take.motion.fps());
  IkOptions options;
  options.jointLimits = true;
  const IkResult r = solveIk(take.skeleton, take.motion, targets, options);
  EXPECT_LE(r.report.boneLengthError, 1e-9);
  // The knee (ltibia) has one dof, rx, within (-10, 170) degrees: no other rotation remains.
  const int knee = *take.skeleton.find("ltibia");
  const Joint& j = take.skeleton.joint(knee);
  for (int f = 0; f < r.motion.frameCount(); f += 7) {
    const Eigen::Quaterniond inFrame =
        j.axis.conjugate() * r.motion.localRotation(knee, f) * j.axis;
    const Eigen::AngleAxisd aa(inFrame);
    if (aa.angle() > 1e-6) {
      EXPECT_GT(std::abs(aa.axis().x()), 1 - 1e-6) << "frame " << f;
    }
    EXPECT_LE(radToDeg(aa.angle()), 170 + 1e-6);
  }
}

}  // namespace
}  // namespace trajex::core
