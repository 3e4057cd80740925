#pragma once

// Filters over whole-body trajectories and the signals plots and segmentation read from them.

#include <span>
#include <string>
#include <vector>

#include "trajex/core/convolution.h"
#include "trajex/core/filter_modes.h"
#include "trajex/core/log_kernel.h"
#include "trajex/core/skeleton.h"
#include "trajex/core/trajectories.h"

namespace trajex::core {

// s = j ⊗ −LoG_σ (the paper's kernel) over frames [first, first + count), translated per joint so
// that s starts where the joint starts: s(first) = j(first). Rows of the result are frames of the
// range.
Trajectories seedFilter(const Trajectories& positions, const Sigma& sigma, double fps,
                        Boundary boundary = Boundary::Reflect, int first = 0, int count = -1);

// x* = x − A·(x ⊗ G''_σ) (Wang et al. 2006, "The Cartoon Animation Filter"), A in s².
Trajectories cartoonFilter(const Trajectories& positions, const Sigma& sigma, double amount,
                           double fps, Boundary boundary = Boundary::Reflect);

// The LoG response j ⊗ G''_σ per joint (length unit per s²), zero-mean so it does not depend on
// where the take is in space.
Trajectories logResponse(const Trajectories& positions, const Sigma& sigma, double fps,
                         Boundary boundary = Boundary::Reflect);

// |response| per joint and frame: frames × joints.
Eigen::MatrixXd responseMagnitude(const Trajectories& response);

// Lengths over time of every bone (a joint and its parent) in filtered trajectories — before
// any IK puts them back — and their change relative to the same bone in the original take,
// frame by frame. Bones of (near) zero length, such as CMU's hip joints sitting on the root,
// have no relative change and are left out.
struct BoneLengthSignals {
  std::vector<int> bones;    // child joint of each bone (its parent is the bone's other end)
  Eigen::MatrixXd length;    // frames × bones, file units
  Eigen::MatrixXd relative;  // frames × bones: (filtered − original) / original
  double maxRelative() const { return relative.size() ? relative.cwiseAbs().maxCoeff() : 0.0; }
};
BoneLengthSignals boneLengths(const Skeleton& skeleton, const Trajectories& original,
                              const Trajectories& filtered);

}  // namespace trajex::core
