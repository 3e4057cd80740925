// The filters on real takes from ../shared/data/mocap.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "motion_checks.h"
#include "test_data.h"
#include "trajex/core/endpoint_fit.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/trajectory_filter.h"

namespace trajex::core {
namespace {

struct Loaded {
  io::Take take;
  Trajectories positions;
  double fps = 0;
  int joint(const char* name) const { return *take.skeleton.find(name); }
};

Loaded load(const std::string& dir, const char* path) {
  Loaded l;
  l.take = io::readTake(dir + "/" + path);
  l.positions = jointPositions(l.take.skeleton, l.take.motion);
  l.fps = l.take.motion.fps();
  return l;
}

// The punch of CMU 02_05 the edits below stretch: the right wrist over frames 300–420.
struct Punch : Loaded {
  int wrist = 0;
  FrameRange range{300, 420};
  std::vector<FrameRange> ranges{range};
  std::vector<int> joints;
};
Punch loadPunch(const std::string& dir) {
  Punch p;
  static_cast<Loaded&>(p) = load(dir, "asf-amc/02/02_05.amc");
  p.wrist = p.joint("rwrist");
  p.joints = {p.wrist};
  return p;
}

// The paper's claim, measured on CMU 02_05 (punch), right wrist, frames 300-420, ends held.
TEST(PaperClaim, EndPointsLieOnALineForSigmaInFrames) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const Loaded punch = load(dir, "asf-amc/02/02_05.amc");
  const int wrist = punch.joint("rwrist");
  const FrameRange range{300, 420};
  const EndPointLine frames =
      measureEndPointLine(punch.positions, punch.fps, wrist, range, {0.4, SigmaUnit::Frames},
                          {1.0, SigmaUnit::Frames}, 7, Boundary::Hold);
  EXPECT_LT(frames.maxDistanceOverChord, 0.022);
  EXPECT_NEAR(frames.gains.front(), 10.1, 0.1);
  EXPECT_NEAR(frames.gains.back(), 2.5, 0.05);
  for (std::size_t i = 1; i < frames.gains.size(); ++i)
    EXPECT_LT(frames.gains[i], frames.gains[i - 1]);
  // With σ in seconds the same widths are 48-120 frames and the end points leave the line.
  const EndPointLine seconds =
      measureEndPointLine(punch.positions, punch.fps, wrist, range, {0.4, SigmaUnit::Seconds},
                          {1.0, SigmaUnit::Seconds}, 7, Boundary::Hold);
  EXPECT_GT(seconds.maxDistanceOverChord, 5 * frames.maxDistanceOverChord);
  // Odd reflection at the ends puts them exactly on the chord line.
  const EndPointLine reflect =
      measureEndPointLine(punch.positions, punch.fps, wrist, range, {0.4, SigmaUnit::Frames},
                          {1.0, SigmaUnit::Frames}, 7, Boundary::Reflect);
  EXPECT_LT(reflect.maxDistanceOverChord, 1e-9);
}

TEST(PaperClaim, StretchOfThePunchInterpolatesAndHitsTheTarget) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const Loaded punch = load(dir, "asf-amc/02/02_05.amc");
  const std::vector<FrameRange> ranges{{300, 420}};
  const std::vector<int> joints{punch.joint("rwrist"), punch.joint("lwrist")};
  const FitResult r = stretch(punch.positions, punch.fps, ranges, joints, 5.0);
  ASSERT_EQ(r.segments.size(), 1u);
  for (const JointFit& fit : r.segments[0].joints) {
    EXPECT_EQ(fit.method, FitMethod::Interpolate) << punch.take.skeleton.name(fit.joint);
    EXPECT_LT(fit.endError, 1e-9);
    EXPECT_LT(fit.rotationDeg, 5.0);  // the end points lie near the chord, so the rotation is small
  }
  EXPECT_TRUE(r.positions.data().allFinite());
}

using test::p99VelocityChange;
using test::velocityChange;

