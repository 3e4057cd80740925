#pragma once

// The options that choose and tune a segmentation method, shared by `segment` and
// `segment-eval --benchmark`, so both cut a take the same way from the same words.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "trajex/segmentation/segment_take.h"

namespace trajex::cli {

struct SegmentMethodArgs {
  std::string method = "log";
  std::vector<std::string> sigmas{"0.1s"};
  double window = 1.5;
  std::string minLength = "3s";
  double threshold = 0.4;
  double prominence = 0.1;
  bool vote = false;
  int votes = 0;
  segmentation::PcaOptions pca;
  segmentation::PpcaOptions ppca;
};

// Adds --method, --sigma, --window, --min-length, --threshold, --prominence, --vote, --votes,
// --pca-ksigma and --ppca-rise.
void addSegmentMethodOptions(CLI::App& command, SegmentMethodArgs& args);
segmentation::SegmentRequest segmentRequest(const SegmentMethodArgs& args);

}  // namespace trajex::cli
