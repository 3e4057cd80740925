// Surface exaggeration: the trajectory filters on a body's skinned vertex trajectories, the
// volume each frame encloses (and its correction), and the check for flipped triangles.

#include "trajex/ops/surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "test_data.h"
#include "trajex/body/body_builder.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/surface_filter.h"
#include "trajex/ops/load.h"

namespace trajex {
namespace {

struct Walk {
  core::io::Take take = core::io::readTake(test::projectDataDir() + "/demo/walk.bvh");
  core::Trajectories positions = core::jointPositions(take.skeleton, take.motion);
  core::BodyMesh body = body::buildBody(take.skeleton);
};

const Walk& walk() {
  static const Walk w;
  return w;
}

core::SurfaceFilterOptions cartoon(double amountOverSigmaSquared, double fps) {
  core::SurfaceFilterOptions o;
  o.mode = core::FilterMode::Cartoon;
  o.params.sigma = core::Sigma{0.1, core::SigmaUnit::Seconds};
  o.params.fps = fps;
  o.params.amount = amountOverSigmaSquared * 0.01;
  return o;
}

double largestDifference(const core::SurfaceSequence& a, const core::SurfaceSequence& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.positions.size(); ++i)
    worst = std::max(worst, static_cast<double>((a.positions[i] - b.positions[i]).norm()));
  return worst;
}

TEST(SurfaceVolume, AUnitCubeEnclosesOne) {
  const std::vector<Eigen::Vector3f> v = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                          {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  // Counter-clockwise seen from outside.
  const std::vector<std::array<int, 3>> t = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7},
                                             {0, 1, 5}, {0, 5, 4}, {2, 3, 7}, {2, 7, 6},
                                             {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};
  EXPECT_NEAR(core::enclosedVolume(t, v), 1, 1e-12);
  std::vector<Eigen::Vector3f> moved = v;
  for (auto& p : moved) p = 2 * p + Eigen::Vector3f(1000, -50, 3);
  EXPECT_NEAR(core::enclosedVolume(t, moved), 8, 1e-6) << "far from the origin too";
}

TEST(SurfaceFilter, WithoutAnAmountTheSurfaceIsTheSkinnedOne) {
  const Walk& w = walk();
  const core::SurfaceSequence skinned = core::skinSequence(w.body, w.positions);
  core::SurfaceFilterReport report;
  const core::SurfaceSequence out =
      core::filterSurface(w.body, skinned, cartoon(0, w.take.motion.fps()), &report);
  EXPECT_LT(largestDifference(out, skinned), 1e-4);
  EXPECT_LT(report.maxFilteredVolumeChange(), 1e-6);
  EXPECT_EQ(report.flippedTriangleFrames(), 0);
  // The skinned surface is the body: its first frame encloses about the rest mesh's volume.
  const double rest = core::enclosedVolume(w.body.triangles, w.body.vertices);
  EXPECT_NEAR(report.skinnedVolume[0] / rest, 1, 0.05);
}

// Linear-blend skinning is linear in the joints' matrices, and the cartoon filter is linear in
// time: filtering every vertex trajectory must give the linear skin of the filtered matrices.
// A vertex filtered with another's trajectory, frames out of order or a chunk misplaced would
// be off by centimetres.
TEST(SurfaceFilter, LinearSkinningOfFilteredMatricesIsTheFilteredSurface) {
  const Walk& w = walk();
  const core::SurfaceFilterOptions options = cartoon(1, w.take.motion.fps());
  const core::SurfaceSequence out = core::filterSurface(
      w.body, core::skinSequence(w.body, w.positions, core::Skinning::Linear), options);
  const int joints = static_cast<int>(w.body.parents.size());
  const int frames = w.positions.frameCount();
  // Each joint's 3 × 4 matrix as four "trajectories": the rotation's columns and translation.
  core::Trajectories matrices(4 * joints, frames);
  for (int f = 0; f < frames; ++f) {
    const auto poses = core::posesFromPositions(w.body, w.positions, f);
    for (int j = 0; j < joints; ++j) {
      const Eigen::Matrix3d r = poses[j].rotation.toRotationMatrix().cast<double>();
      for (int c = 0; c < 3; ++c) matrices.setPosition(4 * j + c, f, r.col(c));
      matrices.setPosition(4 * j + 3, f, poses[j].translation.cast<double>());
    }
  }
  const core::Trajectories filtered =
      core::filterTrajectories(matrices, options.mode, options.params);
  double worst = 0;
  for (int f = 0; f < frames; f += 7)
    for (int v = 0; v < w.body.vertexCount(); ++v) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      const Eigen::Vector3d rest = w.body.vertices[v].cast<double>();
      for (int k = 0; k < 4 && w.body.weights[v][k] > 0; ++k) {
        const int j = w.body.joints[v][k];
        Eigen::Matrix3d r;
        for (int c = 0; c < 3; ++c) r.col(c) = filtered.position(4 * j + c, f);
        p += w.body.weights[v][k] * (r * rest + filtered.position(4 * j + 3, f));
      }
      worst = std::max(worst, (p - out.frame(f)[v].cast<double>()).norm());
    }
  const double stature = w.take.skeleton.restHeight();
  EXPECT_LT(worst, 1e-4 * stature) << "stature " << stature;
  // And the filter did something: the surface moved by more than that bound.
  const core::SurfaceSequence skinned =
      core::skinSequence(w.body, w.positions, core::Skinning::Linear);
  EXPECT_GT(largestDifference(out, skinned), 1e-2 * stature);
}

