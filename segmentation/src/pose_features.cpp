#include "trajex/segmentation/pose_features.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "trajex/core/convolution.h"
#include "trajex/core/joint_names.h"

namespace trajex::segmentation {

namespace {

// Gaussian smoothing of one series, the ends held: removes the marker jitter that a
// frame-to-frame difference would turn into speed. No wider than the series (a wider kernel sees
// only the held ends), so the work stays bounded at any frame rate.
std::vector<double> smoothed(const std::vector<double>& x, double sigmaFrames) {
  const double sigma = std::min(sigmaFrames, static_cast<double>(x.size()));
  if (sigma < 0.5) return x;
  std::vector<double> y(x.size());
  core::convolve(x, core::gaussianKernel(sigma), core::Boundary::Hold, y);
  return y;
}

// The body's height: standing frames dominate most takes, so a high percentile of head over
// the lower toe is the standing height even when the take also crouches or sits.
double bodyHeight(const core::Trajectories& positions, int head, int leftToe, int rightToe) {
  const int n = positions.frameCount();
  std::vector<double> heights(static_cast<std::size_t>(n));
  for (int f = 0; f < n; ++f)
    heights[f] = positions.position(head, f).y() -
                 std::min(positions.position(leftToe, f).y(), positions.position(rightToe, f).y());
  const auto at = heights.begin() + static_cast<std::ptrdiff_t>(0.9 * (n - 1));
  std::nth_element(heights.begin(), at, heights.end());
  return *at;
}

}  // namespace

std::optional<BodyPose> bodyPose(const core::Skeleton& skeleton,
                                 const core::Trajectories& positions, double fps) {
  const auto pelvis = core::landmarkJoint(skeleton, "pelvis");
  const auto leftHip = core::landmarkJoint(skeleton, "left hip");
  const auto rightHip = core::landmarkJoint(skeleton, "right hip");
  const auto head = core::landmarkJoint(skeleton, "head");
  const auto leftToe = core::landmarkJoint(skeleton, "left toe");
  const auto rightToe = core::landmarkJoint(skeleton, "right toe");
  if (!pelvis || !leftHip || !rightHip || !head || !leftToe || !rightToe) return std::nullopt;
  std::vector<int> joints;
  for (const core::Landmark& l : core::landmarks())
    if (const auto j = core::landmarkJoint(skeleton, l); j && *j != *pelvis) joints.push_back(*j);
  const int n = positions.frameCount();
  BodyPose out;
  out.pelvis = *pelvis;
  if (n == 0) return out;

  out.height = bodyHeight(positions, *head, *leftToe, *rightToe);
  if (!(out.height > 0) || !std::isfinite(out.height)) return std::nullopt;
  const double height = out.height;

  // Facing: the hips' left-to-right direction, unwrapped and smoothed over 0.2 s so a twist of
  // the pelvis within a step does not spin the frame.
  std::vector<double> facing(static_cast<std::size_t>(n));
  for (int f = 0; f < n; ++f) {
    const Eigen::Vector3d across =
        positions.position(*leftHip, f) - positions.position(*rightHip, f);
    facing[f] = std::atan2(across.z(), across.x());
    if (f > 0)
      facing[f] +=
          2 * std::numbers::pi * std::round((facing[f - 1] - facing[f]) / (2 * std::numbers::pi));
  }
  facing = smoothed(facing, 0.2 * fps);

  const int count = static_cast<int>(joints.size());
  out.landmarks.resize(n, 3 * count);
  out.standing.resize(static_cast<std::size_t>(n));
  for (int f = 0; f < n; ++f) {
    const double c = std::cos(facing[f]), s = std::sin(facing[f]);
    const Eigen::Vector3d p0 = positions.position(*pelvis, f);
    for (int k = 0; k < count; ++k) {
      const Eigen::Vector3d r = positions.position(joints[k], f) - p0;
      out.landmarks(f, 3 * k) = (c * r.x() + s * r.z()) / height;
      out.landmarks(f, 3 * k + 1) = r.y() / height;
      out.landmarks(f, 3 * k + 2) = (-s * r.x() + c * r.z()) / height;
    }
    out.standing[f] = (p0.y() - std::min(positions.position(*leftToe, f).y(),
                                         positions.position(*rightToe, f).y())) /
                      height;
  }
  return out;
}

std::optional<Eigen::MatrixXd> poseFeatures(const core::Skeleton& skeleton,
                                            const core::Trajectories& positions, double fps) {
  const std::optional<BodyPose> body = bodyPose(skeleton, positions, fps);
  if (!body) return std::nullopt;
  const int n = positions.frameCount();
  if (n == 0) return Eigen::MatrixXd(0, 0);
  const double height = body->height;
  const int count = static_cast<int>(body->landmarks.cols()) / 3;
  // Pose (3 per landmark), pelvis speed and height, and landmark speeds.
  Eigen::MatrixXd out(n, 3 * count + 2 + count);
  out.leftCols(3 * count) = body->landmarks;
  for (int f = 0; f < n; ++f)
    out(f, 3 * count + 1) = positions.position(body->pelvis, f).y() / height;
  // Speeds by central differences (one-sided at the ends) of the smoothed series.
  auto speedOf = [&](auto&& coordinate, int column, double weight) {
    std::vector<std::vector<double>> axes(3, std::vector<double>(static_cast<std::size_t>(n)));
    for (int a = 0; a < 3; ++a) {
      for (int f = 0; f < n; ++f) axes[a][f] = coordinate(f, a);
      axes[a] = smoothed(axes[a], 0.03 * fps);
    }
    for (int f = 0; f < n; ++f) {
      const int lo = std::max(0, f - 1), hi = std::min(n - 1, f + 1);
      double sq = 0;
      for (int a = 0; a < 3; ++a) {
        const double d = hi > lo ? (axes[a][hi] - axes[a][lo]) * fps / (hi - lo) : 0.0;
        sq += d * d;
      }
      out(f, column) = weight * std::sqrt(sq);
    }
  };
  // The pelvis travels over the ground: its horizontal speed only.
  speedOf(
      [&](int f, int a) { return a == 1 ? 0.0 : positions.position(body->pelvis, f)[a] / height; },
      3 * count, 1.0);
  for (int k = 0; k < count; ++k)
    speedOf([&](int f, int a) { return out(f, 3 * k + a); }, 3 * count + 2 + k, 0.2);
  return out;
}

}  // namespace trajex::segmentation
