// trajex-gui speed under Xvfb (scripts/bench starts one). Goals: playback of two characters at
// ≥ 60 frames per second in a 1280x720 3D view (frames shown over 10 s of playback), a
// 3.6 MB AMC take (CMU 86_01) from "open" to its first frame on screen in under 0.5 s and from
// the start of a trajex-gui process opening it in under 1 s, and no edit of that take holding
// the UI thread for more than 50 ms.

#include <benchmark/benchmark.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QProcess>
#include <QTest>
#include <QTimer>
#include <QUndoStack>
#include <algorithm>
#include <filesystem>
#include <functional>

#include "main_window.h"
#include "memory_reuse.h"
#include "surface_format.h"
#include "trajex/body/body_builder.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/retarget.h"
#include "trajex/segmentation/segment_take.h"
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
    return index;
  };
  const int adult = add(walk.skeleton, walk.motion, 0);
  const int kid = add(child.skeleton, child.motion, -14);
  if (state.range(0)) {
    // With bodies (render --show body, View ▸ Show bodies): goal 60 frames per second too.
    scene.addBody(adult, std::make_shared<const core::BodyMesh>(body::buildBody(walk.skeleton)));
    body::BodyShape six;
    six.ageYears = 6;
    scene.addBody(kid,
                  std::make_shared<const core::BodyMesh>(body::buildBody(child.skeleton, six)));
  }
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
BENCHMARK(BM_Playback2Characters1280x720)
    ->Arg(0)
    ->Arg(1)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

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
// see-through over it; with `bodies`, View ▸ Show bodies on (goal: 60 frames per second).
void playInTheMainWindow(benchmark::State& state, bool exaggerated, bool bodies = false) {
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
    window.setShowBodies(bodies);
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
BENCHMARK_CAPTURE(playInTheMainWindow, Bodies, false, true)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

// CMU 86_01's AMC, or empty with the benchmark skipped when the shared takes are not there.
std::string take86_01(benchmark::State& state) {
  const std::string amc = dataDir() + "/asf-amc/86/86_01.amc";
  if (std::filesystem::exists(amc)) return amc;
  state.SkipWithError("CMU 86_01 not found (set TRAJEX_DATA_DIR)");
  return "";
}

void BM_Open86_01ToFirstFrame(benchmark::State& state) {
  const std::string amc = take86_01(state);
  if (amc.empty()) return;
  for (auto _ : state) {
    gui::MainWindow window;
    if (!showMainWindow(window, {1280, 720}, state)) return;
    QApplication::processEvents();
    QElapsedTimer clock;
    clock.start();
    // Until the built scene has been painted once (the first paint with a scene in the view:
    // the scene is made after the build arrives, and the plots later still).
    bool shown = false;
    const auto connection = QObject::connect(&window.view3d().vtk(), &gui::VtkBridge::painted,
                                             [&] { shown = shown || window.sceneView(); });
    window.openFile(QString::fromStdString(amc));
    while (!shown) QApplication::processEvents(QEventLoop::AllEvents, 2);
    QObject::disconnect(connection);
    state.SetIterationTime(static_cast<double>(clock.nsecsElapsed()) / 1e9);
  }
}
BENCHMARK(BM_Open86_01ToFirstFrame)->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);

// What a user waits for who runs `trajex-gui 86_01.amc`: from starting the process (loading
// its libraries, Qt, the window, the GL context, reading and building the take) until its
// first frame is on screen, as the program itself reports with --exit-after-first-frame.
void BM_Launch86_01ToFirstFrame(benchmark::State& state) {
  const std::string amc = take86_01(state);
  if (amc.empty()) return;
  for (auto _ : state) {
    QProcess process;
    process.setProcessChannelMode(QProcess::ForwardedErrorChannel);
    QElapsedTimer clock;
    clock.start();
    process.start(TRAJEX_GUI_EXE, {"--exit-after-first-frame", QString::fromStdString(amc)});
    if (!process.waitForFinished(60000) || process.exitCode() != 0 ||
        !process.readAllStandardOutput().contains("first frame")) {
      state.SkipWithError("trajex-gui did not show the first frame");
      return;
    }
    state.SetIterationTime(static_cast<double>(clock.nsecsElapsed()) / 1e9);
  }
}
BENCHMARK(BM_Launch86_01ToFirstFrame)
    ->UseManualTime()
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond);

// The UI thread's longest stall: the largest gap between the ticks of a 1 ms timer on it (a tick
// that cannot run on time means the event loop was busy: no input, no paint). Measured from
// reset() on, the time since the last tick included.
class StallWatch {
 public:
  StallWatch() {
    clock_.start();
    timer_.setTimerType(Qt::PreciseTimer);
    timer_.setInterval(1);
    QObject::connect(&timer_, &QTimer::timeout, [this] { tick(); });
    timer_.start();
  }
  void reset() {
    last_ = clock_.nsecsElapsed();
    longest_ = 0;
  }
  double longestMs() const {
    return static_cast<double>(std::max(longest_, clock_.nsecsElapsed() - last_)) / 1e6;
  }

 private:
  void tick() {
    const qint64 now = clock_.nsecsElapsed();
    longest_ = std::max(longest_, now - last_);
    last_ = now;
  }
  QElapsedTimer clock_;
  QTimer timer_;
  qint64 last_ = 0, longest_ = 0;
};

