#include "trajex/core/ik.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "trajex/core/error.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/limits.h"
#include "tree_block_cholesky.h"

namespace trajex::core {
namespace {

// A small branching BVH-style skeleton: root (translated) with a 3-bone chain and a 2-bone
// branch, every joint with three rotation channels.
Skeleton branching() {
  std::vector<Joint> joints;
  auto add = [&](const char* name, int parent, Eigen::Vector3d offset, bool root = false) {
    Joint j;
    j.name = name;
    j.parent = parent;
    j.offset = offset;
    if (root) j.channels = {Channel::Xposition, Channel::Yposition, Channel::Zposition};
    j.channels.insert(j.channels.end(),
                      {Channel::Zrotation, Channel::Yrotation, Channel::Xrotation});
    joints.push_back(j);
  };
  add("root", -1, {0, 0, 0}, true);
  add("spine", 0, {0, 2, 0});
  add("neck", 1, {0, 2, 0.2});
  add("head", 2, {0.1, 1, 0});
  add("hip", 0, {1, -0.5, 0});
  add("knee", 4, {0, -3, 0.3});
  add("ankle", 5, {0, -3, -0.2});
  joints.back().endSite = Eigen::Vector3d(0, 0, 1);
  joints[3].endSite = Eigen::Vector3d(0, 1, 0);
  return Skeleton(joints, {}, AngleUnit::Degrees);
}

std::vector<Eigen::Quaterniond> randomRotations(int n, std::mt19937& rng, double spread) {
  std::normal_distribution<double> d(0, spread);
  std::vector<Eigen::Quaterniond> q(n);
  for (auto& r : q)
    r = Eigen::Quaterniond(Eigen::AngleAxisd(std::abs(d(rng)) + 1e-3,
                                             Eigen::Vector3d(d(rng), d(rng), d(rng)).normalized()));
  return q;
}

std::vector<Eigen::Vector3d> restTranslations(const Skeleton& s) {
  std::vector<Eigen::Vector3d> t(s.jointCount());
  for (int j = 0; j < s.jointCount(); ++j) t[j] = s.joint(j).offset;
  t[0] = Eigen::Vector3d(0.5, 4, -1);
  return t;
}

TEST(Ik, AnalyticJacobianMatchesFiniteDifferences) {
  const Skeleton s = branching();
  std::mt19937 rng(11);
  const auto local = randomRotations(s.jointCount(), rng, 0.6);
  const auto translation = restTranslations(s);
  const Eigen::MatrixXd j = ik_detail::positionJacobian(s, local, translation);
  const int unknowns = ik_detail::unknownCount(s);
  ASSERT_EQ(unknowns, 3 * 5 + 3);  // head and ankle are leaves: their rotation moves no joint
  ASSERT_EQ(j.cols(), unknowns);
  const auto base = ik_detail::positions(s, local, translation);
  const double h = 1e-6;
  for (int u = 0; u < unknowns; ++u) {
    for (double sign : {1.0, -1.0}) {
      Eigen::VectorXd step = Eigen::VectorXd::Zero(unknowns);
      step[u] = sign * h;
      auto l = local;
      auto t = translation;
      ik_detail::applyUpdate(s, l, t, step);
      const auto moved = ik_detail::positions(s, l, t);
      for (int k = 0; k < s.jointCount(); ++k) {
        const Eigen::Vector3d fd = (moved[k] - base[k]) / (sign * h);
        EXPECT_LT((fd - j.block<3, 1>(3 * k, u)).norm(), 1e-5) << "joint " << k << " unknown " << u;
      }
    }
  }
}

TEST(Ik, NormalEquationsAreJacobianProducts) {
  const Skeleton s = branching();
  std::mt19937 rng(5);
  const auto local = randomRotations(s.jointCount(), rng, 0.5);
  const auto translation = restTranslations(s);
  const auto p = ik_detail::positions(s, local, translation);
  std::vector<Eigen::Vector3d> targets = p;
  std::vector<double> weights(s.jointCount());
  std::normal_distribution<double> d(0, 0.3);
  Eigen::VectorXd r(3 * s.jointCount());
  Eigen::VectorXd w(3 * s.jointCount());
  for (int k = 0; k < s.jointCount(); ++k) {
    targets[k] += Eigen::Vector3d(d(rng), d(rng), d(rng));
    weights[k] = 0.5 + k;
    r.segment<3>(3 * k) = p[k] - targets[k];
    w.segment<3>(3 * k).setConstant(weights[k]);
  }
  Eigen::MatrixXd h;
  Eigen::VectorXd g;
  ik_detail::normalEquations(s, local, translation, targets, weights, h, g);
  const Eigen::MatrixXd j = ik_detail::positionJacobian(s, local, translation);
  EXPECT_LT((h - j.transpose() * w.asDiagonal() * j).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((g - j.transpose() * w.asDiagonal() * r).cwiseAbs().maxCoeff(), 1e-10);

  // The matrix-free solver's product, gradient and diagonal blocks are the same numbers.
  Eigen::MatrixXd hFree, blocks;
  Eigen::VectorXd gFree;
  ik_detail::matrixFreeNormalEquations(s, local, translation, targets, weights, hFree, gFree,
                                       blocks);
  EXPECT_LT((hFree - h).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((gFree - g).cwiseAbs().maxCoeff(), 1e-10);
  for (int b = 0; b < h.rows(); b += 3)
    EXPECT_LT((blocks.block<3, 3>(b, b) - h.block<3, 3>(b, b)).cwiseAbs().maxCoeff(), 1e-10)
        << "block " << b / 3;
}

// A take of `frames` frames whose pose wanders smoothly from a random start.
Motion wanderingTake(const Skeleton& s, int frames, unsigned seed) {
  std::mt19937 rng(seed);
  const int n = s.jointCount();
  std::vector<Eigen::Quaterniond> rotations(static_cast<std::size_t>(n) * frames);
  std::vector<Eigen::Vector3d> translations(rotations.size());
  const auto a = randomRotations(n, rng, 0.4);
  const auto b = randomRotations(n, rng, 0.4);
  for (int j = 0; j < n; ++j)
    for (int f = 0; f < frames; ++f) {
      const double t = static_cast<double>(f) / std::max(1, frames - 1);
      rotations[static_cast<std::size_t>(j) * frames + f] = a[j].slerp(t, b[j]);
      translations[static_cast<std::size_t>(j) * frames + f] =
          j == 0 ? Eigen::Vector3d(t * 3, 4 + std::sin(6 * t), 0) : s.joint(j).offset;
    }
  return Motion::fromPose(s, 1.0 / 60, rotations, translations);
}

TEST(Ik, IdentityTargetsReturnTheTake) {
  const Skeleton s = branching();
  const Motion m = wanderingTake(s, 50, 3);
  const Trajectories p = jointPositions(s, m);
  const IkResult r = solveIk(s, m, p);
  EXPECT_LT((r.positions.data() - p.data()).cwiseAbs().maxCoeff(), 1e-9);
  for (int j = 0; j < s.jointCount(); ++j)
    for (int f = 0; f < 50; ++f)
      EXPECT_LT(r.motion.localRotation(j, f).angularDistance(m.localRotation(j, f)), 1e-6);
  EXPECT_LE(r.report.boneLengthError, 1e-12);
}

TEST(Ik, ReachesReachableTargets) {
  const Skeleton s = branching();
  const Motion start = wanderingTake(s, 40, 8);
  const Motion goal = wanderingTake(s, 40, 9);  // another pose sequence on the same skeleton
  const Trajectories targets = jointPositions(s, goal);
  IkOptions options;
  options.maxIterations = 50;
  const IkResult r = solveIk(s, start, targets, options);
  for (int j = 0; j < s.jointCount(); ++j) EXPECT_LT(r.report.trackingMax[j], 1e-6) << s.name(j);
  EXPECT_LE(r.report.boneLengthError, 1e-12);
}

TEST(Ik, BonesStayRigidWhenTargetsStretchThem) {
  const Skeleton s = branching();
  const Motion m = wanderingTake(s, 60, 4);
  Trajectories targets = jointPositions(s, m);
  targets.data() *= 1.1;  // every bone 10 % too long
  const IkResult r = solveIk(s, m, targets);
  EXPECT_LE(r.report.boneLengthError, 1e-9);
  for (int f = 1; f < 60; ++f)
    for (int j = 0; j < s.jointCount(); ++j) {
      // Continuous: no frame-to-frame pop larger than the motion itself makes.
      const double step =
          r.motion.localRotation(j, f).angularDistance(r.motion.localRotation(j, f - 1));
      const double original = m.localRotation(j, f).angularDistance(m.localRotation(j, f - 1));
      EXPECT_LT(step, original + 0.05) << s.name(j) << " frame " << f;
    }
}

TEST(Ik, ThreadCountDoesNotChangeTheResult) {
  const Skeleton s = branching();
  const Motion m = wanderingTake(s, 1000, 6);
  Trajectories targets = jointPositions(s, m);
  targets.data() *= 1.1;
  IkOptions one;
  one.threads = 1;
  IkOptions two;
  two.threads = 2;
  const IkResult a = solveIk(s, m, targets, one);
  const IkResult b = solveIk(s, m, targets, two);
  EXPECT_EQ(a.motion.channels(), b.motion.channels());
}

// Every joint of the branching skeleton solved both ways: the matrix-free solver must find the
// same poses as the normal equations. Run to convergence, both land on one solution (their
// steps agree to the conjugate gradients' stopping tolerance). With the usual settled stop
// each frame ends where its steps turn joints by under settledStep, as the dense solve does
// (IkRealData.SettledSolveIsAsCloseToConvergedAsFixedIterations): the iterative one must end
// as close to the converged poses, and as close to the targets.
TEST(Ik, IterativeSolverMatchesTheDenseOne) {
  const Skeleton s = branching();
  const Motion m = wanderingTake(s, 120, 5);
  Trajectories targets = jointPositions(s, m);
  targets.data() *= 1.1;  // unreachable, so the pose pull and the damping both matter
  IkOptions dense;
  dense.linearSolver = IkLinearSolver::Dense;
  IkOptions iterative;
  iterative.linearSolver = IkLinearSolver::Iterative;
  auto converging = [](IkOptions o) {
    o.settledStep = 0;
    o.maxIterations = 40;
    return o;
  };
  const IkResult a = solveIk(s, m, targets, dense);
  const IkResult b = solveIk(s, m, targets, iterative);
  const IkResult convergedA = solveIk(s, m, targets, converging(dense));
  const IkResult convergedB = solveIk(s, m, targets, converging(iterative));
  auto gap = [](const IkResult& x, const IkResult& y) {
    return (x.positions.data() - y.positions.data()).cwiseAbs().maxCoeff();
  };
  // The skeleton is about 8 units tall.
  EXPECT_LT(gap(convergedA, convergedB), 1e-6);
  EXPECT_LT(gap(b, convergedA), 1.5 * gap(a, convergedA) + 1e-4);
  EXPECT_LT(gap(a, convergedA), 0.02);
  EXPECT_LE(b.report.boneLengthError, 1e-9);
  for (int j = 0; j < s.jointCount(); ++j) {
    EXPECT_NEAR(convergedA.report.trackingRms[j], convergedB.report.trackingRms[j], 1e-8)
        << s.name(j);
    EXPECT_NEAR(a.report.trackingRms[j], b.report.trackingRms[j], 1e-3) << s.name(j);
  }
}

// A straight chain of `depth` joints along +y, each with three rotation channels, the root
// translated.
Skeleton chain(int depth) {
  std::vector<Joint> joints;
  for (int i = 0; i < depth; ++i) {
    Joint j;
    j.name = "j";
    j.name += std::to_string(i);
    j.parent = i - 1;
    j.offset = i == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0, 1, 0);
    if (i == 0) j.channels = {Channel::Xposition, Channel::Yposition, Channel::Zposition};
    j.channels.insert(j.channels.end(),
                      {Channel::Zrotation, Channel::Yrotation, Channel::Xrotation});
    joints.push_back(j);
  }
  joints.back().endSite = Eigen::Vector3d(0, 1, 0);
  return Skeleton(joints, {}, AngleUnit::Degrees);
}

// A chain as deep as trajex allows goes through the iterative solver (linear work per frame)
// and still ends rigid and close to its reachable targets: the same chain bent by a smooth
// wave, its targets the wave of the next frames.
TEST(Ik, DeepestChainIsSolvedRigidly) {
  const int depth = kMaxDepth - 1;
  const Skeleton s = chain(depth);
  ASSERT_GT(ik_detail::unknownCount(s), kDenseIkUnknowns);
  const int frames = 12;
  std::vector<Eigen::Quaterniond> rotations(static_cast<std::size_t>(depth) * frames);
  std::vector<Eigen::Vector3d> translations(rotations.size());
  for (int j = 0; j < depth; ++j)
    for (int f = 0; f < frames; ++f) {
      const double bend = 0.02 * std::sin(0.05 * j + 0.3 * f);
      rotations[static_cast<std::size_t>(j) * frames + f] =
          Eigen::Quaterniond(Eigen::AngleAxisd(bend, Eigen::Vector3d::UnitZ()));
      translations[static_cast<std::size_t>(j) * frames + f] = s.joint(j).offset;
    }
  const Motion m = Motion::fromPose(s, 1.0 / 60, rotations, translations);
  const Trajectories p = jointPositions(s, m);
  // Targets: the pose three frames later (reachable), for every frame.
  Trajectories targets = p;
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < depth; ++j)
      targets.setPosition(j, f, p.position(j, std::min(frames - 1, f + 3)));
  const IkResult r = solveIk(s, m, targets);
  EXPECT_LE(r.report.boneLengthError, 1e-9);
  double worst = 0;
  for (double e : r.report.trackingRms) worst = std::max(worst, e);
  // The chain is 511 units long; the targets move its tip by tens of units.
  const double moved = (targets.data() - p.data()).cwiseAbs().maxCoeff();
  EXPECT_GT(moved, 10);
  EXPECT_LT(worst, 0.02 * moved);
}

// The tree Cholesky against Eigen's dense one, on a forest with a chain, a branching and a
// lone node, in an order where some parents come after their children. H = MᵀM + I for a
// random M with the tree's pattern (a block only towards an ancestor) has exactly the pattern
// the factor assumes.
TEST(TreeBlockCholesky, SolvesLikeADenseCholesky) {
  const std::vector<int> parent = {3, -1, 1, 1, 2, 4, 5, 0, -1, 3};
  const int n = static_cast<int>(parent.size());
  TreeBlockCholesky tree(parent);
  std::mt19937 rng(5);
  std::normal_distribution<double> d(0, 1);
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  for (int k = 0; k < n; ++k) {
    m.block<3, 3>(3 * k, 3 * k) = Eigen::Matrix3d::NullaryExpr([&] { return d(rng); });
    for (int a = parent[k]; a >= 0; a = parent[a])
      m.block<3, 3>(3 * k, 3 * a) = Eigen::Matrix3d::NullaryExpr([&] { return d(rng); });
  }
  const Eigen::MatrixXd h = m.transpose() * m + Eigen::MatrixXd::Identity(3 * n, 3 * n);
  std::vector<Eigen::Matrix3d> diagonal(n);
  for (int k = 0; k < n; ++k) {
    ASSERT_EQ(tree.depth(k) > 0, parent[k] >= 0);
    for (int t = 0; t < tree.depth(k); ++t) {
      const int a = tree.ancestor(k, t);
      tree.coupling(k, t) = h.block<3, 3>(3 * k, 3 * a);
    }
    diagonal[k] = h.block<3, 3>(3 * k, 3 * k);
  }
  // Outside the tree's pattern H is zero.
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      bool related = i == j;
      for (int a = parent[i]; a >= 0; a = parent[a]) related |= a == j;
      for (int a = parent[j]; a >= 0; a = parent[a]) related |= a == i;
      if (!related) {
        ASSERT_EQ((h.block<3, 3>(3 * i, 3 * j).norm()), 0.0) << i << " " << j;
      }
    }
  const Eigen::VectorXd damping = Eigen::VectorXd::Constant(3 * n, 0.5);
  ASSERT_TRUE(tree.factor(diagonal, damping));
  const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(3 * n, [&] { return d(rng); });
  Eigen::VectorXd x = b;
  tree.solve(x);
  const Eigen::MatrixXd damped = h + Eigen::MatrixXd(damping.asDiagonal());
  EXPECT_LT((x - damped.llt().solve(b)).norm(), 1e-10 * x.norm());
  // Not positive definite: refused, as Eigen's LLT would.
  diagonal[6](1, 1) = -1e3;
  EXPECT_FALSE(tree.factor(diagonal, damping));
}

TEST(Ik, RejectsMismatchedTargets) {
  const Skeleton s = branching();
  const Motion m = wanderingTake(s, 10, 1);
  EXPECT_THROW(solveIk(s, m, Trajectories(s.jointCount(), 9)), std::logic_error);
  Trajectories bad = jointPositions(s, m);
  bad.data()(3, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(solveIk(s, m, bad), InputError);
}

}  // namespace
}  // namespace trajex::core
