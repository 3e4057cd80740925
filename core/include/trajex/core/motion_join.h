#pragma once

// Joining takes of one skeleton into a single take, one piece after another, without a jump of
// the root: each piece is turned about the vertical (+Y) axis and moved horizontally so that it
// continues where the previous one goes, and neighbouring pieces are cross-faded. Segmentation
// benchmarks are made this way: the true cut of a joined take is known to the frame.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "trajex/core/motion.h"
#include "trajex/core/skeleton.h"

namespace trajex::core {

// The rigid motion a piece was given outside its fades: world point p becomes
// rotationAboutY(yaw) · p + translation, with `translation` horizontal (y = 0), so heights stay
// as captured. The yaw matches the headings at the cut; the translation puts the piece where the
// root's path through the fade (a blend of both pieces' steps) ends.
struct JoinAlignment {
  double yaw = 0;  // radians about +Y
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

struct JoinedMotion {
  Motion motion;
  std::vector<int> pieceFirst;            // joined frame of each piece's first frame
  std::vector<int> joinFrames;            // cut between piece k and k + 1: the middle of the fade
  std::vector<JoinAlignment> alignments;  // one per piece; the first is the identity
};

// Heading of a root rotation: the angle of its twist about +Y (swing-twist decomposition), so a
// body leaning forward or sideways keeps the heading it moves with.
double headingAboutY(const Eigen::Quaterniond& rotation);
Eigen::Quaterniond rotationAboutY(double angle);

// Joins `pieces` (all on `skeleton`, which must be BVH-compatible with a single root) with
// fadeFrames[k] ≥ 1 frames of cross-fade between piece k and k + 1: the last fadeFrames[k]
// frames of piece k overlap the first fadeFrames[k] of piece k + 1, and the cut is the fade's
// middle frame, (fadeFrames[k] − 1) / 2 into it. Each piece must be longer than its two fades
// together. The frame time is the first piece's. Throws std::invalid_argument on inputs
// that break these rules (callers choose them; users do not).
JoinedMotion joinMotions(const Skeleton& skeleton, std::span<const Motion> pieces,
                         std::span<const int> fadeFrames);

}  // namespace trajex::core
