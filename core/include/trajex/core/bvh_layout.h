#pragma once

// Any skeleton's motion on a BVH-compatible skeleton. BVH (and the IK, which solves for BVH
// rotations) needs every joint's rotation as three Euler channels and translation only where it
// is animated; ASF skeletons have per-bone axes, dof subsets and `l` channels. The layout here
// is the CMU/cgspeed one: joints keep their names and offsets, the root gets
// Xposition Yposition Zposition and every joint Zrotation Yrotation Xrotation; joints whose
// translation is animated get position channels. World joint positions are identical.

#include "trajex/core/motion.h"
#include "trajex/core/skeleton.h"

namespace trajex::core {

struct SkeletalMotion {
  Skeleton skeleton;
  Motion motion;
};

// A BVH-compatible skeleton's motion is returned as it is.
SkeletalMotion toBvhLayout(const Skeleton& skeleton, const Motion& motion);

}  // namespace trajex::core