// Runs the event loop (not a polling loop: the watch's ticks and the window's events are all
// that run) until `done` holds, checked every 5 ms, then `linger` ms more so that whatever the
// result's arrival schedules (paints, deferred layout) is measured too. Returns the ms until
// `done` held, or -1 after `timeoutMs`.
double runUntil(const std::function<bool()>& done, int linger = 300, int timeoutMs = 120000) {
  QElapsedTimer clock;
  clock.start();
  QEventLoop loop;
  double reached = -1;
  QTimer check;
  check.setInterval(5);
  QObject::connect(&check, &QTimer::timeout, [&] {
    if (reached < 0 && done()) {
      reached = static_cast<double>(clock.nsecsElapsed()) / 1e6;
      QTimer::singleShot(linger, &loop, &QEventLoop::quit);
    } else if (reached < 0 && clock.elapsed() > timeoutMs) {
      loop.quit();
    }
  });
  check.start();
  loop.exec();
  return reached;
}

// Every edit a user makes on CMU 86_01 (4,579 frames), in the main window on screen (the drag
// of an end-point handle as the targets it sets when let go): the
// longest time the UI thread was unavailable from the edit until its result was drawn (the
// session idle and the 3D view painted since), per edit, in ms (goal: under 50), how long the
// whole result took to arrive, and how long until the 3D view first showed a result (a filter
// edit's preview; goal: under 200 ms; undo and redo: under 100 ms).
void BM_EditStalls86_01(benchmark::State& state) {
  const std::string amc = take86_01(state);
  if (amc.empty()) return;
  for (auto _ : state) {
    gui::MainWindow window;
    if (!showMainWindow(window, {1600, 1000}, state)) return;
    QTest::qWait(200);
    StallWatch watch;
    double worst = 0;
    // `rebuilds`: the edit changes the scene, so its result is on screen once the 3D view has
    // painted again; segment edits are done when the session is idle.
    auto edit = [&](const std::string& name, bool rebuilds, const std::function<void()>& f) {
      runUntil([] { return true; }, 200);  // what earlier edits left behind, unmeasured
      const int painted = window.view3d().framesPainted();
      // The first result on screen: the 3D view painted after the first build arrived (a
      // preview of the frames around the one shown, for a filter edit).
      QElapsedTimer clock;
      double firstShownMs = -1;
      bool arrived = false;
      const auto onBuilt =
          QObject::connect(&window.session(), &gui::Session::built, [&] { arrived = true; });
      const auto onPaint = QObject::connect(&window.view3d().vtk(), &gui::VtkBridge::painted, [&] {
        if (arrived && firstShownMs < 0)
          firstShownMs = static_cast<double>(clock.nsecsElapsed()) / 1e6;
      });
      watch.reset();
      clock.start();
      f();
      const double ms = runUntil([&] {
        return !window.session().busy() && (!rebuilds || window.view3d().framesPainted() > painted);
      });
      QObject::disconnect(onBuilt);
      QObject::disconnect(onPaint);
      const double stall = watch.longestMs();
      worst = std::max(worst, stall);
      state.counters["stall_ms_" + name] = stall;
      state.counters["result_ms_" + name] = ms;
      if (rebuilds) state.counters["shown_ms_" + name] = firstShownMs;
    };
    edit("open", true, [&] { window.openFile(QString::fromStdString(amc)); });
    edit("segment", false, [&] {
      const segmentation::CutOptions defaults;  // and the default method, the table's first
      window.runSegmentation(
          QString::fromUtf8(
              core::choiceRow(segmentation::SegmentRequest{}.method).name.data(),
              static_cast<qsizetype>(
                  core::choiceRow(segmentation::SegmentRequest{}.method).name.size())),
          defaults.minSegmentS, defaults.threshold);
    });
    edit("rename", false, [&] { window.renameSegment(0, "walk"); });
    edit("merge", false, [&] { window.mergeSegmentWithNext(0); });
    window.seek(2000);
    edit("exaggerate", true, [&] { window.setExaggeration("cartoon", 0.1, 0, true); });
    edit("stretch", true, [&] { window.setStretch({"rwrist"}, 1000, 1400, 2); });
    // A drag of the wrist's handle, let go at its end frame: the end point moved 20 cm out and
    // up, as its targets.
    window.seek(1400);
    const gui::Build& stretched = *window.session().build();
    const int wrist = *stretched.primary.skeleton.find("rwrist");
    const Eigen::Vector3d dragged =
        stretched.characters[0].positions.position(wrist, 1400) + Eigen::Vector3d(2.5, 2, 0);
    edit("drag", true, [&] { window.setTargets({{"rwrist", dragged}}, 1000, 1400); });
    window.seek(2000);
    edit("add_child", true, [&] { window.addChild(6, "sync"); });
    edit("place", true, [&] { window.placeCharacter(1, 0, -30, 20, 0.5); });
    edit("undo", true, [&] { window.undoStack().undo(); });
    edit("redo", true, [&] { window.undoStack().redo(); });
    // Undo of an edit that solved IK: the placement and then the child's retargeting undone,
    // back to the dragged end point's result.
    edit("undo_ik", true, [&] {
      window.undoStack().undo();
      window.undoStack().undo();
    });
    edit("redo_ik", true, [&] {
      window.undoStack().redo();
      window.undoStack().redo();
    });
    state.counters["stall_ms_max"] = worst;
    window.undoStack().setClean();
  }
}
BENCHMARK(BM_EditStalls86_01)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

int main(int argc, char** argv) {
  gui::keepFreedMemoryForReuse();  // as trajex-gui does
  QSurfaceFormat::setDefaultFormat(gui::vtkSurfaceFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName("trajex-bench");
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