TEST(SurfaceFilter, KeepingTheVolumeRestoresEveryFrame) {
  const Walk& w = walk();
  const core::SurfaceSequence skinned = core::skinSequence(w.body, w.positions);
  core::SurfaceFilterOptions options = cartoon(4, w.take.motion.fps());
  core::SurfaceFilterReport free, kept;
  const core::SurfaceSequence changed = core::filterSurface(w.body, skinned, options, &free);
  options.keepVolume = true;
  const core::SurfaceSequence restored = core::filterSurface(w.body, skinned, options, &kept);
  std::printf("volume change: %.3f %% filtered, %.2e %% kept\n",
              100 * free.maxFilteredVolumeChange(), 100 * kept.maxVolumeChange());
  EXPECT_GT(free.maxFilteredVolumeChange(), 1e-3);
  EXPECT_NEAR(kept.maxFilteredVolumeChange(), free.maxFilteredVolumeChange(), 1e-9);
  // To the precision of float vertices (the walk is in centimetres, metres from the origin).
  EXPECT_LT(kept.maxVolumeChange(), 2e-5);
  for (int f = 0; f < skinned.frameCount; ++f) {
    EXPECT_NEAR(core::enclosedVolume(w.body.triangles, restored.frame(f)) / kept.skinnedVolume[f],
                1, 2e-5);
    // One offset along the normals, small beside the body: under a centimetre.
    EXPECT_LT(std::abs(kept.offset[f]) * w.take.skeleton.lengthUnit().metresPerUnit, 0.01);
  }
  // The correction moves every vertex by about the offset, no more.
  double largestOffset = 0;
  for (const double d : kept.offset) largestOffset = std::max(largestOffset, std::abs(d));
  EXPECT_LT(largestDifference(restored, changed), 1.01 * largestOffset + 1e-4);
}

TEST(SurfaceFilter, TrianglesTurnedInsideOutOrCollapsedAreCounted) {
  const Walk& w = walk();
  const std::span<const Eigen::Vector3f> rest(w.body.vertices);
  // A vertex pushed through the body: the triangles around it turn over, no others.
  int around = 0;
  for (const auto& t : w.body.triangles) around += (t[0] == 0 || t[1] == 0 || t[2] == 0) ? 1 : 0;
  std::vector<Eigen::Vector3f> pushed(rest.begin(), rest.end());
  pushed[0] -= 0.3f * static_cast<float>(w.take.skeleton.restHeight()) * w.body.normals[0];
  const int turned = core::flippedTriangles(w.body.triangles, rest, pushed);
  EXPECT_GE(turned, around / 2);
  EXPECT_LE(turned, around);
  // Collapsed onto a line: no triangle has a facing left.
  std::vector<Eigen::Vector3f> line(rest.begin(), rest.end());
  for (Eigen::Vector3f& p : line) p.x() = p.z() = 0;
  EXPECT_EQ(core::flippedTriangles(w.body.triangles, rest, line), w.body.triangleCount());
  std::vector<Eigen::Vector3f> moved(rest.begin(), rest.end());
  for (Eigen::Vector3f& p : moved) p = 1.3f * p + Eigen::Vector3f(4, 5, 6);
  EXPECT_EQ(core::flippedTriangles(w.body.triangles, rest, moved), 0);
}

// An exaggeration far beyond any a user would choose (the cartoon filter's largest amount,
// 100 σ²) folds the surface over; the report must say so. At the default amount only a few
// of the smallest triangles in the creases (armpit, groin: a hundredth of a typical one's
// area) turn over on some frames: 4 of 6,000 on the bundled walk.
TEST(SurfaceFilter, AnExtremeExaggerationFlipsTrianglesAndTheReportSaysSo) {
  const Walk& w = walk();
  const core::SurfaceSequence skinned = core::skinSequence(w.body, w.positions);
  core::SurfaceFilterReport mild, extreme;
  core::filterSurface(w.body, skinned, cartoon(1, w.take.motion.fps()), &mild);
  core::filterSurface(w.body, skinned, cartoon(100, w.take.motion.fps()), &extreme);
  std::printf("flipped triangle-frames: %lld at A = sigma^2, %lld at 100 sigma^2\n",
              mild.flippedTriangleFrames(), extreme.flippedTriangleFrames());
  int mildWorst = 0;
  for (const int n : mild.flipped) mildWorst = std::max(mildWorst, n);
  EXPECT_LE(mildWorst, 6);
  EXPECT_GT(extreme.flippedTriangleFrames(),
            1000 * std::max<long long>(1, mild.flippedTriangleFrames()) / 10);
  EXPECT_GT(extreme.framesWithFlips(), 0);
}

}  // namespace
}  // namespace trajex
