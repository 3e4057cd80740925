#pragma once

// Cutting takes into clips where the way the body moves changes, and scoring cuts against labels.
//
// The features. Each joint's LoG response magnitude |j_k ⊗ G''_σ| is divided by its own median
// over the take (so neither the length unit nor a few fast joints dominate; a rigid motion of
// the whole take changes nothing, since the LoG is zero-mean) and compressed with log(1 + x).
// The "bones" features are the bone-length change the cartoon filter causes (per bone
// |relative change|), treated the same way; "combined" uses both side by side. The "body" cue
// adds what the body looks like and how it travels (pose_features.h): its significance is
// computed on its own, with its own floor, and averaged with the response's.
//
// The cue is a significance, not a height relative to the take: at every frame the features of
// the window before it and of the window after it are compared by how far their means moved in
// units of the windows' own spread,
//     T_w(f) = RMS_d(μ_after − μ_before) / sqrt(mean_d(½(σ²_before + σ²_after)) + floor²),
// the "same activity" hypothesis being that the two windows are samples of one motion (a walk's
// steps, a run of punches): their means then differ by a small part of the spread the motion
// has anyway. The floor keeps a body standing still (spread ≈ 0) from turning noise into
// evidence. T is read at several window lengths (1.5–4 s by default) and averaged, so a change
// that holds for a second and one that holds for minutes both stand out while a steady take of
// any length stays low. A cut is a local maximum of the cue above a threshold in these units,
// the highest first, at least the minimum segment length apart.

#include <string>
#include <vector>

#include "trajex/core/log_kernel.h"
#include "trajex/core/motion.h"
#include "trajex/core/skeleton.h"
#include "trajex/core/trajectories.h"
#include "trajex/segmentation/transitions.h"

namespace trajex::segmentation {

enum class CueKind { Log, Bones, Combined, Body };

// A time series the vis and GUI can plot, one value per frame.
struct Cue {
  std::string name;
  std::vector<double> values;
};

struct CueOptions {
  CueKind kind = CueKind::Log;
  std::vector<core::Sigma> sigmas{
      {0.1, core::SigmaUnit::Seconds}};  // several: features side by side
  // Window lengths on each side of a frame, seconds; the cue is the mean of their T. Near the
  // take's ends a window is cut short, down to half its length.
  std::vector<double> windowsS{1.5, 2, 3, 4};
  // The least spread a feature is taken to have, in its log units (1: an e-fold change of a
  // joint's response). The body cue's defaults (this floor, poseFloor and CutOptions::threshold)
  // were chosen together on the tune half of the segmentation benchmark and 86_01 (README); the
  // response alone (`log`) does best with a floor of 0.3 and a threshold of 0.65.
  double spreadFloor = 1.0;
  // The same for the pose features of the body cue, in body heights.
  double poseFloor = 0.06;
};

// T_w of the features (frames × features) at one window length in frames, for every frame (0
// where either side has fewer than half a window).
std::vector<double> shiftSignificance(const Eigen::MatrixXd& features, int window,
                                      double spreadFloor);
// The per-frame response and bone-change features of a cue kind (frames × features),
// normalised as described above; for the body cue the response's (the pose's are poseFeatures).
Eigen::MatrixXd cueFeatures(const core::Skeleton& skeleton, const core::Trajectories& positions,
                            double fps, CueKind kind, const std::vector<core::Sigma>& sigmas);

// Each group of features is tested on its own, with the floor of its units; the cue is the
// mean of their significance over the groups and the window lengths (seconds).
struct FeatureGroup {
  Eigen::MatrixXd features;  // frames × features
  double spreadFloor;
};
std::vector<double> meanSignificance(const std::vector<FeatureGroup>& groups,
                                     const std::vector<double>& windowsS, double fps);

Cue computeCue(const core::Skeleton& skeleton, const core::Trajectories& positions, double fps,
               const CueOptions& options = {});

struct CutOptions {
  double minSegmentS = 1.0;  // no two cuts closer than this, none closer to the ends
  double threshold = 0.45;   // the least cue value of a cut, in the cue's own units
  // A cut's topographic prominence (its height above the higher of the lowest points between
  // it and a higher peak on either side), in the cue's units: bumps on the flank of a larger
  // peak are not cuts of their own.
  double prominence = 0.0;
  // Sitting down, standing up: a segment that only moves the body from one posture to another
  // joins the activity it leads into (transitions.h). Applied by the cue methods after the cuts
  // are found.
  TransitionOptions transitions;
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
// The cues of voteCuts averaged, for plots.
Cue meanCue(const std::vector<Cue>& cues);

struct Segment {
  int first = 0, last = 0;  // 0-based, inclusive
  double score = 0;         // the cue's value at the cut that ends it (0 for the last segment)
  std::string label;        // a name a user gave it (empty: none)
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
