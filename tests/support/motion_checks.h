#pragma once

// Measures of motion quality the real-data tests share.

#include <algorithm>
#include <vector>

#include "trajex/core/trajectories.h"

namespace trajex::test {

// The frame-to-frame velocity change |x(f+1) − 2x(f) + x(f−1)| of a joint at frame f.
inline double velocityChange(const core::Trajectories& p, int joint, int f) {
  return (p.position(joint, f + 1) - 2 * p.position(joint, f) + p.position(joint, f - 1)).norm();
}

// The 99th percentile of that change over the whole take, for one joint.
inline double p99VelocityChange(const core::Trajectories& p, int joint) {
  std::vector<double> v;
  for (int f = 1; f + 1 < p.frameCount(); ++f) v.push_back(velocityChange(p, joint, f));
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(0.99 * static_cast<double>(v.size() - 1))];
}

}  // namespace trajex::test
