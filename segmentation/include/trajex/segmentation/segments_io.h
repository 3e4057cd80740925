#pragma once

// Segment files: trajex's own segments as CSV and JSON (written and read back) and the label
// files segmentations are scored against. Kept apart from the algorithms, which never touch files.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "trajex/segmentation/segmentation.h"

namespace trajex::segmentation {

// CSV `segment,start_frame,end_frame,start_s,end_s,score,label` (0-based, inclusive; the label
// on one line, quoted as RFC 4180 has it when it holds a comma or quote) and JSON. The
// keys of `extra` (an object: the take's metres_per_unit, the clips exported with it) are added
// to the JSON's top level.
std::string formatSegmentsCsv(const std::vector<Segment>& segments, double frameTime);
std::string formatSegmentsJson(const std::vector<Segment>& segments, double frameTime,
                               const std::string& file,
                               const nlohmann::json& extra = nlohmann::json::object());
// Reads trajex's own segment CSV back as cut frames (the end of every segment but the last).
std::vector<int> readPredictedCuts(const std::string& csvPath, int* frames = nullptr);
// The same from the file's text; errors name `csvPath`.
std::vector<int> parsePredictedCuts(const std::string& csv, const std::string& csvPath,
                                    int* frames = nullptr);

// Cuts (0-based) of one trial from a label CSV like cmu86_segments.csv: 1-based inclusive
// segments; the cut after a segment ending at 1-based frame e is 0-based frame e − 1.
// `frames` receives the trial's frame count (its last end frame).
// Every trial of a label CSV with its segments' end frames (1-based, sorted); every row is
// checked, so a file that reads here reads for any trial.
std::map<std::string, std::vector<int>> readLabels(const std::string& csvPath);
std::map<std::string, std::vector<int>> parseLabels(const std::string& csv,
                                                    const std::string& csvPath);
std::vector<int> readTruthCuts(const std::string& csvPath, const std::string& trial,
                               int* frames = nullptr);
std::vector<int> parseTruthCuts(const std::string& csv, const std::string& csvPath,
                                const std::string& trial, int* frames = nullptr);

}  // namespace trajex::segmentation