// An end-point edit of the punch stays local: frames before the range and after its 0.3 s
// return equal the input exactly, the end point is still met, and at the seams (the range's
// start and end, the return's end) no joint's velocity jumps by more than the input's own
// change there plus 1.5 × max(1, K) × the input's 99th-percentile change for that joint.
TEST(PaperClaim, StretchOfThePunchIsLocalAndEasesInAndOut) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const Punch punch = loadPunch(dir);
  const int wrist = punch.wrist;
  const FrameRange& range = punch.range;
  const std::vector<FrameRange>& ranges = punch.ranges;
  const std::vector<int>& joints = punch.joints;
  const FitOptions options;  // return over 0.3 s, ease in over 0.1 s
  const int blendEnd = range.last + static_cast<int>(std::round(options.blendS * punch.fps));
  for (const double k : {0.5, 2.0, 3.0, 5.0}) {
    SCOPED_TRACE(k);
    const FitResult r = stretch(punch.positions, punch.fps, ranges, joints, k, options);
    const Trajectories& out = r.positions;
    for (int j = 0; j < out.jointCount(); ++j) {
      SCOPED_TRACE(punch.take.skeleton.name(j));
      const double before =
          (out.joint(j).topRows(range.first) - punch.positions.joint(j).topRows(range.first))
              .cwiseAbs()
              .maxCoeff();
      const int tail = out.frameCount() - blendEnd;
      const double after =
          (out.joint(j).bottomRows(tail) - punch.positions.joint(j).bottomRows(tail))
              .cwiseAbs()
              .maxCoeff();
      EXPECT_LT(before, 1e-9);
      EXPECT_LT(after, 1e-9);
      const double bound = 1.5 * std::max(1.0, k) * p99VelocityChange(punch.positions, j);
      for (const int seam : {range.first, range.last, blendEnd})
        EXPECT_LE(velocityChange(out, j, seam), velocityChange(punch.positions, j, seam) + bound)
            << "frame " << seam;
    }
    const Eigen::Vector3d start = punch.positions.position(wrist, range.first);
    const Eigen::Vector3d target =
        start + k * (punch.positions.position(wrist, range.last) - start);
    EXPECT_LT((out.position(wrist, range.last) - target).norm(), 1e-9);
  }
}

// Largest residual of the best-fitting similarity (rotation, uniform scale, translation) that
// maps the input's curve onto the result's, frames [first, last].
double shapeError(const Trajectories& input, const Trajectories& result, int joint, int first,
                  int last) {
  const int n = last - first + 1;
  const Eigen::Matrix3Xd from = input.joint(joint).middleRows(first, n).transpose();
  const Eigen::Matrix3Xd to = result.joint(joint).middleRows(first, n).transpose();
  const Eigen::Matrix4d t = Eigen::umeyama(from, to, true);
  const Eigen::Matrix3Xd mapped =
      (t.topLeftCorner<3, 3>() * from).colwise() + t.topRightCorner<3, 1>();
  return (mapped - to).colwise().norm().maxCoeff();
}

// Squash and stretch by interpolation: K = 1 gives the punch back; every K from 1/4 to 10 is
// reached between two widths that bracket it (the input and one seed width), and the stretched
// curve stays a scaled copy of the input to 2 % of the stretched chord for K from 1/2 to 5
// (after the ease-in's first 0.1 s). Measured: 0.01–1.5 %.
TEST(PaperClaim, SquashAndStretchOfThePunchInterpolateBetweenBracketingWidths) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const Punch punch = loadPunch(dir);
  const int wrist = punch.wrist;
  const FitResult same = stretch(punch.positions, punch.fps, punch.ranges, punch.joints, 1.0);
  EXPECT_LT((same.positions.data() - punch.positions.data()).cwiseAbs().maxCoeff(), 1e-9);
  const double chord = (punch.positions.position(wrist, punch.range.last) -
                        punch.positions.position(wrist, punch.range.first))
                           .norm();
  const int easeIn = static_cast<int>(std::round(FitOptions{}.easeInS * punch.fps));
  for (const double k : {0.25, 0.5, 0.75, 1.5, 2.0, 3.0, 5.0, 10.0}) {
    SCOPED_TRACE(k);
    const FitResult r = stretch(punch.positions, punch.fps, punch.ranges, punch.joints, k);
    const JointFit& fit = r.segments[0].joints[0];
    EXPECT_EQ(fit.method, FitMethod::Interpolate);
    EXPECT_TRUE(fit.fromInput);
    EXPECT_GE(fit.weight, 0);
    EXPECT_LE(fit.weight, 1);
    // The seed width lies beyond K: gain 1 (the input) and gain2 bracket it.
    EXPECT_LE(std::min(1.0, fit.gain2), k + 1e-12);
    EXPECT_GE(std::max(1.0, fit.gain2), k - 1e-12);
    EXPECT_LT(fit.endError, 1e-9);
    const double error = shapeError(punch.positions, r.positions, wrist, punch.range.first + easeIn,
                                    punch.range.last);
    std::cout << "K " << k << ": widths input, " << fit.sigma2.toString() << ", w " << fit.weight
              << ", shape error " << 100 * error / (k * chord) << " % of K x chord\n";
    if (k >= 0.5 && k <= 5) {
      EXPECT_LE(error, 0.02 * k * chord) << "width " << fit.sigma2.toString();
    }
  }
}

