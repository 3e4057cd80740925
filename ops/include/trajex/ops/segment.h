#pragma once

// Cutting a take into clips and scoring cuts against labels.

#include <string>
#include <vector>

#include "trajex/core/io/take.h"
#include "trajex/segmentation/segment_take.h"

namespace trajex::ops {

struct SegmentResult {
  segmentation::Cue cue;
  std::vector<int> cuts;
  std::vector<segmentation::Segment> segments;
};

SegmentResult segment(const core::io::Take& take, const core::Trajectories& positions,
                      const segmentation::SegmentRequest& request);

struct EvaluateRequest {
  std::string labels;  // a label CSV such as cmu86_segments.csv (1-based frames)
  std::string trial;   // e.g. 86_01
  double toleranceS = 1.0;
  double fps = 120;  // of the labelled take
};
struct EvaluateReport {
  std::string trial;
  double toleranceS = 0;
  std::vector<int> truth;  // 0-based cuts
  segmentation::Evaluation evaluation;
};

// Predicted cuts of a take of `frames` frames against the trial's labels.
EvaluateReport evaluate(const EvaluateRequest& request, const std::vector<int>& predicted,
                        int frames, const std::string& predictedSource);
// The same, with the predicted cuts read from a segments CSV written by trajex.
EvaluateReport evaluateFile(const EvaluateRequest& request, const std::string& segmentsCsv);

}  // namespace trajex::ops
