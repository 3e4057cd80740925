#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <thread>

#include "convolution_checks.h"
#include "trajex/core/convolution.h"
#include "trajex/core/endpoint_fit.h"
#include "trajex/core/error.h"
#include "trajex/core/log_kernel.h"
#include "trajex/core/trajectory_filter.h"

namespace trajex::core {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Sigma, ParsesExplicitUnitsOnly) {
  EXPECT_EQ(Sigma::parse("0.5s").unit, SigmaUnit::Seconds);
  EXPECT_EQ(Sigma::parse("6f").unit, SigmaUnit::Frames);
  EXPECT_DOUBLE_EQ(Sigma::parse("6 frames").value, 6);
  EXPECT_DOUBLE_EQ(Sigma::parse("0.25 s").frames(120), 30);
  EXPECT_THROW(Sigma::parse("0.5"), InputError);
  EXPECT_THROW(Sigma::parse("0s"), InputError);
  EXPECT_THROW(Sigma::parse("-1f"), InputError);
  EXPECT_THROW(Sigma::parse("nan s"), InputError);
  EXPECT_THROW(Sigma::parse("2 parsecs"), InputError);
}

TEST(Kernels, SeedKernelInFramesIsThePaperFormulaSampled) {
  for (double s : {0.4, 0.7, 1.0, 3.0}) {
    const Kernel k = seedKernel({s, SigmaUnit::Frames}, 120);
    EXPECT_EQ(k.radius, std::max(1, static_cast<int>(std::ceil(5 * s))));
    for (int m = -k.radius; m <= k.radius; ++m) {
      const double log = (m * m - 2 * s * s) / std::pow(s, 4) * std::exp(-m * m / (2 * s * s));
      EXPECT_NEAR(k.at(m), -log, 1e-14) << s << " " << m;
      EXPECT_EQ(k.at(m), k.at(-m));
    }
  }
  // The gains that make the paper's end-point interpolation work: about 10.2 at 0.4 frames, 2.5
  // at 1.
  EXPECT_NEAR(seedKernel({0.4, SigmaUnit::Frames}, 120).sum(), 10.17, 0.01);
  EXPECT_NEAR(seedKernel({1.0, SigmaUnit::Frames}, 120).sum(), std::sqrt(2 * kPi), 1e-3);
}

TEST(Kernels, SeedKernelInSecondsIsARiemannSumOfTheIntegral) {
  const double fps = 120;
  const double s = 0.05;  // 6 frames
  const Kernel k = seedKernel({s, SigmaUnit::Seconds}, fps);
  EXPECT_EQ(k.radius, 30);
  const double t = 3 / fps;
  EXPECT_NEAR(k.at(3), -(t * t - 2 * s * s) / std::pow(s, 4) * std::exp(-t * t / (2 * s * s)) / fps,
              1e-12);
  // DC gain: the continuous integral of −LoG_σ is √(2π)/σ.
  EXPECT_NEAR(k.sum(), std::sqrt(2 * kPi) / s, 1e-3 * std::sqrt(2 * kPi) / s);
}

TEST(Kernels, LogKernelIsZeroMeanWithUnitSecondDerivative) {
  for (double frames : {0.3, 1.0, 4.0, 60.0}) {
    const double fps = 120;
    const Kernel k = logKernel({frames, SigmaUnit::Frames}, fps);
    double sum = 0, moment = 0, maxTap = 0;
    for (int m = -k.radius; m <= k.radius; ++m) {
      sum += k.at(m);
      moment += std::pow(m / fps, 2) * k.at(m);
      maxTap = std::max(maxTap, std::abs(k.at(m)));
      EXPECT_EQ(k.at(m), k.at(-m));
    }
    EXPECT_NEAR(sum, 0, 1e-12 * maxTap) << frames;
    EXPECT_NEAR(moment, 2, 1e-12) << frames;
  }
  // A wide kernel is the analytic G'' to within the truncation correction.
  const double s = 0.5;
  const Kernel k = logKernel({s, SigmaUnit::Seconds}, 120);
  for (int m : {0, 30, 60, 120}) {
    const double t = m / 120.0;
    const double g2 = (t * t - s * s) / std::pow(s, 4) * std::exp(-t * t / (2 * s * s)) /
                      (std::sqrt(2 * kPi) * s);
    EXPECT_NEAR(k.at(m) * 120, g2, 5e-4 * std::abs(g2) + 1e-4) << m;
  }
}