// The old behaviour on request: the end displacement is carried to the end of the take.
TEST(PaperClaim, StretchCanCarryTheEndDisplacement) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const Loaded punch = load(dir, "asf-amc/02/02_05.amc");
  const int wrist = punch.joint("rwrist");
  const std::vector<FrameRange> ranges{{300, 420}};
  const std::vector<int> joints{wrist};
  FitOptions options;
  options.after = AfterEdit::Carry;
  const FitResult r = stretch(punch.positions, punch.fps, ranges, joints, 3.0, options);
  const int last = punch.positions.frameCount() - 1;
  const Eigen::Vector3d endShift =
      r.positions.position(wrist, 420) - punch.positions.position(wrist, 420);
  EXPECT_GT(endShift.norm(), 1.0);
  EXPECT_LT(
      (r.positions.position(wrist, last) - punch.positions.position(wrist, last) - endShift).norm(),
      1e-9);
}

TEST(RealTakes, FiltersRunWithoutNanAndKeepTheirEnds) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  for (const char* path :
       {"asf-amc/02/02_01.amc", "asf-amc/02/02_05.amc", "asf-amc/02/02_04.amc",
        "bvh/bandai-namco/dataset-1_walk_childish_001.bvh", "bvh/cmu-cgspeed/131_03.bvh"}) {
    SCOPED_TRACE(path);
    const Loaded t = load(dir, path);
    const double scale = t.positions.data().cwiseAbs().maxCoeff();
    for (const Sigma& sigma : {Sigma{0.05, SigmaUnit::Seconds}, Sigma{0.5, SigmaUnit::Seconds},
                               Sigma{1, SigmaUnit::Frames}}) {
      const Trajectories cartoon =
          cartoonFilter(t.positions, sigma, 2 * std::pow(sigma.seconds(t.fps), 2), t.fps);
      ASSERT_TRUE(cartoon.data().allFinite());
      // The default boundary (odd reflection) leaves the first and last frames where they were.
      const int last = t.positions.frameCount() - 1;
      for (int j = 0; j < t.positions.jointCount(); ++j) {
        EXPECT_LT((cartoon.position(j, 0) - t.positions.position(j, 0)).norm(), 1e-9 * scale);
        EXPECT_LT((cartoon.position(j, last) - t.positions.position(j, last)).norm(), 1e-9 * scale);
      }
      const Trajectories seed = seedFilter(t.positions, sigma, t.fps);
      ASSERT_TRUE(seed.data().allFinite());
      for (int j = 0; j < t.positions.jointCount(); ++j)
        EXPECT_LT((seed.position(j, 0) - t.positions.position(j, 0)).norm(), 1e-9 * scale);
      const BoneLengthSignals bones = boneLengths(t.take.skeleton, t.positions, cartoon);
      EXPECT_TRUE(bones.relative.allFinite());
      EXPECT_GT(bones.maxRelative(), 1e-4);  // filtering positions does change bone lengths
    }
  }
}

TEST(RealTakes, HandFootAndRootOfTheWalkAreExaggerated) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const Loaded walk = load(dir, "asf-amc/02/02_01.amc");
  const Sigma sigma{0.1, SigmaUnit::Seconds};
  const Trajectories response = logResponse(walk.positions, sigma, walk.fps);
  const Trajectories cartoon = cartoonFilter(walk.positions, sigma, 0.01, walk.fps);
  for (const char* name : {"lwrist", "rfoot", "root"}) {
    const int j = walk.joint(name);
    // Away from the ends the filter adds −A·response exactly, so motion is pushed past its turns.
    const int mid = walk.positions.frameCount() / 2;
    EXPECT_LT((cartoon.position(j, mid) -
               (walk.positions.position(j, mid) - 0.01 * response.position(j, mid)))
                  .norm(),
              1e-9);
    // The foot and hand swing: their acceleration response is far from zero.
    const double peak = responseMagnitude(response).col(j).maxCoeff();
    EXPECT_GT(peak, 1.0) << name;  // CMU units per s²
  }
}

TEST(RealTakes, DirectAndFftAgreeOnARealTake) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const Loaded punch = load(dir, "asf-amc/02/02_05.amc");
  const Kernel k = logKernel({0.5, SigmaUnit::Seconds}, punch.fps);  // 60 frames: FFT by default
  const Trajectories fft = convolve(punch.positions, k, Boundary::Reflect);
  const Trajectories direct =
      convolve(punch.positions, k, Boundary::Reflect, ConvolutionMethod::Direct);
  EXPECT_LT((fft.data() - direct.data()).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace trajex::core
