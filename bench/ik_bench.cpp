// IK throughput on the bundled 31-joint walk: full-body targets from the cartoon filter, frames
// solved per second with 1 and 2 threads. Goal: >= 20,000 frames/s on one core. And IK on deep
// chains, whose cost per frame must stay linear in the joints.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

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
  // The fit, to compare solvers by: the worst joint's RMS and largest miss (file units).
  double rms = 0, largest = 0;
  for (double v : report.trackingRms) rms = std::max(rms, v);
  for (double v : report.trackingMax) largest = std::max(largest, v);
  state.counters["tracking_rms"] = rms;
  state.counters["tracking_max"] = largest;
}
BENCHMARK(BM_IkFullBody)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// A straight chain of `depth` joints with a smooth wave along it; targets are the wave a few
// frames on. Solved with the Auto choice (dense up to kDenseIkUnknowns, iterative above) and
// both solvers forced: the iterative solver's time per frame must grow linearly with the
// depth (Google Benchmark fits the complexity and prints it), the dense one's with its cube.
void BM_IkChain(benchmark::State& state) {
  const int depth = static_cast<int>(state.range(0));
  std::vector<Joint> joints;
  for (int i = 0; i < depth; ++i) {
    Joint j;
    j.name = "j";
    j.name += std::to_string(i);
    j.parent = i - 1;
    j.offset = i == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0, 1, 0);
    if (i == 0) j.channels = {Channel::Xposition, Channel::Yposition, Channel::Zposition};
    j.channels.insert(j.channels.end(),
                      {Channel::Zrotation, Channel::Yrotation, Channel::Xrotation});
    joints.push_back(j);
  }
  joints.back().endSite = Eigen::Vector3d(0, 1, 0);
  const Skeleton s(joints, {}, AngleUnit::Degrees);
  const int frames = 20;
  std::vector<Eigen::Quaterniond> rotations(static_cast<std::size_t>(depth) * frames);
  std::vector<Eigen::Vector3d> translations(rotations.size());
  for (int j = 0; j < depth; ++j)
    for (int f = 0; f < frames; ++f) {
      rotations[static_cast<std::size_t>(j) * frames + f] = Eigen::Quaterniond(
          Eigen::AngleAxisd(0.02 * std::sin(0.05 * j + 0.3 * f), Eigen::Vector3d::UnitZ()));
      translations[static_cast<std::size_t>(j) * frames + f] = s.joint(j).offset;
    }
  const Motion m = Motion::fromPose(s, 1.0 / 60, rotations, translations);
  const Trajectories p = jointPositions(s, m);
  Trajectories targets = p;
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < depth; ++j)
      targets.setPosition(j, f, p.position(j, std::min(frames - 1, f + 3)));
  IkOptions options;
  options.threads = 1;
  options.linearSolver = static_cast<IkLinearSolver>(state.range(1));
  for (auto _ : state) {
    IkResult r = solveIk(s, m, targets, options);
    benchmark::DoNotOptimize(r.motion.channels().data());
  }
  state.SetComplexityN(depth);
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * frames, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_IkChain)
    ->ArgNames({"depth", "solver"})
    ->ArgsProduct({{64, 128, 256, 511}, {static_cast<int>(IkLinearSolver::Iterative)}})
    ->Complexity(benchmark::oN)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IkChain)
    ->Name("BM_IkChainDense")
    ->ArgNames({"depth", "solver"})
    ->ArgsProduct({{32, 64, 128}, {static_cast<int>(IkLinearSolver::Dense)}})
    ->Complexity(benchmark::oNCubed)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