std::vector<double> ramp(int n, double a, double b) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = a + b * i;
  return x;
}

TEST(Convolution, FftFilteringOnSeveralThreadsAtOnceMatchesOneThread) {
  // Batches filter several takes at once; FFTW's planner must not be entered concurrently.
  std::mt19937 random(3);
  std::normal_distribution<double> noise;
  Trajectories p(5, 3000);
  for (auto& v : p.data().reshaped()) v = noise(random);
  const Kernel kernel = logKernel({60, SigmaUnit::Frames}, 120);
  ASSERT_GT(kernel.radius, 8);  // the FFT path
  const Trajectories reference = convolve(p, kernel, Boundary::Reflect);
  std::vector<std::thread> threads;
  std::atomic<int> mismatches{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 10; ++i) {
        // Different lengths make new transform sizes, so plans are made and freed concurrently.
        Trajectories q(5, 3000 - 37 * (t * 10 + i));
        q.data() = p.data().topRows(q.frameCount());
        const Trajectories r =
            convolve(q, logKernel({60.0 + t, SigmaUnit::Frames}, 120), Boundary::Reflect);
        if (t == 0 && i == 0 && !(r.data() - reference.data().topRows(q.frameCount())).isZero(1e-9))
          ++mismatches;
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(mismatches, 0);
}

TEST(Convolution, ConstantsAndLinesPassTheCartoonKernel) {
  const Kernel k = logKernel({0.1, SigmaUnit::Seconds}, 120);
  for (Boundary b : {Boundary::Hold, Boundary::Mirror, Boundary::Linear, Boundary::Reflect}) {
    const std::vector<double> c(300, 7.5);
    std::vector<double> y(300);
    convolve(c, k, b, y);
    for (double v : y) EXPECT_NEAR(v, 0, 1e-9) << core::choiceName(b);
    // A line: every sample for reflect and linear; away from the ends for hold and mirror.
    const std::vector<double> line = ramp(300, -2, 0.3);
    convolve(line, k, b, y);
    const bool exactAtEnds = b == Boundary::Reflect || b == Boundary::Linear;
    for (int i = 0; i < 300; ++i)
      if (exactAtEnds || (i > k.radius && i < 300 - k.radius)) {
        EXPECT_NEAR(y[i], 0, 1e-8) << core::choiceName(b) << i;
      }
  }
}

TEST(Convolution, BoundaryModesOnARamp) {
  const Kernel box{{1.0 / 3, 1.0 / 3, 1.0 / 3}, 1};  // a tiny averaging kernel shows the padding
  const std::vector<double> x = ramp(5, 0, 1);       // 0 1 2 3 4
  std::vector<double> y(5);
  convolve(x, box, Boundary::Hold, y);
  EXPECT_NEAR(y[0], (0 + 0 + 1) / 3.0, 1e-15);
  EXPECT_NEAR(y[4], (3 + 4 + 4) / 3.0, 1e-15);
  convolve(x, box, Boundary::Mirror, y);
  EXPECT_NEAR(y[0], (1 + 0 + 1) / 3.0, 1e-15);
  convolve(x, box, Boundary::Linear, y);
  EXPECT_NEAR(y[0], 0, 1e-14);
  EXPECT_NEAR(y[4], 4, 1e-14);
  convolve(x, box, Boundary::Reflect, y);
  EXPECT_NEAR(y[0], 0, 1e-15);
  EXPECT_NEAR(y[4], 4, 1e-15);
  EXPECT_EQ(parseChoice<Boundary>("reflect", "--boundary"), Boundary::Reflect);
  EXPECT_THROW(parseChoice<Boundary>("wrap", "--boundary"), InputError);
}

TEST(Convolution, GaussianBumpHasTheAnalyticSecondDerivative) {
  // x = exp(−t²/2s²) = √(2π)·s·G_s, so x ⊗ G''_σ = √(2π)·s·G''_v with v² = s² + σ².
  const double fps = 120, s = 0.2, sigma = 0.1;
  const int n = 481;
  std::vector<double> x(n), y(n);
  auto t = [&](int i) { return (i - n / 2) / fps; };
  for (int i = 0; i < n; ++i) x[i] = std::exp(-t(i) * t(i) / (2 * s * s));
  convolve(x, logKernel({sigma, SigmaUnit::Seconds}, fps), Boundary::Reflect, y);
  const double v2 = s * s + sigma * sigma;
  for (int i = 120; i < n - 120; i += 7) {
    const double g = s / std::sqrt(v2) * std::exp(-t(i) * t(i) / (2 * v2));
    const double expected = g * (t(i) * t(i) - v2) / (v2 * v2);
    EXPECT_NEAR(y[i], expected, 1e-3 * 20.0) << t(i);  // 0.1 % of the peak |x"| = 1/v² = 20
  }
}

TEST(Convolution, SineIsScaledByTheLogResponse) {
  // sin ωt ⊗ G''_σ = −ω² e^{−ω²σ²/2} sin ωt, so the cartoon filter multiplies by 1 + A ω²
  // e^{−ω²σ²/2}.
  const double fps = 120, sigma = 0.08, w = 2 * kPi * 1.5;
  const int n = 1200;
  Trajectories x(1, n);
  for (int i = 0; i < n; ++i) x.setPosition(0, i, Eigen::Vector3d(std::sin(w * i / fps), 0, 0));
  const double amount = 0.004;
  const Trajectories out = cartoonFilter(x, {sigma, SigmaUnit::Seconds}, amount, fps);
  const double gain = 1 + amount * w * w * std::exp(-w * w * sigma * sigma / 2);
  for (int i = 100; i < n - 100; i += 11)
    EXPECT_NEAR(out.position(0, i).x(), gain * std::sin(w * i / fps), 2e-3);
}

TEST(Convolution, DirectAndFftAgree) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 1);
  for (int n : {1, 7, 250, 1001}) {
    const Trajectories x = test::randomWalks(n, rng, noise);
    for (double sigma : {0.7, 5.0, 40.0})
      for (Boundary b : {Boundary::Hold, Boundary::Mirror, Boundary::Linear, Boundary::Reflect})
        for (const Kernel& k : {seedKernel({sigma, SigmaUnit::Frames}, 120),
                                logKernel({sigma, SigmaUnit::Frames}, 120)})
          test::expectFftMatchesDirect(x, k, b,
                                       "n=" + std::to_string(n) +
                                           " sigma=" + std::to_string(sigma) + " " +
                                           std::string(core::choiceName(b)));
  }
}

