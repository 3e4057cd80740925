#pragma once

// Cutting takes into clips where the filter response changes, and scoring cuts against labels.
//
// The cue. Each joint's LoG response magnitude |j_k ⊗ G''_σ| is divided by its own median over
// the take (so neither the length unit nor a few fast joints dominate; a rigid motion of the
// whole take changes nothing, since the LoG is zero-mean) and compressed with log(1 + x). The
// "log" cue is the novelty of these per-joint features: the distance between their mean over
// the window before a frame and over the window after it. It peaks where the way the body moves
// changes — walking into a jump, a punch into walking — which is where a take is cut.
// The "bones" cue does the same with the bone-length change the cartoon filter causes (per bone
// |relative change|); "combined" averages the two after scaling each to its own maximum.
// Cuts are the cue's local maxima above a fraction of its maximum, kept greedily from the
// highest, at least the minimum segment length apart.

#include <string>
#include <vector>

#include "trajex/core/log_kernel.h"
#include "trajex/core/motion.h"
#include "trajex/core/skeleton.h"
#include "trajex/core/trajectories.h"

namespace trajex::segmentation {

enum class CueKind { Log, Bones, Combined };

// A time series the vis and GUI can plot, one value per frame.
struct Cue {
  std::string name;
  std::vector<double> values;
};

struct CueOptions {
  CueKind kind = CueKind::Log;
  std::vector<core::Sigma> sigmas{
      {0.1, core::SigmaUnit::Seconds}};  // several: features side by side
  double windowS = 1.5;                  // novelty window on each side of a frame
};

Cue computeCue(const core::Skeleton& skeleton, const core::Trajectories& positions, double fps,
               const CueOptions& options = {});

struct CutOptions {
  double minSegmentS = 3.0;  // no two cuts closer than this, none closer to the ends
  double threshold = 0.4;    // a cut's cue value relative to the take's maximum
  // A cut's topographic prominence (its height above the higher of the lowest points between
  // it and a higher peak on either side) relative to the take's maximum: bumps on the flank of
  // a larger peak are not cuts of their own.
  double prominence = 0.1;
};

// 0-based frames where the take is cut; each cut is the last frame of a segment.
std::vector<int> findCuts(const Cue& cue, double fps, const CutOptions& options = {});

// Topographic prominence of every frame that is a local maximum (0 elsewhere), in cue units.
std::vector<double> peakProminence(const std::vector<double>& values);

// Multi-scale voting: one cue per filter width; each votes with its own cuts, and a cut stands
// where at least `votes` of them cut within `toleranceS` of each other (at the median of those
// votes). votes = 0 means a majority.
struct VoteOptions {
  int votes = 0;
  double toleranceS = 0.5;
};
std::vector<int> voteCuts(const std::vector<Cue>& cues, double fps, const CutOptions& cutOptions,
                          const VoteOptions& voteOptions = {});
// The cues of voteCuts averaged after scaling each to its maximum, for plots.
Cue meanScaledCue(const std::vector<Cue>& cues);

struct Segment {
  int first = 0, last = 0;  // 0-based, inclusive
  double score = 0;  // cue value at the cut that ends it, relative to the maximum (1 at the end)
};
std::vector<Segment> segmentsFromCuts(const std::vector<int>& cuts, int frames, const Cue& cue);

// Boundary precision/recall/F1: each true cut matches at most one predicted cut within the
// tolerance, nearest pairs first.
struct Evaluation {
  int tp = 0, fp = 0, fn = 0;
  double precision = 0, recall = 0, f1 = 0;
  std::vector<std::pair<int, int>> matched;  // true cut, predicted cut
  std::vector<int> missed;                   // true cuts without a match
  std::vector<int> spurious;                 // predicted cuts without a match
};
Evaluation evaluateCuts(const std::vector<int>& truth, const std::vector<int>& predicted,
                        int toleranceFrames);

}  // namespace trajex::segmentation
