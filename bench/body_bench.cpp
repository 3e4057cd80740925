// Bodies: building one from a skeleton (goal ≤ 0.2 s) and skinning two 10,000-vertex bodies per
// frame (goal ≤ 1 ms on one core), on the bundled walk's skeleton; surface exaggeration of a
// 10,000-vertex body over CMU 86_01, 4,579 frames (goal ≤ 2 s), on one and two threads.

#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include <cstdlib>

#include "trajex/body/body_builder.h"
#include "trajex/core/huge_pages.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/surface_filter.h"

namespace {

using namespace trajex;

const core::io::Take& walk() {
  static const core::io::Take take = core::io::readTake(TRAJEX_DEMO_CLIP);
  return take;
}

void BM_BuildBody(benchmark::State& state) {
  int triangles = 0;
  for (auto _ : state) {
    const core::BodyMesh mesh = body::buildBody(walk().skeleton);
    triangles = mesh.triangleCount();
    benchmark::DoNotOptimize(mesh.vertices.data());
  }
  state.counters["triangles"] = triangles;
}
BENCHMARK(BM_BuildBody)->Unit(benchmark::kMillisecond);

// Two bodies of 10,000 vertices each (20,000 triangles) posed from the walk's positions, frame
// after frame: the poses read from the positions and the skinning, as a view does per frame.
void BM_SkinTwoBodies(benchmark::State& state) {
  const auto method = static_cast<core::Skinning>(state.range(0));
  // The built body (about 6,000 vertices) repeated to 10,000: the same work per vertex.
  core::BodyMesh mesh = body::buildBody(walk().skeleton);
  const core::BodyMesh built = mesh;
  for (int v = 0; mesh.vertexCount() < 10000; v = (v + 1) % built.vertexCount()) {
    mesh.vertices.push_back(built.vertices[v]);
    mesh.normals.push_back(built.normals[v]);
    mesh.joints.push_back(built.joints[v]);
    mesh.weights.push_back(built.weights[v]);
  }
  const core::Trajectories positions = core::jointPositions(walk().skeleton, walk().motion);
  std::vector<Eigen::Vector3f> p(mesh.vertexCount()), n(mesh.vertexCount());
  int frame = 0;
  for (auto _ : state) {
    for (int body = 0; body < 2; ++body) {
      const auto poses = core::posesFromPositions(mesh, positions, frame);
      core::skin(mesh, poses, method, p, n);
      benchmark::DoNotOptimize(p.data());
    }
    frame = (frame + 1) % positions.frameCount();
  }
  state.counters["vertices"] = 2.0 * mesh.vertexCount();
  state.SetLabel(std::string(core::choiceName(method)));
}
BENCHMARK(BM_SkinTwoBodies)
    ->Arg(static_cast<int>(core::Skinning::DualQuaternion))
    ->Arg(static_cast<int>(core::Skinning::Linear))
    ->Unit(benchmark::kMicrosecond);

// The body skinned on every frame of 86_01 and its vertex trajectories filtered (cartoon, σ 0.1 s,
// A = σ²), each frame's volume and facing checked: `trajex exaggerate --surface` less the files.
void BM_SurfaceExaggeration(benchmark::State& state) {
  const char* env = std::getenv("TRAJEX_DATA_DIR");
  const std::string dir = env ? env : TRAJEX_DEFAULT_DATA_DIR;
  core::io::Take take;
  try {
    take = core::io::readTake(dir + "/asf-amc/86/86_01.amc");
  } catch (const std::exception& e) {
    state.SkipWithError("CMU 86_01 not found (set TRAJEX_DATA_DIR)");
    return;
  }
  // The body at the contouring's full resolution (about 8,400 vertices), and a copy of its first
  // vertices with the triangles among them up to 10,000 vertices: the same work per vertex and
  // per triangle as a body of that size.
  body::BodyShape shape;
  shape.targetTriangles = 1 << 20;
  core::BodyMesh mesh = body::buildBody(take.skeleton, shape);
  const core::BodyMesh built = mesh;
  const int extra = 10000 - built.vertexCount();
  for (int v = 0; v < extra; ++v) {
    mesh.vertices.push_back(built.vertices[v]);
    mesh.normals.push_back(built.normals[v]);
    mesh.joints.push_back(built.joints[v]);
    mesh.weights.push_back(built.weights[v]);
  }
  for (const auto& t : built.triangles)
    if (t[0] < extra && t[1] < extra && t[2] < extra)
      mesh.triangles.push_back(
          {t[0] + built.vertexCount(), t[1] + built.vertexCount(), t[2] + built.vertexCount()});
  const core::Trajectories positions = core::jointPositions(take.skeleton, take.motion);
  core::SurfaceFilterOptions options;
  options.params.fps = take.motion.fps();
  options.keepVolume = state.range(1) != 0;
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  for (auto _ : state)
    arena.execute([&] {
      const core::SurfaceSequence out =
          core::filterSurface(mesh, core::skinSequence(mesh, positions), options);
      benchmark::DoNotOptimize(out.positions.data());
    });
  state.counters["vertices"] = mesh.vertexCount();
  state.counters["triangles"] = mesh.triangleCount();
  state.counters["frames"] = positions.frameCount();
  state.counters["threads"] = static_cast<double>(state.range(0));
  state.SetLabel(options.keepVolume ? "keep volume" : "");
}
BENCHMARK(BM_SurfaceExaggeration)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

}  // namespace

// As trajex itself runs: large buffers on huge pages (trajex/core/huge_pages.h).
int main(int argc, char** argv) {
  core::restartWithHugePages(argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