// Wide kernels are convolved on real (one-channel) blocks, long takes in several blocks: σ = 150
// frames over 20,000 frames takes two real blocks of 16,384 per channel, 1001 frames one of 4,096.
TEST(Convolution, WideKernelsOnRealBlocksAgreeWithDirect) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 1);
  for (int n : {1001, 20000}) {
    const Trajectories x = test::randomWalks(n, rng, noise);
    const Kernel k = logKernel({150.0, SigmaUnit::Frames}, 120);
    for (Boundary b : {Boundary::Hold, Boundary::Reflect})
      test::expectFftMatchesDirect(
          x, k, b, "n=" + std::to_string(n) + " " + std::string(core::choiceName(b)));
  }
}

Trajectories randomTake(int joints, int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> step(0, 0.3);
  Trajectories t(joints, frames);
  for (int c = 0; c < 3 * joints; ++c) {
    double v = 10 * step(rng), velocity = step(rng);
    for (int f = 0; f < frames; ++f) {
      velocity = 0.95 * velocity + step(rng);
      t.data()(f, c) = (v += velocity);
    }
  }
  return t;
}

TEST(SeedFilter, StartsWhereTheJointStarts) {
  const Trajectories t = randomTake(4, 200, 1);
  const Trajectories s = seedFilter(t, {0.6, SigmaUnit::Frames}, 120, Boundary::Hold, 50, 100);
  ASSERT_EQ(s.frameCount(), 100);
  for (int j = 0; j < 4; ++j) EXPECT_LT((s.position(j, 0) - t.position(j, 50)).norm(), 1e-12);
}

