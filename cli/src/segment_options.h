#pragma once

// The options that choose and tune a segmentation method, shared by `segment` and
// `segment-eval --benchmark`, so both cut a take the same way from the same words.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "trajex/segmentation/segment_take.h"

namespace trajex::cli {

struct SegmentMethodArgs {
  std::string method{core::choiceRow(segmentation::SegmentRequest{}.method).name};
  std::vector<std::string> sigmas{"0.1s"};
  std::vector<double> windows = segmentation::CueOptions{}.windowsS;
  double spreadFloor = segmentation::CueOptions{}.spreadFloor;
  double poseFloor = segmentation::CueOptions{}.poseFloor;
  std::string minLength = "1s";
  double threshold = segmentation::CutOptions{}.threshold;
  double prominence = segmentation::CutOptions{}.prominence;
  bool vote = false;
  int votes = 0;
  segmentation::PcaOptions pca;
  segmentation::PpcaOptions ppca;
};

// Adds --method, --sigma, --window, --spread-floor, --pose-floor,
// --min-length, --threshold, --prominence,
// --vote, --votes,
// --pca-ksigma and --ppca-rise.
void addSegmentMethodOptions(CLI::App& command, SegmentMethodArgs& args);
segmentation::SegmentRequest segmentRequest(const SegmentMethodArgs& args);

}  // namespace trajex::cli
