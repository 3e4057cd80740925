#pragma once

// A labelled segmentation benchmark that trajex makes from real takes, and its scoring.
//
// The benchmark folder holds BVH takes of two kinds: *joined* takes, 3–6 pieces of one
// skeleton family with different activities joined by cross-fades (ground-truth cuts known to
// the frame), and *steady* takes of one activity each, which should get no cut. labels.csv
// lists the segments in the format of cmu86_segments.csv (1-based inclusive frames, trial = the
// take's file stem), benchmark.json describes every take. Takes alternate between a `tune` and
// a `test` half within each family, so a method can be tuned on one half and reported on the
// other. Everything is drawn from a seeded std::mt19937 whose raw output is turned into numbers
// here (not by std::uniform_*_distribution, whose results differ between standard libraries),
// so a seed makes the same bytes on every machine.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "trajex/segmentation/segment_take.h"
#include "trajex/segmentation/segmentation.h"

namespace trajex::ops {

inline constexpr std::uint32_t kBenchmarkSeed = 86;

struct BenchmarkBuildRequest {
  std::string dataDir;   // the real takes: asf-amc/, bvh/, segmentation/cmu86_segments.csv
  std::string demoWalk;  // the bundled walk, data/demo/walk.bvh
  std::string folder;    // created; refused when it exists and is not empty
  std::uint32_t seed = kBenchmarkSeed;
};

struct BenchmarkFamilyCount {
  int joined[2] = {0, 0};  // tune, test
  int steady[2] = {0, 0};
  double joinedS = 0, steadyS = 0;
};
struct BenchmarkBuildReport {
  std::string folder;
  std::map<std::string, BenchmarkFamilyCount> families;
  int joined = 0, steady = 0;
  double joinedS = 0, steadyS = 0;
};

// Throws core::InputError naming the folder or a data file.
BenchmarkBuildReport buildSegmentBenchmark(const BenchmarkBuildRequest& request);

// Micro-averaged counts: precision tp / (tp + fp), recall tp / (tp + fn), each 0 without
// predictions or true cuts, as segmentation::evaluateCuts defines them for one take.
struct CutScore {
  int tp = 0, fp = 0, fn = 0;
  double precision = 0, recall = 0, f1 = 0;
  void add(const segmentation::Evaluation& e);
  void finish();
};

struct BenchmarkTakeResult {
  std::string name, file, kind, family, half;
  double fps = 0;
  int frames = 0;
  std::vector<int> truth;                      // 0-based cut frames (the last frame of a segment)
  std::vector<int> predicted;                  // the same, from the segmentation
  segmentation::Evaluation within05, within1;  // tolerances ±0.5 s and ±1 s
};

// Scores over a set of takes: the joined ones' cuts, micro-averaged, and the steady ones'
// cuts, every one a false one.
struct BenchmarkScore {
  int joinedTakes = 0;
  CutScore within05, within1;
  int steadyTakes = 0;
  double steadyMinutes = 0;
  int steadyCuts = 0;
  double steadyCutsPerMinute = 0;
  void add(const BenchmarkTakeResult& take);  // a scored take
  void finish();                              // the rates, once every take is added
};
using BenchmarkFamilyScore = BenchmarkScore;

// Over every take of the half; per family in `families`.
struct BenchmarkReport : BenchmarkScore {
  std::string folder;
  std::string half;                        // tune, test or all
  std::vector<BenchmarkTakeResult> takes;  // in benchmark.json's order
  std::map<std::string, BenchmarkFamilyScore> families;
  double seconds = 0;  // wall time of the segmentation
};

// Segments every take of the folder's `half` (tune, test or all) with `request` and scores it.
// Throws core::InputError naming benchmark.json and the field, or the take file.
BenchmarkReport evaluateBenchmark(const std::string& folder, const std::string& half,
                                  const segmentation::SegmentRequest& request);

}  // namespace trajex::ops
