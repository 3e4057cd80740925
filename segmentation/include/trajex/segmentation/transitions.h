#pragma once

// Transitions between activities. Sitting down, standing up, kneeling, getting up: the body
// goes from one posture to another in a second or two, and the cue rightly sees two changes,
// where the motion leaves the first activity and where it settles into the next. Labellers do
// not make that second or two an activity of its own; they begin the next activity where the
// body starts to move into it (CMU 86_09's seated look_around begins as the walker starts to
// sit, its stand_and_clap as they start to rise). So a segment whose posture only moves one
// way, far enough, is a transition: its two cuts become one, where its ramp begins.
//
// Two measures of the posture (pose_features.h): how far the body stands up (the pelvis's
// height over the lower toe, in body heights), and the whole pose (the landmarks relative to the
// pelvis, facing one way, in body heights). A segment is a transition when either measure moves
// one way: at least its least change from the first frame to the last, at least its least
// monotony of the path it travels on the way, the path measured at 10 Hz so that marker jitter
// adds nothing (a walk's bob or a jump travels far and ends where it began; a sit-down travels
// once), and arriving (within a tenth of the change of where it ends) in the segment's second
// half: a pose reached early and then held is an activity, holding it. The ramp begins at the
// last frame before the measure has moved `rampStart` of its change.

#include <vector>

#include "trajex/core/skeleton.h"
#include "trajex/core/trajectories.h"

namespace trajex::segmentation {

struct TransitionOptions {
  bool join = true;  // false: every cut stands
  // Standing up or sitting down. 86_09's two transitions change by 0.09 and 0.12 heights with a
  // monotony of 0.97 and 1.00; the benchmark's segments that are not transitions reach 0.65 at
  // most (README).
  double leastStandingChange = 0.05;
  double leastStandingMonotony = 0.75;
  // Settling into a pose (a hand raised to the brow, 0.66); at most 0.34 in the benchmark's
  // segments that are not transitions.
  double leastPoseChange = 0.3;
  double leastPoseMonotony = 0.5;
  double earliestArrival = 0.5;  // part of the segment before the body has arrived
  double rampStart = 0.1;  // the ramp begins where a measure has moved this part of its change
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
