// IK throughput on the bundled 31-joint walk: full-body targets from the cartoon filter, frames
// solved per second with 1 and 2 threads. Goal: >= 5,000 frames/s on one core (a 10 s take at
// 120 fps in under 0.25 s).

#include <benchmark/benchmark.h>

#include "trajex/core/ik.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/trajectory_filter.h"

using namespace trajex::core;

namespace {

void BM_IkFullBody(benchmark::State& state) {
  static const io::Take walk = io::readBvh(TRAJEX_DEMO_CLIP);
  const Motion motion = walk.motion.slice(0, std::min(1200, walk.motion.frameCount()));
  const Trajectories positions = jointPositions(walk.skeleton, motion);
  const Trajectories targets =
      cartoonFilter(positions, {0.1, SigmaUnit::Seconds}, 0.01, motion.fps());
  IkOptions options;
  options.threads = static_cast<int>(state.range(0));
  IkReport report;
  for (auto _ : state) {
    IkResult r = solveIk(walk.skeleton, motion, targets, options);
    report = r.report;
    benchmark::DoNotOptimize(r.motion.channels().data());
  }
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * motion.frameCount(), benchmark::Counter::kIsRate);
  state.counters["threads"] = static_cast<double>(state.range(0));
  state.counters["mean_iterations"] = report.meanIterations;
  state.counters["bone_error"] = report.boneLengthError;
}
BENCHMARK(BM_IkFullBody)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