// Random targets over random takes, with the paper's two widths or with widths chosen per
// target; methods[] counts how each was reached.
void reachRandomTargets(const FitOptions& given, int (&methods)[4]) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> factor(-1.0, 25.0);
  std::normal_distribution<double> jitter(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const Trajectories t = randomTake(3, 90, 100 + trial);
    const FrameRange range{10, 80};
    const Eigen::Vector3d start = t.position(1, range.first);
    const Eigen::Vector3d chord = t.position(1, range.last) - start;
    // Targets along the chord at random gains, pushed off the line by up to 30 % of the chord.
    const Eigen::Vector3d target =
        start + factor(rng) * chord +
        0.3 * chord.norm() * Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
    const EndPointTarget goal{1, target};
    const FitResult r = fitEndPoints(t, 120, range, std::span(&goal, 1), given);
    const JointFit& fit = r.segments[0].joints[0];
    ++methods[static_cast<int>(fit.method)];
    const double tol = 1e-9 * std::max(1.0, target.norm());
    EXPECT_LT((r.positions.position(1, range.first) - start).norm(), tol) << trial;
    EXPECT_LT((r.positions.position(1, range.last) - target).norm(), tol)
        << trial << " " << fitMethodName(fit.method);
    EXPECT_LT(fit.endError, tol);
    // Frames before the range are untouched; after it they return to the input by the take's
    // last frame (the blend is cut to the frames there are) or, asked to, carry the end shift.
    EXPECT_EQ(r.positions.position(1, 5), t.position(1, 5));
    EXPECT_LT((r.positions.position(1, 89) - t.position(1, 89)).norm(), tol);
    FitOptions carry = given;
    carry.after = AfterEdit::Carry;
    const FitResult c = fitEndPoints(t, 120, range, std::span(&goal, 1), carry);
    const Eigen::Vector3d shift = c.positions.position(1, range.last) - t.position(1, range.last);
    EXPECT_LT((c.positions.position(1, 85) - t.position(1, 85) - shift).norm(), tol);
    if (fit.method == FitMethod::Interpolate) {
      EXPECT_GE(fit.weight, 0);
      EXPECT_LE(fit.weight, 1);
      EXPECT_DOUBLE_EQ(fit.scale, 1);
    }
    // Chosen widths bracket every target up to 10 chords away: no extrapolation.
    if (!given.sigmaRange && fit.goalGain >= 0.25 && fit.goalGain <= 10) {
      EXPECT_EQ(fit.method, FitMethod::Interpolate) << trial << " K " << fit.goalGain;
    }
  }
}

TEST(EndPointFit, RandomTargetsAreReachedExactly) {
  FitOptions paper;
  paper.sigmaRange = SigmaRange{};
  int methods[4] = {0, 0, 0, 0};
  reachRandomTargets(paper, methods);
  // With the paper's fixed widths the random factors need all three methods.
  EXPECT_GT(methods[0], 0);
  EXPECT_GT(methods[1], 0);
  EXPECT_GT(methods[2], 0);
  int chosen[4] = {0, 0, 0, 0};
  reachRandomTargets(FitOptions{}, chosen);
  EXPECT_EQ(chosen[1], 0);  // never extrapolated
  EXPECT_GT(chosen[0], 180);
}

TEST(EndPointFit, ShapeChangesOnlyByBlendAndRotation) {
  const Trajectories t = randomTake(2, 120, 9);
  const FrameRange range{0, 119};
  const Eigen::Vector3d start = t.position(0, 0);
  const Eigen::Vector3d target = start + 4.0 * (t.position(0, 119) - start);
  const EndPointTarget goal{0, target};
  FitOptions options;
  options.sigmaRange = SigmaRange{};
  const FitResult r = fitEndPoints(t, 120, range, std::span(&goal, 1), options);
  const JointFit& fit = r.segments[0].joints[0];
  ASSERT_EQ(fit.method, FitMethod::Interpolate);
  const Trajectories s1 = seedFilter(t, options.sigmaRange->first, 120, options.boundary);
  const Trajectories s2 = seedFilter(t, options.sigmaRange->second, 120, options.boundary);
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(degToRad(fit.rotationDeg), fit.rotationAxis).toRotationMatrix();
  for (int f = 0; f < 120; f += 13) {
    const Eigen::Vector3d blend =
        (1 - fit.weight) * (s1.position(0, f) - start) + fit.weight * (s2.position(0, f) - start);
    EXPECT_LT((r.positions.position(0, f) - (start + rot * blend)).norm(), 1e-9);
  }
  // The untargeted joint keeps its trajectory: the IK lets the body follow.
  EXPECT_EQ(r.positions.joint(1), t.joint(1));
}

