#pragma once

// What the body looks like and how it travels, frame by frame, in units of its own height and
// facing its own way: the features that tell a guard from a stride, sitting from standing, and
// a hop from a walk where the filter response alone cannot.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "trajex/core/skeleton.h"
#include "trajex/core/trajectories.h"

namespace trajex::segmentation {

// frames × features: every body landmark (core::landmarks) but the pelvis relative to the
// pelvis, turned about the vertical (y) so the hips face one way, divided by the body's height
// (the 90th percentile of head above the lower toe); the pelvis's horizontal speed and height
// in heights (per second); and each landmark's speed relative to the pelvis (heights per
// second, at a fifth of the weight, so a still pose and a fast one differ without the speeds
// drowning the pose). Nothing when the skeleton lacks the pelvis, hips, head or toes.
std::optional<Eigen::MatrixXd> poseFeatures(const core::Skeleton& skeleton,
                                            const core::Trajectories& positions, double fps);

// The pose part of those features, and how far the body stands up: the pelvis's height above
// the lower toe in body heights (about half a height standing, less sitting or crouching).
struct BodyPose {
  Eigen::MatrixXd landmarks;     // frames × 3·landmarks, as in poseFeatures
  std::vector<double> standing;  // per frame
  double height = 0;             // the body's height, in the take's units
  int pelvis = 0;                // the pelvis joint
};
// Nothing when the skeleton lacks the pelvis, hips, head or toes.
std::optional<BodyPose> bodyPose(const core::Skeleton& skeleton,
                                 const core::Trajectories& positions, double fps);

}  // namespace trajex::segmentation
