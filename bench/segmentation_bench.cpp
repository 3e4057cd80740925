// Segmenting CMU 86_01 (4,579 frames) after loading with the default method (the body cue and
// its cuts; the goal is under 50 ms), and the Barbič et al. baselines.
// Goal: under 50 ms.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <optional>

#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/segmentation/barbic.h"
#include "trajex/segmentation/segment_take.h"
#include "trajex/segmentation/segmentation.h"

using namespace trajex;

namespace {

// CMU 86_01, or nothing (and the benchmark skipped) when the data is not there.
std::optional<core::io::Take> load86_01(benchmark::State& state) {
  const char* env = std::getenv("TRAJEX_DATA_DIR");
  const std::string dir = env ? env : TRAJEX_DEFAULT_DATA_DIR;
  const std::string amc = dir + "/asf-amc/86/86_01.amc";
  if (!std::filesystem::exists(amc)) {
    state.SkipWithError("CMU 86_01 not found (set TRAJEX_DATA_DIR)");
    return std::nullopt;
  }
  return core::io::readTake(amc);
}

void BM_Segment86_01(benchmark::State& state) {
  const auto loaded = load86_01(state);
  if (!loaded) return;
  const core::io::Take& take = *loaded;
  const core::Trajectories positions = core::jointPositions(take.skeleton, take.motion);
  std::size_t cuts = 0;
  const segmentation::SegmentRequest defaults;
  for (auto _ : state) {
    cuts = segmentation::segmentTake(take.skeleton, take.motion, positions, defaults).cuts.size();
    benchmark::DoNotOptimize(cuts);
  }
  state.counters["cuts"] = static_cast<double>(cuts);
}
BENCHMARK(BM_Segment86_01)->Unit(benchmark::kMillisecond);

// The baselines on the same take, for comparison (no goal).
void BM_Baseline86_01(benchmark::State& state) {
  const auto loaded = load86_01(state);
  if (!loaded) return;
  const core::io::Take& take = *loaded;
  const Eigen::MatrixXd features = segmentation::rotationFeatures(take.skeleton, take.motion);
  std::size_t cuts = 0;
  for (auto _ : state) {
    cuts = (state.range(0) ? segmentation::segmentPpca(features, take.motion.fps())
                           : segmentation::segmentPca(features, take.motion.fps()))
               .cuts.size();
    benchmark::DoNotOptimize(cuts);
  }
  state.SetLabel(state.range(0) ? "ppca" : "pca");
  state.counters["cuts"] = static_cast<double>(cuts);
}
BENCHMARK(BM_Baseline86_01)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
