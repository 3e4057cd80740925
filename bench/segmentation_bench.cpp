// Segmenting CMU 86_01 (4,579 frames) after loading: the filter-response cue and its cuts.
// Goal: under 50 ms.

#include <benchmark/benchmark.h>

#include <filesystem>

#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/segmentation/segmentation.h"

using namespace trajex;

namespace {

void BM_Segment86_01(benchmark::State& state) {
  const char* env = std::getenv("TRAJEX_DATA_DIR");
  const std::string dir = env ? env : TRAJEX_DEFAULT_DATA_DIR;
  const std::string amc = dir + "/asf-amc/86/86_01.amc";
  if (!std::filesystem::exists(amc)) {
    state.SkipWithError("CMU 86_01 not found (set TRAJEX_DATA_DIR)");
    return;
  }
  const core::io::Take take = core::io::readTake(amc);
  const core::Trajectories positions = core::jointPositions(take.skeleton, take.motion);
  std::size_t cuts = 0;
  for (auto _ : state) {
    const segmentation::Cue cue =
        segmentation::computeCue(take.skeleton, positions, take.motion.fps());
    cuts = segmentation::findCuts(cue, take.motion.fps()).size();
    benchmark::DoNotOptimize(cuts);
  }
  state.counters["cuts"] = static_cast<double>(cuts);
}
BENCHMARK(BM_Segment86_01)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
