#include "segment_options.h"

#include "common.h"
#include "trajex/ops/options.h"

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
      ->check(numberFrom(1e-3, 3600.0))
      ->capture_default_str();
  command
      .add_option("--spread-floor", args.spreadFloor,
                  "The least spread a feature is taken to have (log units), so stillness is "
                  "not evidence")
      ->check(numberFrom(1e-6, 100.0))
      ->capture_default_str();
  command
      .add_option("--pose-floor", args.poseFloor,
                  "body: the least spread a pose feature is taken to have, in body heights")
      ->check(numberFrom(1e-6, 100.0))
      ->capture_default_str();
  command.add_option("--min-length", args.minLength, "Shortest segment, e.g. 3s")
      ->capture_default_str();
  command
      .add_option("--threshold", args.threshold,
                  "A cut's least significance: how far the motion's mean moves at it, in units "
                  "of its own spread")
      ->check(numberFrom(0.0, 1e3))
      ->capture_default_str();
  command
      .add_option("--prominence", args.prominence,
                  "A cut's least prominence above the cue between it and a higher cut, in the "
                  "cue's units")
      ->check(numberFrom(0.0, 1e3))
      ->capture_default_str();
  command.add_flag("--vote", args.vote,
                   "With several --sigma: each width cuts on its own and the cuts are voted on");
  command.add_option("--votes", args.votes, "Votes a cut needs with --vote (default: a majority)")
      ->check(numberFrom(0, 100));
  command
      .add_option("--pca-ksigma", args.pca.kSigma,
                  "pca: a cut is an error derivative this many deviations above its mean")
      ->check(numberFrom(1e-3, 1e3))
      ->capture_default_str();
  command
      .add_option("--ppca-rise", args.ppca.peakRise,
                  "ppca: a cut is a peak of the distance H this far above the valley before it")
      ->check(numberFrom(1e-3, 1e9))
      ->capture_default_str();
}

segmentation::SegmentRequest segmentRequest(const SegmentMethodArgs& a) {
  segmentation::SegmentRequest request;
  request.method = core::parseChoice<segmentation::SegmentMethod>(a.method, "--method");
  request.pca = a.pca;
  request.ppca = a.ppca;
  if (core::choiceRow(request.method).readsFilterResponse) {
    request.cue.sigmas.clear();
    for (const std::string& s : a.sigmas)
      request.cue.sigmas.push_back(ops::parseSigma(s, "--sigma"));
    request.cue.windowsS = a.windows;
    request.cue.spreadFloor = a.spreadFloor;
    request.cue.poseFloor = a.poseFloor;
    request.cuts.minSegmentS = ops::parseSeconds(a.minLength, "--min-length");
    request.cuts.threshold = a.threshold;
    request.cuts.prominence = a.prominence;
    request.vote = a.vote;
    request.voting = {a.votes, 0.5};
  }
  return request;
}

}  // namespace trajex::cli
