// trajex-gui speed under Xvfb (scripts/bench starts one). Goals: playback of two characters at
// ≥ 60 frames per second in a 1280x720 3D view (frames shown over 10 s of playback), and a
// 3.6 MB AMC take (CMU 86_01) from "open" to its first frame on screen in under 0.5 s.

#include <benchmark/benchmark.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QTest>
#include <QUndoStack>
#include <filesystem>

#include "main_window.h"
#include "surface_format.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/retarget.h"
#include "trajex/vis/scene_view.h"
#include "vtk_view_widget.h"

using namespace trajex;

namespace {

std::string dataDir() {
  const char* env = std::getenv("TRAJEX_DATA_DIR");
  return env ? env : TRAJEX_DEFAULT_DATA_DIR;
}

void BM_Playback2Characters1280x720(benchmark::State& state) {
  // The walk and a synchronised 6-year-old beside it, as the Characters panel makes them.
  const core::io::Take walk = core::io::readTake(TRAJEX_DEMO_CLIP);
  const core::RetargetResult child =
      core::retargetToProportions(walk.skeleton, walk.motion, core::childProportions(6));
  gui::VtkViewWidget view(true, gui::VtkSurface::NativeWindow);
  view.resize(1280, 720);
  view.show();
  if (!QTest::qWaitForWindowExposed(&view)) {
    state.SkipWithError("the view was not shown");
    return;
  }
  vis::SceneView scene;
  auto add = [&](const core::Skeleton& s, const core::Motion& m, double dz) {
    vis::CharacterInput c;
    c.parents.assign(s.parents().begin(), s.parents().end());
    c.positions = core::jointPositions(s, m);
    for (int f = 0; f < c.positions.frameCount(); ++f)
      for (int j = 0; j < c.positions.jointCount(); ++j)
        c.positions.setPosition(j, f, c.positions.position(j, f) + Eigen::Vector3d(0, 0, dz));
    const int index = scene.addCharacter(c);
    scene.addTrajectory(index, c.positions.jointCount() - 1, c.positions, 0,
                        c.positions.frameCount() - 1, vis::TrajectoryStyle::Modified);
  };
  add(walk.skeleton, walk.motion, 0);
  add(child.skeleton, child.motion, -14);
  view.setRenderer(scene.renderer());
  scene.frameCamera(0, scene.frameCount() - 1, 1280.0 / 720.0);
  std::vector<double> frameMs;
  for (auto _ : state) {
    QElapsedTimer clock;
    clock.start();
    const int start = view.framesPainted();
    int frame = 0;
    while (clock.elapsed() < 10000) {
      scene.setFrame(frame++ % scene.frameCount());
      view.requestPaint();
      const int before = view.framesPainted();
      while (view.framesPainted() == before) QApplication::processEvents(QEventLoop::AllEvents, 5);
      frameMs.push_back(view.lastRenderMs());
    }
    const double seconds = static_cast<double>(clock.nsecsElapsed()) / 1e9;
    state.SetIterationTime(seconds);
    state.counters["frames_per_s"] = (view.framesPainted() - start) / seconds;
  }
  std::sort(frameMs.begin(), frameMs.end());
  state.counters["render_ms_median"] = frameMs.empty() ? 0 : frameMs[frameMs.size() / 2];
}
BENCHMARK(BM_Playback2Characters1280x720)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

// A main window of `size` on screen, errors kept out of dialogs.
bool showMainWindow(gui::MainWindow& window, QSize size, benchmark::State& state) {
  window.setQuiet(true);
  window.resize(size);
  window.show();
  if (QTest::qWaitForWindowExposed(&window)) return true;
  state.SkipWithError("the window was not shown");
  return false;
}

// The whole window playing: the walk and a child, the 3D view, the timeline and a plot dock;
// with `exaggerated`, the walk cartoon-filtered with planted feet, its original drawn
// see-through over it.
void playInTheMainWindow(benchmark::State& state, bool exaggerated) {
  for (auto _ : state) {
    gui::MainWindow window;
    if (!showMainWindow(window, {1600, 1000}, state)) return;
    window.openFile(TRAJEX_DEMO_CLIP);
    window.session().waitForBuild();
    if (exaggerated) {
      window.setExaggeration("cartoon", 0.1, 0, true);
      window.session().waitForBuild();
    }
    window.addChild(6, "sync");
    window.session().waitForBuild();
    QApplication::processEvents();
    // Grown so the 3D view in it is 1280x720, as in the standalone benchmark.
    window.resize(window.size() - window.view3d().size() + QSize(1280, 720));
    QTest::qWait(200);
    const int start = window.view3d().framesPainted();
    QElapsedTimer clock;
    clock.start();
    window.play(true);
    while (clock.elapsed() < 10000) QApplication::processEvents(QEventLoop::AllEvents, 5);
    window.play(false);
    const double seconds = static_cast<double>(clock.nsecsElapsed()) / 1e9;
    state.SetIterationTime(seconds);
    state.counters["frames_per_s"] = (window.view3d().framesPainted() - start) / seconds;
    state.counters["view_width"] = window.view3d().width();
    state.counters["view_height"] = window.view3d().height();
    window.undoStack().setClean();
  }
}
BENCHMARK_CAPTURE(playInTheMainWindow, Plain, false)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(playInTheMainWindow, Exaggerated, true)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

void BM_Open86_01ToFirstFrame(benchmark::State& state) {
  const std::string amc = dataDir() + "/asf-amc/86/86_01.amc";
  if (!std::filesystem::exists(amc)) {
    state.SkipWithError("CMU 86_01 not found (set TRAJEX_DATA_DIR)");
    return;
  }
  for (auto _ : state) {
    gui::MainWindow window;
    if (!showMainWindow(window, {1280, 720}, state)) return;
    QApplication::processEvents();
    QElapsedTimer clock;
    clock.start();
    window.openFile(QString::fromStdString(amc));
    // Until the built scene has been painted once.
    while (!window.session().build() || window.session().busy())
      QApplication::processEvents(QEventLoop::AllEvents, 2);
    const int painted = window.view3d().framesPainted();
    while (window.view3d().framesPainted() == painted)
      QApplication::processEvents(QEventLoop::AllEvents, 2);
    state.SetIterationTime(static_cast<double>(clock.nsecsElapsed()) / 1e9);
  }
}
BENCHMARK(BM_Open86_01ToFirstFrame)->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(gui::vtkSurfaceFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName("trajex-bench");
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
