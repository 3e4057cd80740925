#include "trajex/segmentation/transitions.h"

#include <algorithm>
#include <cmath>

#include "trajex/core/convolution.h"
#include "trajex/segmentation/pose_features.h"

namespace trajex::segmentation {

std::vector<int> joinTransitions(const std::vector<int>& cuts, const core::Skeleton& skeleton,
                                 const core::Trajectories& positions, double fps,
                                 double minSegmentS, const TransitionOptions& options) {
  if (!options.join || cuts.empty()) return cuts;
  const std::optional<std::vector<double>> posture = postureHeight(skeleton, positions);
  if (!posture || posture->empty()) return cuts;
  const int n = static_cast<int>(posture->size());
  // Marker jitter would add to the path travelled; 0.1 s keeps a sit-down's shape.
  const double sigma = std::min(0.1 * fps, static_cast<double>(n));
  std::vector<double> h = *posture;
  if (sigma >= 0.5) core::convolve(*posture, core::gaussianKernel(sigma), core::Boundary::Hold, h);
  const int gap = static_cast<int>(std::clamp(std::round(minSegmentS * fps), 1.0, 1.0 * n));

  std::vector<int> kept;
  int first = 0;
  bool joined = false;  // the segment before was a transition: this one's opening cut is gone
  for (const int cut : cuts) {
    const int last = std::clamp(cut, first, n - 1);
    double travelled = 0;
    for (int f = first; f < last; ++f) travelled += std::abs(h[f + 1] - h[f]);
    const double change = std::abs(h[last] - h[first]);
    const bool transition =
        !joined && change >= options.leastChange && change >= options.leastMonotony * travelled;
    joined = transition;
    if (!transition) {
      kept.push_back(cut);
    } else {
      // The next activity begins where the body starts to move into it: the transition's two
      // cuts become one there (none, were it too near the take's start).
      int ramp = first;
      while (ramp < last && std::abs(h[ramp + 1] - h[first]) < options.rampStart * change) ++ramp;
      if (!kept.empty()) kept.pop_back();
      const int previous = kept.empty() ? -1 : kept.back();
      if (ramp - previous >= gap) kept.push_back(ramp);
    }
    first = cut + 1;
  }
  return kept;
}

}  // namespace trajex::segmentation