TEST(EndPointFit, ItsOwnEndPointGivesTheInputBack) {
  const Trajectories t = randomTake(2, 120, 9);
  const std::vector<FrameRange> ranges{{10, 100}};
  const std::vector<int> joints{0, 1};
  const FitResult r = stretch(t, 120, ranges, joints, 1.0);
  EXPECT_LT((r.positions.data() - t.data()).cwiseAbs().maxCoeff(), 1e-9);
  for (const JointFit& j : r.segments[0].joints) EXPECT_EQ(j.method, FitMethod::Unchanged);
  // Close to 1 it is close to the input: the family is continuous through K = 1.
  const FitResult near = stretch(t, 120, ranges, joints, 1.001);
  const double chord = (t.position(0, 100) - t.position(0, 10)).norm();
  EXPECT_LT((near.positions.joint(0) - t.joint(0)).rowwise().norm().maxCoeff(), 0.01 * chord);
}

TEST(EndPointFit, StretchChainsSegments) {
  const Trajectories t = randomTake(2, 200, 5);
  const std::vector<FrameRange> ranges{{0, 80}, {100, 190}};
  const std::vector<int> joints{0};
  FitOptions carry;
  carry.after = AfterEdit::Carry;
  const FitResult r = stretch(t, 120, ranges, joints, 3.0, carry);
  ASSERT_EQ(r.segments.size(), 2u);
  // The second segment starts where the first left the joint (shifted), and stretches its chord.
  const Eigen::Vector3d shift = r.positions.position(0, 80) - t.position(0, 80);
  EXPECT_LT((r.positions.position(0, 100) - t.position(0, 100) - shift).norm(), 1e-9);
  const Eigen::Vector3d chord2 = t.position(0, 190) - t.position(0, 100);
  EXPECT_LT((r.positions.position(0, 190) - r.positions.position(0, 100) - 3.0 * chord2).norm(),
            1e-9);
  EXPECT_THROW(stretch(t, 120, std::vector<FrameRange>{{0, 50}, {40, 90}}, joints, 2.0),
               InputError);
}

TEST(EndPointFit, RejectsDegenerateInput) {
  const Trajectories t = randomTake(2, 50, 2);
  const EndPointTarget atStart{0, t.position(0, 10)};
  EXPECT_THROW(fitEndPoints(t, 120, {10, 40}, std::span(&atStart, 1)), InputError);
  const EndPointTarget ok{0, t.position(0, 40) * 2};
  EXPECT_THROW(fitEndPoints(t, 120, {10, 10}, std::span(&ok, 1)), InputError);
  EXPECT_THROW(fitEndPoints(t, 120, {10, 60}, std::span(&ok, 1)), InputError);
  const std::vector<EndPointTarget> twice{ok, ok};
  EXPECT_THROW(fitEndPoints(t, 120, {10, 40}, twice), InputError);
}

TEST(BoneLengths, UnfilteredTrajectoriesHaveNoChange) {
  Joint a;
  a.name = "a";
  Joint b;
  b.name = "b";
  b.parent = 0;
  b.offset = {0, 1, 0};
  b.endSite = Eigen::Vector3d(0, 1, 0);
  const Skeleton s({a, b}, {}, AngleUnit::Degrees);
  Trajectories t(2, 10);
  for (int f = 0; f < 10; ++f) {
    t.setPosition(0, f, Eigen::Vector3d(f, 0, 0));
    t.setPosition(1, f, Eigen::Vector3d(f, 1, 0));
  }
  BoneLengthSignals signals = boneLengths(s, t, t);
  ASSERT_EQ(signals.bones, std::vector<int>{1});
  EXPECT_EQ(signals.maxRelative(), 0);
  Trajectories stretched = t;
  stretched.setPosition(1, 4, Eigen::Vector3d(4, 1.5, 0));
  signals = boneLengths(s, t, stretched);
  EXPECT_NEAR(signals.relative(4, 0), 0.5, 1e-15);
  EXPECT_NEAR(signals.length(4, 0), 1.5, 1e-15);
}

}  // namespace
}  // namespace trajex::core
