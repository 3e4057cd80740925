// Filter throughput: every channel of a 31-joint, 100k-frame take convolved with the LoG kernel
// (samples/s, goal >= 100 M on one core at σ = 0.5 s = 60 frames, cost flat in σ for large σ),
// and the end-point fit of 5 joints on a 10 s take (goal < 1 ms).

#include <benchmark/benchmark.h>

#include <random>

#include "trajex/core/convolution.h"
#include "trajex/core/endpoint_fit.h"
#include "trajex/core/huge_pages.h"
#include "trajex/core/trajectory_filter.h"

using namespace trajex::core;

namespace {

// Smooth random-walk trajectories, like joint motion.
Trajectories syntheticTake(int joints, int frames) {
  std::mt19937 rng(1);
  std::normal_distribution<double> step(0, 0.01);
  Trajectories t(joints, frames);
  for (int c = 0; c < 3 * joints; ++c) {
    double v = 0, x = 0;
    for (int f = 0; f < frames; ++f) {
      v = 0.98 * v + step(rng);
      t.data()(f, c) = (x += v);
    }
  }
  return t;
}

const Trajectories& longTake() {
  static const Trajectories t = syntheticTake(31, 100000);
  return t;
}

void convolveAll(benchmark::State& state, ConvolutionMethod method) {
  const Trajectories& take = longTake();
  const Kernel k = logKernel({static_cast<double>(state.range(0)), SigmaUnit::Frames}, 120);
  for (auto _ : state) {
    Trajectories out = convolve(take, k, Boundary::Reflect, method);
    benchmark::DoNotOptimize(out.data().data());
  }
  const double samples = 3.0 * take.jointCount() * take.frameCount();
  state.counters["samples_per_s"] = benchmark::Counter(
      samples * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["sigma_frames"] = static_cast<double>(state.range(0));
}

void BM_LogAllChannels(benchmark::State& state) {
  convolveAll(state, ConvolutionMethod::Auto);
}
BENCHMARK(BM_LogAllChannels)
    ->Arg(1)
    ->Arg(5)
    ->Arg(20)
    ->Arg(60)
    ->Arg(120)
    ->Arg(240)
    ->Unit(benchmark::kMillisecond);

void BM_LogAllChannelsDirect(benchmark::State& state) {
  convolveAll(state, ConvolutionMethod::Direct);
}
BENCHMARK(BM_LogAllChannelsDirect)->Arg(5)->Arg(20)->Arg(60)->Unit(benchmark::kMillisecond);

void BM_LogAllChannelsFft(benchmark::State& state) {
  convolveAll(state, ConvolutionMethod::Fft);
}
BENCHMARK(BM_LogAllChannelsFft)->Arg(5)->Arg(20)->Arg(60)->Unit(benchmark::kMillisecond);

void BM_EndPointFit5Joints10s(benchmark::State& state) {
  const Trajectories take = syntheticTake(31, 1200);
  std::vector<EndPointTarget> targets;
  for (int j : {4, 9, 16, 21, 27}) {
    const Eigen::Vector3d start = take.position(j, 0);
    targets.push_back({j, start + 3.0 * (take.position(j, 1199) - start)});
  }
  for (auto _ : state) {
    FitResult r = fitEndPoints(take, 120, {0, 1199}, targets);
    benchmark::DoNotOptimize(r.positions.data().data());
  }
}
BENCHMARK(BM_EndPointFit5Joints10s)->Unit(benchmark::kMicrosecond);

}  // namespace

// Set up as the trajex command sets itself up: its large buffers on huge pages.
int main(int argc, char** argv) {
  restartWithHugePages(argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
