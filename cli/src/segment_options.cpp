#include "segment_options.h"

#include "common.h"

namespace trajex::cli {

void addSegmentMethodOptions(CLI::App& command, SegmentMethodArgs& args) {
  addChoiceOption<segmentation::SegmentMethod>(command, "--method", args.method, "The method:")
      ->capture_default_str();
  command
      .add_option("--sigma", args.sigmas, "Filter widths (repeat for several scales), e.g. 0.1s")
      ->capture_default_str();
  command
      .add_option("--window", args.windows,
                  "Window on each side of a frame, seconds (repeat for several lengths; the cue "
                  "is the mean of their significance)")
      ->check(numberFrom(ops::kWindowBounds))
      ->capture_default_str();
  command
      .add_option("--spread-floor", args.spreadFloor,
                  "The least spread a feature is taken to have (log units), so stillness is "
                  "not evidence")
      ->check(numberFrom(ops::kSpreadFloorBounds))
      ->capture_default_str();
  command
      .add_option("--pose-floor", args.poseFloor,
                  "body: the least spread a pose feature is taken to have, in body heights")
      ->check(numberFrom(ops::kSpreadFloorBounds))
      ->capture_default_str();
  command.add_option("--min-length", args.minLength, "Shortest segment, e.g. 3s")
      ->capture_default_str();
  command
      .add_option("--threshold", args.threshold,
                  "A cut's least significance: how far the motion's mean moves at it, in units "
                  "of its own spread")
      ->check(numberFrom(ops::kCutScoreBounds))
      ->capture_default_str();
  command
      .add_option("--prominence", args.prominence,
                  "A cut's least prominence above the cue between it and a higher cut, in the "
                  "cue's units")
      ->check(numberFrom(ops::kCutScoreBounds))
      ->capture_default_str();
  command.add_flag("--keep-transitions", args.keepTransitions,
                   "Keep both cuts around a sit-down, a stand-up or a settling into a pose (by "
                   "default such a transition's two cuts become one where it begins)");
  command.add_flag("--vote", args.vote,
                   "With several --sigma: each width cuts on its own and the cuts are voted on");
  command.add_option("--votes", args.votes, "Votes a cut needs with --vote (default: a majority)")
      ->check(numberFrom(ops::kVotesBounds));
  command
      .add_option("--pca-ksigma", args.pca.kSigma,
                  "pca: a cut is an error derivative this many deviations above its mean")
      ->check(numberFrom(ops::kPcaKSigmaBounds))
      ->capture_default_str();
  command
      .add_option("--ppca-rise", args.ppca.peakRise,
                  "ppca: a cut is a peak of the distance H this far above the valley before it")
      ->check(numberFrom(ops::kPpcaRiseBounds))
      ->capture_default_str();
}

}  // namespace trajex::cli
