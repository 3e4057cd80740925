// Offscreen rendering speed (Mesa llvmpipe under Xvfb here; scripts/bench starts one).
// Goals: one 1280x720 frame of two characters with trajectories ≤ 30 ms (median after
// warm-up); a 10 s take to video at ≥ 30 frames rendered (and encoded) per second.

#include <benchmark/benchmark.h>

#include <filesystem>

#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/vis/display.h"
#include "trajex/vis/offscreen.h"
#include "trajex/vis/scene_view.h"

using namespace trajex;

namespace {

struct TwoWalkers {
  core::io::Take take = core::io::readTake(TRAJEX_DEMO_CLIP);
  vis::SceneView view;
  TwoWalkers() {
    const core::Trajectories p = core::jointPositions(take.skeleton, take.motion);
    core::Trajectories beside = p;  // 70 % as tall, 0.8 m to the side
    for (int f = 0; f < p.frameCount(); ++f)
      for (int j = 0; j < p.jointCount(); ++j) {
        const Eigen::Vector3d q = p.position(j, f);
        beside.setPosition(j, f, {q.x(), 0.7 * q.y(), q.z() - 14});
      }
    for (const core::Trajectories* t : {&p, static_cast<const core::Trajectories*>(&beside)}) {
      vis::CharacterInput c;
      c.parents.assign(take.skeleton.parents().begin(), take.skeleton.parents().end());
      c.positions = *t;
      const int index = view.addCharacter(c);
      for (const char* j : {"LeftWrist", "RightWrist", "LeftAnkle", "RightAnkle"})
        view.addTrajectory(index, *take.skeleton.find(j), *t, 0, t->frameCount() - 1,
                           vis::TrajectoryStyle::Modified);
    }
  }
};

bool haveDisplay(benchmark::State& state) {
  try {
    vis::requireDisplay("scripts/bench");
    return true;
  } catch (const vis::NoDisplayError& e) {
    state.SkipWithError(e.what());
    return false;
  }
}

void BM_RenderFrame1280x720(benchmark::State& state) {
  if (!haveDisplay(state)) return;
  TwoWalkers scene;
  vis::OffscreenWindow window(1280, 720);
  window.show(scene.view.renderer());
  scene.view.frameCamera(0, scene.view.frameCount() - 1, window.aspect());
  int frame = 0;
  for (int i = 0; i < 10; ++i) window.capture();  // warm-up: shaders, buffers
  for (auto _ : state) {
    scene.view.setFrame(frame++ % scene.view.frameCount());
    benchmark::DoNotOptimize(window.capture().get());
  }
}
// Five runs of 100 frames; the median is reported with the mean.
BENCHMARK(BM_RenderFrame1280x720)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(100)
    ->Repetitions(5);  // (ReportAggregatesOnly trips a check in Debian's libbenchmark 1.7)

// 10 s of video at 30 fps (300 frames) from the walk looped, rendered and Theora-encoded.
void BM_Video10s(benchmark::State& state) {
  if (!haveDisplay(state)) return;
  TwoWalkers scene;
  vis::OffscreenWindow window(1280, 720);
  window.show(scene.view.renderer());
  scene.view.frameCamera(0, scene.view.frameCount() - 1, window.aspect());
  const std::string path =
      (std::filesystem::temp_directory_path() / "trajex_bench_video.ogv").string();
  const int frames = 300;
  for (auto _ : state) {
    vis::VideoWriter writer(path, 30);
    for (int i = 0; i < frames; ++i) {
      scene.view.setFrame((i * 4) % scene.view.frameCount());  // 120 fps take, 30 fps video
      writer.add(window.capture());
    }
    writer.finish();
  }
  // Frames rendered and encoded per second of wall time (the encoder runs on its own thread).
  state.counters["frames_per_s"] = benchmark::Counter(
      frames * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  std::filesystem::remove(path);
}
BENCHMARK(BM_Video10s)->Unit(benchmark::kSecond)->Iterations(2)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
