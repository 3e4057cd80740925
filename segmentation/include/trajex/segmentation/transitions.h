#pragma once

// Transitions between activities. Sitting down, standing up, kneeling, getting up: the body
// goes from one posture to another in a second or two, and the cue rightly sees two changes,
// where the motion leaves the first activity and where it settles into the next. Labellers do
// not make that second or two an activity of its own; they begin the next activity where the
// body starts to move into it (CMU 86_09's seated look_around begins as the walker starts to
// sit, its stand_and_clap as they start to rise). So a segment whose posture only moves one
// way, far enough, is a transition: its two cuts become one, where its ramp begins.
//
// The posture is the pelvis's height over the lower toe in body heights (pose_features.h),
// smoothed over 0.1 s. A segment is a transition when that height changes by at least
// `leastChange` from its first frame to its last and the change is at least `leastMonotony` of
// the path the height travels on the way (its total variation): a walk's or a jump's bobbing
// travels far and ends where it began, a sit-down travels once. The ramp begins at the last
// frame before the height has moved `rampStart` of the change.

#include <vector>

#include "trajex/core/skeleton.h"
#include "trajex/core/trajectories.h"

namespace trajex::segmentation {

struct TransitionOptions {
  bool join = true;            // false: every cut stands
  double leastChange = 0.05;   // body heights, first frame to last
  double leastMonotony = 0.9;  // |last − first| / total variation
  double rampStart = 0.1;      // the ramp begins where the height has moved this part of its change
};

// The cuts (0-based, each the last frame of a segment, sorted) with each transition's two cuts
// made one at its ramp (a transition that opens the take: its closing cut moved there, or
// dropped when that would leave a first segment shorter than minSegmentS). A segment right
// after a transition is not one itself, and the last segment is left as it is. Skeletons
// without the pelvis, head and toes keep every cut.
std::vector<int> joinTransitions(const std::vector<int>& cuts, const core::Skeleton& skeleton,
                                 const core::Trajectories& positions, double fps,
                                 double minSegmentS, const TransitionOptions& options = {});

}  // namespace trajex::segmentation
