#pragma once

// Forward kinematics over whole takes.

#include <Eigen/Geometry>
#include <vector>

#include "trajex/core/motion.h"
#include "trajex/core/skeleton.h"
#include "trajex/core/trajectories.h"

namespace trajex::core {

struct WorldMotion {
  Trajectories positions;                     // joint origins, in file units
  std::vector<Eigen::Quaterniond> rotations;  // joint-major jointCount × frames; empty unless asked
};

struct FkOptions {
  bool rotations = false;  // keep world rotations in the result
};

// World positions (and, optionally, rotations) of every joint on every frame.
WorldMotion forwardKinematics(const Skeleton& skeleton, const Motion& motion,
                              const FkOptions& options = {});

// Positions only; the common case.
Trajectories jointPositions(const Skeleton& skeleton, const Motion& motion);
// The positions of frames first … first + count − 1 into those rows of `positions` (a
// trajectory of every joint over all of the motion's frames).
void jointPositions(const Skeleton& skeleton, const Motion& motion, int first, int count,
                    Trajectories& positions);

// World positions of the end sites, one trajectory per joint that has an end site, in joint
// order (jointCount = skeleton.endSiteCount()).
Trajectories endSitePositions(const Skeleton& skeleton, const Motion& motion,
                              const WorldMotion& world);

}  // namespace trajex::core
