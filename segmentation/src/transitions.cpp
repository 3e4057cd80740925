#include "trajex/segmentation/transitions.h"

#include <algorithm>
#include <cmath>

#include "trajex/segmentation/pose_features.h"

namespace trajex::segmentation {

namespace {

struct OneWay {
  double leastChange, leastMonotony;
};

// Where the ramp of a transition over frames [first, last] of the measure x begins, or -1 when
// the segment is not one: x must move at least `leastChange` from the first frame to the last,
// by at least `leastMonotony` of the path it travels, and arrive (reach 90 % of that change) in
// the segment's second half, so that a pose reached early and then held is an activity.
int rampStart(const Eigen::MatrixXd& x, int first, int last, int step, const OneWay& test,
              const TransitionOptions& options) {
  if (last <= first) return -1;
  auto from = [&](int f) { return (x.row(f) - x.row(first)).norm(); };
  const double change = from(last);
  if (!(change >= test.leastChange)) return -1;
  // The path is measured in steps of `step` frames (0.1 s): marker jitter from frame to frame
  // would otherwise add up to more than a sit-down travels, while a body's motion slower than
  // 5 Hz keeps its length.
  double path = 0;
  for (int f = first; f < last; f = std::min(f + step, last))
    path += (x.row(std::min(f + step, last)) - x.row(f)).norm();
  if (change < test.leastMonotony * path) return -1;
  int arrival = first;
  while (arrival < last && from(arrival) < 0.9 * change) ++arrival;
  if (arrival - first < options.earliestArrival * (last - first)) return -1;
  int start = first;
  while (start < last && from(start + 1) < options.rampStart * change) ++start;
  return start;
}

}  // namespace

std::vector<int> joinTransitions(const std::vector<int>& cuts, const core::Skeleton& skeleton,
                                 const core::Trajectories& positions, double fps,
                                 double minSegmentS, const TransitionOptions& options) {
  if (!options.join || cuts.empty()) return cuts;
  const std::optional<BodyPose> body = bodyPose(skeleton, positions, fps);
  if (!body || body->standing.empty()) return cuts;
  const int n = static_cast<int>(body->standing.size());
  const Eigen::MatrixXd standing = Eigen::VectorXd::Map(body->standing.data(), n);
  const Eigen::MatrixXd& pose = body->landmarks;
  const int step = std::max(1, static_cast<int>(std::lround(0.1 * fps)));
  const int gap = static_cast<int>(std::clamp(std::round(minSegmentS * fps), 1.0, 1.0 * n));

  std::vector<int> kept;
  int first = 0;
  bool joined = false;  // the segment before was a transition: this one's opening cut is gone
  for (const int cut : cuts) {
    const int last = std::clamp(cut, first, n - 1);
    int ramp = -1;
    if (!joined) {
      ramp = rampStart(standing, first, last, step,
                       {options.leastStandingChange, options.leastStandingMonotony}, options);
      if (ramp < 0)
        ramp = rampStart(pose, first, last, step,
                         {options.leastPoseChange, options.leastPoseMonotony}, options);
    }
    joined = ramp >= 0;
    if (!joined) {
      kept.push_back(cut);
    } else {
      // The next activity begins where the body starts to move into it: the transition's two
      // cuts become one there (none, were it too near the take's start).
      if (!kept.empty()) kept.pop_back();
      const int previous = kept.empty() ? -1 : kept.back();
      if (ramp - previous >= gap) kept.push_back(ramp);
    }
    first = cut + 1;
  }
  return kept;
}

}  // namespace trajex::segmentation
