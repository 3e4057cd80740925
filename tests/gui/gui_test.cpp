// trajex-gui under Xvfb: real takes opened, the exaggeration changed and the plots following,
// a child added, segments made, edited, exported and undone, a screenshot compared with its
// baseline, and a scripted session of many actions with no Qt or VTK warning.

#include <gtest/gtest.h>
#include <vtkAxis.h>
#include <vtkCamera.h>
#include <vtkChartXY.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkRenderer.h>

#include <QAbstractButton>
#include <QApplication>
#include <QCheckBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFile>
#include <QFileDialog>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QSlider>
#include <QStatusBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QUndoStack>
#include <QWindow>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>

#include "gltf_reader.h"
#include "main_window.h"
#include "surface_format.h"
#include "test_data.h"
#include "timeline_strip.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/vis/chart_view.h"
#include "trajex/vis/image_compare.h"
#include "trajex/vis/offscreen.h"
#include "trajex/vis/palette.h"
#include "trajex/vis/scene_view.h"
#include "vtk_view_widget.h"

namespace {

namespace fs = std::filesystem;
using trajex::gui::Build;
using trajex::gui::BuiltCharacter;
using trajex::gui::MainWindow;
using trajex::gui::VtkSurface;

// Every Qt and VTK warning, so a session can assert there were none.
std::vector<std::string>& warnings() {
  static std::vector<std::string> w;
  return w;
}

void messageHandler(QtMsgType type, const QMessageLogContext&, const QString& message) {
  if (type != QtDebugMsg && type != QtInfoMsg) warnings().push_back("Qt: " + message.toStdString());
}

class CapturingOutputWindow : public vtkOutputWindow {
 public:
  static CapturingOutputWindow* New();
  vtkTypeMacro(CapturingOutputWindow, vtkOutputWindow) void DisplayText(const char* text) override {
    warnings().push_back(std::string("VTK: ") + text);
  }
};
vtkStandardNewMacro(CapturingOutputWindow);

std::string dataDir() {
  const char* env = std::getenv("TRAJEX_DATA_DIR");
  return env ? env : TRAJEX_DEFAULT_DATA_DIR;
}

// The push button a user reads as `text`, or nullptr.
QPushButton* buttonLabelled(QWidget* window, const QString& text) {
  for (QPushButton* b : window->findChildren<QPushButton*>())
    if (b->text() == text) return b;
  return nullptr;
}

class Gui : public ::testing::Test {
 protected:
  void SetUp() override {
    TRAJEX_REQUIRE_REAL_DATA(found);
    (void)found;
    warnings().clear();
    window = std::make_unique<MainWindow>(surface());
    window->setQuiet(true);  // errors go to lastError() instead of a modal dialog
    window->resize(1280, 720);
    window->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(window.get()));
    window->activateWindow();  // shortcuts go to the active window
    (void)QTest::qWaitForWindowActive(window.get());
  }
  void TearDown() override {
    if (window) window->undoStack().setClean();
    window.reset();
  }
  void open(const std::string& relative) {
    ASSERT_TRUE(window->openFile(QString::fromStdString(dataDir() + "/" + relative)))
        << window->lastError().toStdString();
    settle();
  }
  // Lets the worker finish and the views paint.
  // Lets the worker finish, the UI steps after it run and the views paint: on a loaded machine
  // that takes longer than any fixed wait.
  void settle() {
    window->session().waitForBuild();
    QElapsedTimer clock;
    clock.start();
    while (!window->settled() && clock.elapsed() < 30000) {
      window->session().waitForBuild();
      QTest::qWait(10);
    }
    EXPECT_TRUE(window->settled()) << "still busy after 30 s";
    for (int i = 0; i < 5; ++i) {
      QApplication::processEvents();
      QTest::qWait(20);
    }
  }
  virtual VtkSurface surface() const { return VtkSurface::NativeWindow; }
  // Where the 3D view takes mouse and keyboard input: its native window or its GL widget.
  QObject* view3dInput() {
    auto& v = window->view3d();
    return v.nativeWindow() ? static_cast<QObject*>(v.nativeWindow()) : v.glWidget();
  }
  void clickView3d(QPoint at) {
    auto& v = window->view3d();
    if (QWindow* w = v.nativeWindow())
      QTest::mouseClick(w, Qt::LeftButton, {}, at);
    else
      QTest::mouseClick(v.glWidget(), Qt::LeftButton, {}, at);
  }
  // A left-button drag across the 3D view, in steps.
  void dragView3d(QPoint from, QPoint to) {
    auto drag = [&](auto* target) {
      QTest::mousePress(target, Qt::LeftButton, {}, from);
      for (int i = 1; i <= 5; ++i) QTest::mouseMove(target, from + (to - from) * i / 5);
      QTest::mouseRelease(target, Qt::LeftButton, {}, to);
    };
    auto& v = window->view3d();
    if (QWindow* w = v.nativeWindow())
      drag(w);
    else
      drag(v.glWidget());
  }
  void keyView3d(Qt::Key key) {
    auto& v = window->view3d();
    if (QWindow* w = v.nativeWindow())
      QTest::keyClick(w, key);
    else
      QTest::keyClick(v.glWidget(), key);
  }
  void showsATakeAndPicksAJoint();
  // Every build the session shows (previews, then the whole one) while `edit` is made and
  // settles.
  std::vector<std::shared_ptr<const trajex::gui::Build>> buildsShownBy(
      const std::function<void()>& edit) {
    std::vector<std::shared_ptr<const trajex::gui::Build>> shown;
    const auto watching = QObject::connect(&window->session(), &trajex::gui::Session::built, [&] {
      shown.push_back(window->session().sharedBuild());
    });
    edit();
    settle();
    QObject::disconnect(watching);
    return shown;
  }
  // Makes `edit` and runs `atPreview` once its first preview is on screen, on the next turn of
  // the event loop as a menu action would, with events flowing until it has run (settle()
  // would wait on the build and let it finish first); then settles. False when no preview came.
  bool atFirstPreview(const std::function<void()>& edit, const std::function<void()>& atPreview) {
    bool previewed = false, ran = false;
    const auto watching = QObject::connect(&window->session(), &trajex::gui::Session::built, [&] {
      if (previewed || !window->session().build()->preview) return;
      previewed = true;
      QTimer::singleShot(0, window.get(), [&] {
        atPreview();
        ran = true;
      });
    });
    edit();
    QElapsedTimer clock;
    clock.start();
    while (!ran && clock.elapsed() < 20000) QTest::qWait(2);
    settle();
    QObject::disconnect(watching);
    return ran;
  }
  int characters() const { return static_cast<int>(window->session().build()->characters.size()); }

  std::unique_ptr<MainWindow> window;
  QTemporaryDir tmp;
};

// The same window with its views drawn as QOpenGLWidgets (`trajex-gui --widget-views`).
class GuiWidgetViews : public Gui {
 protected:
  VtkSurface surface() const override { return VtkSurface::Widget; }
};

void Gui::showsATakeAndPicksAJoint() {
  open("asf-amc/02/02_01.amc");
  ASSERT_NE(window->session().build(), nullptr);
  EXPECT_EQ(window->frameCount(), 343);
  // The 3D view shows the character: its head is drawn in its colour where it projects.
  window->seek(100);
  settle();
  const QImage image = window->view3d().grabFramebuffer();
  ASSERT_FALSE(image.isNull());
  const auto& skeleton = window->session().build()->characters[0].take.skeleton;
  const Eigen::Vector2d head =
      window->sceneView()->toPixel(window->sceneView()->jointPosition(0, *skeleton.find("head")));
  const double dpr = window->view3d().devicePixelRatioF();
  const QColor c = image.pixelColor(static_cast<int>(head.x() / dpr),
                                    image.height() - 1 - static_cast<int>(head.y() / dpr));
  const auto colour = trajex::vis::characterColor(0);  // orange: red > green > blue
  EXPECT_GT(c.red(), c.blue() + 60) << c.name().toStdString();
  EXPECT_GT(colour[0], colour[2]);
  // Picking: a click on the head selects it.
  const QPoint headInView(static_cast<int>(head.x() / dpr),
                          window->view3d().height() - 1 - static_cast<int>(head.y() / dpr));
  clickView3d(headInView);
  EXPECT_EQ(window->selectedJoint().toStdString(), "head");
  // The window's shortcuts still work with the 3D view focused.
  ASSERT_TRUE(QTest::qWaitForWindowActive(window.get()));
  keyView3d(Qt::Key_Space);
  EXPECT_TRUE(window->playing());
  keyView3d(Qt::Key_Space);
  EXPECT_FALSE(window->playing());
  // The screenshot shows the 3D view, not a hole where its native window is.
  settle();
  const QImage shot = window->screenshot();
  const QPoint inShot = window->view3d().mapTo(window.get(), headInView) * shot.devicePixelRatio();
  const QColor s = shot.pixelColor(inShot);
  EXPECT_GT(s.red(), s.blue() + 60) << s.name().toStdString();
  // A left drag rotates the camera: the mouse reaches VTK's interactor through either surface.
  vtkCamera* camera = window->sceneView()->renderer()->GetActiveCamera();
  const Eigen::Vector3d eyeBefore(camera->GetPosition());
  dragView3d(QPoint(200, 200), QPoint(260, 200));
  EXPECT_GT((Eigen::Vector3d(camera->GetPosition()) - eyeBefore).norm(), 1e-3);
  EXPECT_TRUE(warnings().empty()) << warnings().front();
}

TEST_F(Gui, OpensARealTakeAndShowsIt) {
  showsATakeAndPicksAJoint();
}

TEST_F(GuiWidgetViews, OpensARealTakeAndShowsIt) {
  showsATakeAndPicksAJoint();
}

// Seeking moves each plot's playhead without rendering its chart again: the line is drawn
// over the chart's last frame, at the time's pixel.
void playheadFollowsWithoutRendering(MainWindow& window) {
  auto& view = window.plotView(MainWindow::TrajectoryPlot);
  const int rendered = view.vtk().framesRendered();
  const int painted = view.vtk().framesPainted();
  window.seek(200);
  for (int i = 0; i < 5; ++i) QTest::qWait(20);
  EXPECT_EQ(view.vtk().framesRendered(), rendered) << "the chart was rendered again";
  EXPECT_GT(view.vtk().framesPainted(), painted) << "the playhead did not move";
  const QImage image = view.grabFramebuffer();
  EXPECT_EQ(view.vtk().framesRendered(), rendered);
  const trajex::vis::ChartView& chart = *window.chart(MainWindow::TrajectoryPlot);
  const double t = 200 * window.session().build()->primary.motion.frameTime();
  const auto [x, y0] = chart.toScreen(t, chart.yMin());
  const double y1 = chart.toScreen(t, chart.yMax()).second;
  auto darkFraction = [&](int column) {
    int dark = 0, all = 0;
    for (int y = static_cast<int>(y0) + 2; y < static_cast<int>(y1) - 2; ++y, ++all) {
      const QColor c = image.pixelColor(column, image.height() - 1 - y);
      dark += c.red() < 60 && c.green() < 60 && c.blue() < 60;
    }
    return all > 0 ? static_cast<double>(dark) / all : 0.0;
  };
  ASSERT_GT(y1 - y0, 50) << "the plot area is " << y1 - y0 << " pixels high";
  EXPECT_GT(darkFraction(static_cast<int>(std::lround(x))), 0.9);
  EXPECT_LT(darkFraction(static_cast<int>(std::lround(x)) + 30), 0.5);
}

TEST_F(Gui, PlotPlayheadFollowsWithoutRenderingTheChart) {
  open("asf-amc/02/02_01.amc");
  playheadFollowsWithoutRendering(*window);
}

TEST_F(GuiWidgetViews, PlotPlayheadFollowsWithoutRenderingTheChart) {
  open("asf-amc/02/02_01.amc");
  playheadFollowsWithoutRendering(*window);
}

// Before any take, each plot shown draws a chart of its own once (its GL programs compiled
// before a take's first chart needs them), and shows nothing of it: the view stays blank.
TEST_F(Gui, PlotsShowNothingBeforeATake) {
  QTest::qWait(300);
  settle();
  auto& view = window->plotView(MainWindow::TrajectoryPlot);
  ASSERT_GT(view.vtk().framesPainted(), 1) << "painted empty, then once with the warm-up";
  const QImage image = view.grabFramebuffer().convertToFormat(QImage::Format_RGB32);
  ASSERT_FALSE(image.isNull());
  int other = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) other += image.pixel(x, y) != image.pixel(0, 0);
  EXPECT_EQ(other, 0) << "of " << image.width() * image.height() << " pixels";
}

TEST_F(Gui, BadFilesAreReportedWithFileAndLine) {
  const QString bad = tmp.filePath("bad.bvh");
  std::ofstream(bad.toStdString()) << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n";
  EXPECT_FALSE(window->openFile(bad));
  EXPECT_TRUE(window->lastError().contains("bad.bvh:4")) << window->lastError().toStdString();
}

// The floor stays under the characters through everything that rebuilds the 3D view while
// keeping its camera: selecting a joint (its trajectory is drawn), an exaggeration, its undo.
TEST_F(Gui, TheFloorStaysThroughRebuilds) {
  open("asf-amc/02/02_01.amc");
  ASSERT_TRUE(window->sceneView()->hasGround());
  window->selectJoint("lwrist");
  settle();
  EXPECT_TRUE(window->sceneView()->hasGround()) << "after selecting a joint";
  window->setExaggeration("cartoon", 0.05, 0, true);
  settle();
  EXPECT_TRUE(window->sceneView()->hasGround()) << "after an exaggeration";
  window->undoStack().undo();
  settle();
  EXPECT_TRUE(window->sceneView()->hasGround()) << "after its undo";
  EXPECT_TRUE(warnings().empty()) << warnings().front();
}

// View ▸ Show bodies draws each character with its body, in the view and in an exported image.
TEST_F(Gui, ShowBodiesDrawsTheCharactersWithBodies) {
  open("asf-amc/02/02_05.amc");
  window->setShowTrajectories(false);  // the selected joint's path is in the character's colour
  window->seek(300);
  settle();
  auto coloured = [](const QImage& image) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) {
        const QColor c = image.pixelColor(x, y);
        n += c.red() > c.blue() + 60;  // the character's orange, not the grey floor or sky
      }
    return n;
  };
  const int sticks = coloured(window->view3d().grabFramebuffer());
  EXPECT_FALSE(window->sceneView()->hasBody(0));
  window->setShowBodies(true);
  settle();
  ASSERT_TRUE(window->sceneView()->hasBody(0));
  const int bodies = coloured(window->view3d().grabFramebuffer());
  EXPECT_GT(bodies, 2.5 * sticks) << sticks << " pixels of sticks, " << bodies << " of the body";
  const QString path = tmp.filePath("bodies.png");
  ASSERT_TRUE(window->exportViewPng(path)) << window->lastError().toStdString();
  EXPECT_GT(coloured(QImage(path)), 2.5 * sticks);
  // Kept across rebuilds, and gone when turned off.
  window->selectJoint("rwrist");
  settle();
  EXPECT_TRUE(window->sceneView()->hasBody(0));
  window->setShowBodies(false);
  settle();
  EXPECT_FALSE(window->sceneView()->hasBody(0));
  EXPECT_TRUE(warnings().empty()) << warnings().front();
}

// The Exaggerate panel's "Body surface": the filter squashes and stretches the first
// character's body itself (its skeleton as captured); the status bar reports the volume change.
TEST_F(Gui, TheBodySurfaceOptionExaggeratesTheBodyItself) {
  open("asf-amc/02/02_05.amc");
  window->setShowTrajectories(false);
  auto* surface = window->findChild<QCheckBox*>("surface");
  ASSERT_NE(surface, nullptr);
  // Ticked before there is anything to draw, the status bar says what is missing.
  surface->setChecked(true);
  settle();
  EXPECT_TRUE(window->statusBar()->currentMessage().contains("show the bodies"))
      << window->statusBar()->currentMessage().toStdString();
  window->setShowBodies(true);
  settle();
  EXPECT_TRUE(window->statusBar()->currentMessage().contains("apply a whole-take filter"))
      << window->statusBar()->currentMessage().toStdString();
  surface->setChecked(false);
  window->setExaggeration("cartoon", 0.1, 0.03, true);
  window->seek(310);
  settle();
  const QImage rigid = window->view3d().grabFramebuffer();
  surface->setChecked(true);
  settle();
  ASSERT_TRUE(window->sceneView()->hasBody(0));
  const QImage squashed = window->view3d().grabFramebuffer();
  EXPECT_TRUE(window->statusBar()->currentMessage().startsWith("Body surface: volume change"))
      << window->statusBar()->currentMessage().toStdString();
  // Exported as shown.
  const QString path = tmp.filePath("surface.png");
  ASSERT_TRUE(window->exportViewPng(path)) << window->lastError().toStdString();
  surface->setChecked(false);
  settle();
  const QImage again = window->view3d().grabFramebuffer();
  auto differing = [](const QImage& a, const QImage& b) {
    int n = 0;
    for (int y = 0; y < a.height(); ++y)
      for (int x = 0; x < a.width(); ++x) {
        const QColor p = a.pixelColor(x, y), q = b.pixelColor(x, y);
        n += std::abs(p.red() - q.red()) + std::abs(p.green() - q.green()) +
                 std::abs(p.blue() - q.blue()) >
             60;
      }
    return n;
  };
  const int changed = differing(rigid, squashed);
  EXPECT_GT(changed, 500) << "the surface-exaggerated body must look different";
  EXPECT_LT(differing(rigid, again), changed / 20)
      << "and turning it off brings the rigid one back";
  EXPECT_TRUE(warnings().empty()) << warnings().front();
}

// A click on the timeline's groove jumps to the frame under the mouse, as in Blender.
TEST_F(Gui, ClickingTheTimelineJumpsThere) {
  open("asf-amc/02/02_01.amc");
  auto* slider = window->findChild<QSlider*>();
  ASSERT_NE(slider, nullptr);
  ASSERT_EQ(window->frame(), 0);
  const QPoint at(slider->width() * 3 / 4, slider->height() / 2);
  QTest::mouseClick(slider, Qt::LeftButton, {}, at);
  settle();
  // 343 frames: about frame 256 (the handle's width makes it a few frames off the exact share).
  EXPECT_NEAR(window->frame(), 0.75 * (window->frameCount() - 1), 0.05 * window->frameCount());
  // A drag scrubs: pressed a quarter of the way along and let go half way, the frame is there.
  const QPointF quarter(slider->width() / 4.0, slider->height() / 2.0);
  const QPointF half(slider->width() / 2.0, slider->height() / 2.0);
  auto send = [&](QEvent::Type type, QPointF where, Qt::MouseButtons buttons) {
    QMouseEvent e(type, where, slider->mapToGlobal(where), Qt::LeftButton, buttons, {});
    QApplication::sendEvent(slider, &e);
  };
  send(QEvent::MouseButtonPress, quarter, Qt::LeftButton);
  settle();
  EXPECT_NEAR(window->frame(), 0.25 * (window->frameCount() - 1), 0.05 * window->frameCount());
  for (int i = 1; i <= 5; ++i)
    send(QEvent::MouseMove, quarter + (half - quarter) * i / 5, Qt::LeftButton);
  send(QEvent::MouseButtonRelease, half, Qt::NoButton);
  settle();
  EXPECT_NEAR(window->frame(), 0.5 * (window->frameCount() - 1), 0.05 * window->frameCount());
}

QAction* menuAction(MainWindow& window, const QString& text) {
  for (QAction* a : window.findChildren<QAction*>())
    if (a->text() == text) return a;
  return nullptr;
}

// The camera keys of Blender's 3D view: Home shows the whole take again after a zoom, F centres
// the selected joint at the current frame, and the follow toggle keeps a walking character where
// it stands in the view (without it, the walk leaves the frame).
TEST_F(Gui, HomeFramesTheTakeFFramesTheSelectionAndTheViewFollows) {
  open("asf-amc/02/02_01.amc");
  vtkCamera* camera = window->sceneView()->renderer()->GetActiveCamera();
  const Eigen::Vector3d framedEye(camera->GetPosition());
  camera->Dolly(4);
  window->view3d().requestPaint();
  ASSERT_GT((Eigen::Vector3d(camera->GetPosition()) - framedEye).norm(), 1);
  keyView3d(Qt::Key_Home);
  settle();
  camera = window->sceneView()->renderer()->GetActiveCamera();
  EXPECT_LT((Eigen::Vector3d(camera->GetPosition()) - framedEye).norm(), 1e-6 * framedEye.norm());

  const int head = *window->session().build()->characters[0].take.skeleton.find("head");
  auto pixelOf = [&](int joint) {
    return window->sceneView()->toPixel(window->sceneView()->jointPosition(0, joint));
  };
  const double dpr = window->view3d().devicePixelRatioF();
  const Eigen::Vector2d middle(0.5 * window->view3d().width() * dpr,
                               0.5 * window->view3d().height() * dpr);
  window->selectJoint("head");
  window->seek(300);
  settle();
  EXPECT_GT((pixelOf(head) - middle).norm(), 20) << "the head is already in the middle";
  keyView3d(Qt::Key_F);
  settle();
  EXPECT_LT((pixelOf(head) - middle).norm(), 2.0);
  // The numeric keypad's . does the same (Blender's other key for it).
  window->seek(100);  // the head walks out of the middle
  settle();
  EXPECT_GT((pixelOf(head) - middle).norm(), 20);
  if (QWindow* w = window->view3d().nativeWindow())
    QTest::keyClick(w, Qt::Key_Period, Qt::KeypadModifier);
  else
    QTest::keyClick(window->view3d().glWidget(), Qt::Key_Period, Qt::KeypadModifier);
  settle();
  EXPECT_LT((pixelOf(head) - middle).norm(), 2.0);

  // Without following, the walk from frame 0 to 300 crosses much of the view.
  window->seek(0);
  keyView3d(Qt::Key_Home);
  settle();
  const Eigen::Vector2d rootAt0 = pixelOf(0);
  window->seek(300);
  settle();
  EXPECT_GT((pixelOf(0) - rootAt0).norm(), 0.1 * window->view3d().width() * dpr);
  // Following, the root stays where it was on the floor (it bobs a little with each step).
  window->seek(0);
  settle();
  QAction* followAction = menuAction(*window, "F&ollow the character");
  ASSERT_NE(followAction, nullptr);
  followAction->setChecked(true);
  settle();
  const Eigen::Vector2d followedAt0 = pixelOf(0);
  for (int f = 30; f <= 300; f += 30) {
    window->seek(f);
    settle();
    EXPECT_LT(std::abs(pixelOf(0).x() - followedAt0.x()), 0.02 * window->view3d().width() * dpr)
        << "frame " << f;
  }
  followAction->setChecked(false);
  EXPECT_TRUE(warnings().empty()) << warnings().front();
}

// The View menu lists every dock and the timeline, so a closed one can be shown again; Help
// lists the keyboard shortcuts from the menus themselves.
TEST_F(Gui, ViewMenuRestoresClosedDocksAndHelpListsShortcuts) {
  open("asf-amc/02/02_01.amc");
  QMenu* view = nullptr;
  for (QAction* a : window->menuBar()->actions())
    if (a->text() == "&View") view = a->menu();
  ASSERT_NE(view, nullptr);
  const auto docks = window->findChildren<QDockWidget*>();
  ASSERT_GE(docks.size(), 8);
  for (QDockWidget* dock : docks) {
    SCOPED_TRACE(dock->windowTitle().toStdString());
    EXPECT_TRUE(view->actions().contains(dock->toggleViewAction()));
    dock->close();
    EXPECT_FALSE(dock->isVisible());
    dock->toggleViewAction()->trigger();
    EXPECT_TRUE(dock->isVisible());
  }
  const QString shortcuts = window->shortcutsText();
  for (const char* entry :
       {"Play / pause", "View all", "Frame selected", "Undo", "Step forward", "Home, R", "F, "})
    EXPECT_TRUE(shortcuts.contains(entry)) << entry;
  EXPECT_TRUE(shortcuts.contains("Space"));
  // Help ▸ Keyboard shortcuts shows them (the box closed as soon as it is up).
  QAction* help = menuAction(*window, "&Keyboard shortcuts");
  ASSERT_NE(help, nullptr);
  QString shown;
  QTimer closer;
  closer.setInterval(20);
  QObject::connect(&closer, &QTimer::timeout, [&] {
    for (QWidget* w : QApplication::topLevelWidgets())
      if (auto* box = qobject_cast<QMessageBox*>(w); box && box->isVisible()) {
        shown = box->text();
        box->done(0);
      }
  });
  closer.start();
  help->trigger();
  closer.stop();
  EXPECT_EQ(shown, shortcuts);
}

// A build that fails on its worker says what failed, with the file, not the wrapper's
// "std::exception", and the window survives it to the end: here the take's ASF moved away after
// the take was opened.
TEST_F(Gui, AFailedBuildSaysWhatFailed) {
  const QString amc = tmp.filePath("02_01.amc"), asf = tmp.filePath("02.asf");
  ASSERT_TRUE(QFile::copy(QString::fromStdString(dataDir() + "/asf-amc/02/02_01.amc"), amc));
  ASSERT_TRUE(QFile::copy(QString::fromStdString(dataDir() + "/asf-amc/02/02.asf"), asf));
  ASSERT_TRUE(window->openFile(amc)) << window->lastError().toStdString();
  settle();
  ASSERT_TRUE(QDir(tmp.path()).mkdir("away"));
  ASSERT_TRUE(QFile::rename(asf, tmp.filePath("away/02.asf")));
  window->setExaggeration("cartoon", 0.1, 0, true);
  settle();
  const std::string error = window->lastError().toStdString();
  EXPECT_NE(error.find("02_01.amc"), std::string::npos) << error;
  EXPECT_NE(error.find("no .asf file"), std::string::npos) << error;
  EXPECT_EQ(error.find("std::exception"), std::string::npos) << error;
}

// An AMC with no ASF beside it asks for its skeleton file (and opens with the one chosen); a
// cancelled dialog opens nothing and reports no error.
TEST_F(Gui, AnAmcWithoutItsAsfAsksForTheSkeleton) {
  ASSERT_TRUE(QDir(tmp.path()).mkdir("motion"));
  ASSERT_TRUE(QDir(tmp.path()).mkdir("skeletons"));
  const QString amc = tmp.filePath("motion/02_01.amc"), asf = tmp.filePath("skeletons/02.asf");
  ASSERT_TRUE(QFile::copy(QString::fromStdString(dataDir() + "/asf-amc/02/02_01.amc"), amc));
  ASSERT_TRUE(QFile::copy(QString::fromStdString(dataDir() + "/asf-amc/02/02.asf"), asf));
  // Answers the dialog once it is shown (polled: it opens inside openFile's modal loop) and
  // keeps its title.
  QString title;
  auto answer = [&](const QString& file) {
    title.clear();
    auto* poll = new QTimer(window.get());
    poll->setInterval(50);
    QObject::connect(poll, &QTimer::timeout, poll, [&title, file, poll] {
      auto* dialog = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
      if (!dialog || !dialog->isVisible()) return;
      poll->deleteLater();
      poll->stop();
      title = dialog->windowTitle();
      if (file.isEmpty()) {
        dialog->reject();
        return;
      }
      // Typed into the file name box, and Open.
      auto* name = dialog->findChild<QLineEdit*>("fileNameEdit");
      if (!name) return dialog->reject();
      name->setText(file);
      static_cast<QDialog*>(dialog)->accept();  // QFileDialog::accept, as the Open button
    });
    poll->start();
  };
  answer({});
  EXPECT_FALSE(window->openFile(amc));
  EXPECT_TRUE(title.contains("02_01.amc")) << title.toStdString();
  EXPECT_TRUE(title.contains("no .asf file")) << title.toStdString();
  EXPECT_TRUE(window->lastError().isEmpty()) << window->lastError().toStdString();
  EXPECT_EQ(window->session().build(), nullptr);

  answer(asf);
  ASSERT_TRUE(window->openFile(amc)) << window->lastError().toStdString();
  settle();
  EXPECT_FALSE(title.isEmpty()) << "no dialog was shown";
  ASSERT_NE(window->session().build(), nullptr);
  EXPECT_EQ(window->frameCount(), 343);
  EXPECT_EQ(window->session().scene().characters[0].skeleton, asf.toStdString());
}

// Closing with unsaved changes asks Save / Don't save / Cancel, and Save writes the scene.
TEST_F(Gui, ClosingWithChangesOffersToSaveThem) {
  open("asf-amc/02/02_01.amc");
  const QString path = tmp.filePath("scene.json");
  ASSERT_TRUE(window->saveScene(path)) << window->lastError().toStdString();
  window->setExaggeration("cartoon", 0.1, 0, true);
  settle();
  ASSERT_FALSE(window->undoStack().isClean());
  window->setQuiet(false);
  QList<QMessageBox::StandardButton> offered;
  QStringList labels;
  QTimer::singleShot(200, [&] {
    auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
    if (!box) return;
    for (QAbstractButton* b : box->buttons()) {
      offered << box->standardButton(b);
      labels << b->text().remove('&');
    }
    if (QAbstractButton* save = box->button(QMessageBox::Save))
      save->click();
    else
      box->reject();
  });
  EXPECT_TRUE(window->close());
  window->setQuiet(true);
  EXPECT_TRUE(offered.contains(QMessageBox::Save));
  EXPECT_TRUE(offered.contains(QMessageBox::Discard));
  EXPECT_TRUE(offered.contains(QMessageBox::Cancel));
  EXPECT_TRUE(labels.contains("Don't save")) << labels.join(", ").toStdString();
  EXPECT_TRUE(labels.contains("Save")) << labels.join(", ").toStdString();
  EXPECT_TRUE(window->undoStack().isClean());
  QFile saved(path);
  ASSERT_TRUE(saved.open(QIODevice::ReadOnly));
  EXPECT_TRUE(saved.readAll().contains("exaggerate"));
}

// An exported image is what the view shows from its camera (turned here by a drag), with the
// floor, but without the end-point handle (the selected joint's path and the see-through
// original are left out the same way: ExportedView draws the characters only).
TEST_F(Gui, TheExportedImageHasTheViewsCameraAndFloorButNoHandles) {
  open("asf-amc/02/02_05.amc");
  window->setStretch({"rwrist"}, 300, 420, 3);
  window->selectJoint("rwrist");
  window->seek(420);
  settle();
  ASSERT_EQ(window->handleCount(), 1);
  dragView3d(QPoint(300, 200), QPoint(380, 230));
  settle();
  const QImage shown = window->view3d().grabFramebuffer().convertToFormat(QImage::Format_RGB32);
  const QString path = tmp.filePath("view.png");
  ASSERT_TRUE(window->exportViewPng(path)) << window->lastError().toStdString();
  const QImage exported = QImage(path).convertToFormat(QImage::Format_RGB32);
  ASSERT_EQ(exported.size(), shown.size());
  auto count = [](const QImage& image, QPoint around, int half, auto&& test) {
    int n = 0;
    for (int y = around.y() - half; y <= around.y() + half; ++y)
      for (int x = around.x() - half; x <= around.x() + half; ++x)
        if (image.rect().contains(x, y)) n += test(image.pixelColor(x, y));
    return n;
  };
  auto inImage = [&](const Eigen::Vector3d& world) {
    const Eigen::Vector2d p = window->sceneView()->toPixel(world);
    return QPoint(static_cast<int>(p.x()), shown.height() - 1 - static_cast<int>(p.y()));
  };
  auto red = [](QColor c) { return c.red() > 170 && c.green() < 90 && c.blue() < 90; };
  const QPoint handle = inImage(window->sceneView()->handlePosition(0));
  EXPECT_GT(count(shown, handle, 6, red), 10) << "the view draws the handle";
  EXPECT_EQ(count(exported, handle, 6, red), 0) << "the export leaves it out";
  // The head, where the turned camera shows it, in the character's colour.
  const int head = *window->session().build()->characters[0].take.skeleton.find("head");
  const QPoint headAt = inImage(window->sceneView()->jointPosition(0, head));
  auto orange = [](QColor c) { return c.red() > c.blue() + 60; };
  EXPECT_GT(count(exported, headAt, 2, orange), 12);
  // The floor's grid lines: pixels of their grey, within `tolerance`, on every other row and
  // column.
  auto floorPixels = [](const QImage& image, int tolerance) {
    int n = 0;
    for (int y = 0; y < image.height(); y += 2)
      for (int x = 0; x < image.width(); x += 2) {
        const QColor c = image.pixelColor(x, y);
        n += std::abs(c.red() - 140) < tolerance && std::abs(c.green() - 148) < tolerance &&
             std::abs(c.blue() - 158) < tolerance;
      }
    return n;
  };
  EXPECT_GT(floorPixels(exported, 14), 200);

  // The video too: the view's camera at 1280 × 720 (the same vertical angle, so a point lies as
  // far from the middle in heights of the picture), floor in, handle out. Its first frame,
  // decoded by ffmpeg.
  const QString video = tmp.filePath("view.mp4");
  ASSERT_TRUE(window->exportVideo(420, 424, video)) << window->lastError().toStdString();
  const QString still = tmp.filePath("video_frame.png");
  ASSERT_EQ(std::system((std::string(TRAJEX_FFMPEG) + " -v error -y -i '" + video.toStdString() +
                         "' -frames:v 1 '" + still.toStdString() + "'")
                            .c_str()),
            0);
  const QImage frame = QImage(still).convertToFormat(QImage::Format_RGB32);
  // For a look: the exported image and the video's first frame.
  fs::create_directories(TRAJEX_TEST_OUTPUT_DIR);
  exported.save(QString(TRAJEX_TEST_OUTPUT_DIR) + "/exported_view.png");
  frame.save(QString(TRAJEX_TEST_OUTPUT_DIR) + "/exported_video_frame.png");
  ASSERT_EQ(frame.size(), QSize(1280, 720));
  auto inFrame = [&](QPoint p) {
    const double s = 720.0 / exported.height();
    return QPoint(static_cast<int>(640 + s * (p.x() - exported.width() / 2.0)),
                  static_cast<int>(360 + s * (p.y() - exported.height() / 2.0)));
  };
  EXPECT_GT(count(frame, inFrame(headAt), 3, orange), 12) << "the head where the view shows it";
  EXPECT_EQ(count(frame, inFrame(handle), 8, red), 0) << "no handle";
  EXPECT_GT(floorPixels(frame, 20), 200);  // H.264's colours are a little off
  EXPECT_TRUE(warnings().empty()) << warnings().front();
}

// Lengths in metres or centimetres and σ in seconds or frames, as chosen in View ▸ Units, with
// the unit always shown; the amount reads as a multiple of σ² that one step makes larger; the
// panel says whether the filter or a stretch is in effect, and shows a loaded scene's values.
TEST_F(Gui, UnitsAreShownAsChosenAndThePanelShowsWhatIsInEffect) {
  open("asf-amc/02/02_05.amc");
  struct Restore {  // the settings outlive the test
    ~Restore() { QSettings().remove("units"); }
  } restore;
  auto choose = [&](const QString& text) {
    QAction* a = menuAction(*window, text);
    ASSERT_NE(a, nullptr) << text.toStdString();
    a->trigger();
    settle();
  };
  auto axisTitle = [&] {
    return std::string(
        window->chart(MainWindow::TrajectoryPlot)->chart()->GetAxis(vtkAxis::LEFT)->GetTitle());
  };
  choose("Lengths in &metres");
  const double inMetres = window->chart(MainWindow::TrajectoryPlot)->yMax();
  EXPECT_NE(axisTitle().find("(m)"), std::string::npos) << axisTitle();
  choose("Lengths in &centimetres");
  EXPECT_NE(axisTitle().find("(cm)"), std::string::npos) << axisTitle();
  EXPECT_NEAR(window->chart(MainWindow::TrajectoryPlot)->yMax(), 100 * inMetres,
              1e-6 * std::abs(100 * inMetres));
  // The top of the plot is about the wrist's highest point, a person's reach: 1–3 m, not the
  // take's units (CMU's are 5.644 cm: about 28) nor centimetres.
  EXPECT_GT(inMetres, 0.5);
  EXPECT_LT(inMetres, 3.0) << "the plot is in metres, not in take units";
  const auto offset = window->findChildren<QDoubleSpinBox*>();
  bool cmOffset = false;
  for (QDoubleSpinBox* b : offset) cmOffset |= b->suffix() == " cm";
  EXPECT_TRUE(cmOffset) << "the Characters panel's offsets say cm";

  auto* sigma = window->findChild<QDoubleSpinBox*>("sigma");
  auto* strength = window->findChild<QDoubleSpinBox*>("exaggeration");
  auto* inEffect = window->findChild<QLabel*>("inEffect");
  ASSERT_TRUE(sigma && strength && inEffect);
  EXPECT_EQ(sigma->suffix(), " s");
  EXPECT_NEAR(sigma->value(), 0.1, 1e-9);
  // The amount says what it means: its tooltip gives the formula.
  EXPECT_TRUE(strength->toolTip().contains("A = this × σ²")) << strength->toolTip().toStdString();
  // The end-point fit's σ range is in the same unit as σ, shown with it.
  auto* sigma1 = window->findChild<QDoubleSpinBox*>("sigma1");
  auto* sigma2 = window->findChild<QDoubleSpinBox*>("sigma2");
  ASSERT_TRUE(sigma1 && sigma2);
  EXPECT_EQ(sigma1->suffix(), " s");
  choose("σ in &frames");
  EXPECT_EQ(sigma->suffix(), " frames");
  EXPECT_NEAR(sigma->value(), 12, 1e-9) << "0.1 s at 120 frames per second";
  EXPECT_EQ(sigma1->suffix(), " frames");
  EXPECT_EQ(sigma2->suffix(), " frames");
  EXPECT_TRUE(inEffect->text().contains("as recorded")) << inEffect->text().toStdString();
  // One step up from the default exaggerates more.
  EXPECT_DOUBLE_EQ(strength->value(), 1);
  strength->stepUp();
  EXPECT_GT(strength->value(), 1);
  QPushButton* apply = buttonLabelled(window.get(), "Apply");
  ASSERT_NE(apply, nullptr);
  apply->click();
  settle();
  const auto& e = window->session().scene().characters[0].exaggerate;
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(e->amount, strength->value() * 0.01, 1e-9) << "A = exaggeration × σ²";
  EXPECT_TRUE(inEffect->text().contains("cartoon filter, σ 12 frames, exaggeration × 1.10"))
      << inEffect->text().toStdString();
  window->setStretch({"rwrist"}, 300, 420, 3);
  settle();
  EXPECT_TRUE(inEffect->text().contains("stretched × 3")) << inEffect->text().toStdString();
  EXPECT_TRUE(inEffect->text().contains("instead of the filter")) << inEffect->text().toStdString();

  // A loaded scene puts its values in the panel.
  window->setExaggeration("cartoon", 0.05, 0.005, true);
  settle();
  const QString path = tmp.filePath("scene.json");
  ASSERT_TRUE(window->saveScene(path));
  window->removeExaggeration();
  settle();
  sigma->setValue(30);
  strength->setValue(5);
  ASSERT_TRUE(window->openScene(path)) << window->lastError().toStdString();
  settle();
  EXPECT_NEAR(sigma->value(), 6, 1e-9) << "0.05 s in frames";
  EXPECT_NEAR(strength->value(), 2, 1e-9) << "A = 0.005 s² = 2 σ²";
  EXPECT_TRUE(inEffect->text().contains("σ 6 frames")) << inEffect->text().toStdString();
  EXPECT_TRUE(warnings().empty()) << warnings().front();
}

// The plots zoom and pan like a graph editor's, seek when dragged, reset with a double click,
// and their right-click menu hides and shows channels; zoom and hidden channels last through a
// rebuild of the chart.
TEST_F(Gui, PlotsZoomPanScrubResetAndHideChannels) {
  open("asf-amc/02/02_05.amc");
  struct Restore {
    ~Restore() { QSettings().remove("units"); }
  } restore;
  trajex::gui::VtkViewWidget& view = window->plotView(MainWindow::TrajectoryPlot);
  QObject* input = view.nativeWindow() ? static_cast<QObject*>(view.nativeWindow())
                                       : static_cast<QObject*>(view.glWidget());
  auto chart = [&] { return window->chart(MainWindow::TrajectoryPlot); };
  const double dpr = view.devicePixelRatioF();
  auto display = [&](QPointF p) {
    return std::make_pair(p.x() * dpr, (view.height() - p.y()) * dpr);
  };
  auto timeAt = [&](QPointF p) {
    const auto [x, y] = display(p);
    return chart()->fromScreen(x, y).first;
  };
  auto send = [&](QEvent::Type type, QPointF at, Qt::MouseButton button, Qt::MouseButtons buttons,
                  Qt::KeyboardModifiers keys = {}) {
    QMouseEvent e(type, at, view.mapToGlobal(at), button, buttons, keys);
    QApplication::sendEvent(input, &e);
  };
  auto wheel = [&](QPointF at, int steps, Qt::KeyboardModifiers keys = {}) {
    QWheelEvent e(at, view.mapToGlobal(at), QPoint(), QPoint(0, 120 * steps), Qt::NoButton, keys,
                  Qt::NoScrollPhase, false);
    QApplication::sendEvent(input, &e);
  };
  const auto full = chart()->visibleRange();
  const QPointF middle(view.width() * 0.5, view.height() * 0.5);
  const double underMouse = timeAt(middle);
  wheel(middle, 2);
  auto zoomed = chart()->visibleRange();
  EXPECT_NEAR(zoomed.x1 - zoomed.x0, 0.64 * (full.x1 - full.x0), 1e-6);
  EXPECT_NEAR(timeAt(middle), underMouse, 1e-6) << "the time under the mouse stays there";
  EXPECT_DOUBLE_EQ(zoomed.y0, full.y0) << "the wheel zooms time only";
  wheel(middle, 1, Qt::ControlModifier);
  EXPECT_LT(chart()->visibleRange().y1 - chart()->visibleRange().y0, full.y1 - full.y0);
  // A middle drag to the right shows earlier times.
  zoomed = chart()->visibleRange();
  send(QEvent::MouseButtonPress, middle, Qt::MiddleButton, Qt::MiddleButton);
  send(QEvent::MouseMove, middle + QPointF(50, 0), Qt::NoButton, Qt::MiddleButton);
  send(QEvent::MouseMove, middle + QPointF(100, 0), Qt::NoButton, Qt::MiddleButton);
  send(QEvent::MouseButtonRelease, middle + QPointF(100, 0), Qt::MiddleButton, Qt::NoButton);
  const auto panned = chart()->visibleRange();
  EXPECT_LT(panned.x0, zoomed.x0 - 0.05 * (zoomed.x1 - zoomed.x0));
  EXPECT_NEAR(panned.x1 - panned.x0, zoomed.x1 - zoomed.x0, 1e-9);
  settle();
  // A left drag scrubs: the frame follows the mouse.
  const QPointF from(view.width() * 0.3, view.height() * 0.5),
      to(view.width() * 0.6, view.height() * 0.5);
  send(QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton);
  for (int i = 1; i <= 6; ++i)
    send(QEvent::MouseMove, from + (to - from) * i / 6, Qt::NoButton, Qt::LeftButton);
  const int scrubbedTo = window->frame();
  send(QEvent::MouseButtonRelease, to, Qt::LeftButton, Qt::NoButton);
  EXPECT_NEAR(scrubbedTo * window->document().frameTime(), timeAt(to),
              1.5 * window->document().frameTime());
  EXPECT_EQ(window->chart(MainWindow::TrajectoryPlot)->visibleRange().x0, panned.x0)
      << "a left drag does not pan";
  // The right-click menu hides a channel.
  const std::vector<std::string> names = chart()->seriesNames();
  ASSERT_GE(names.size(), 3u);
  QTimer::singleShot(200, [&] {
    auto* menu = qobject_cast<QMenu*>(QApplication::activePopupWidget());
    if (!menu) return;
    for (QAction* a : menu->actions())
      if (a->text().toStdString() == names[1]) a->trigger();
    menu->close();
  });
  send(QEvent::MouseButtonPress, middle, Qt::RightButton, Qt::RightButton);
  send(QEvent::MouseButtonRelease, middle, Qt::RightButton, Qt::NoButton);
  QTest::qWait(400);
  EXPECT_FALSE(chart()->seriesVisible(names[1]));
  EXPECT_TRUE(chart()->seriesVisible(names[0]));
  // A rebuilt chart (other units) keeps the zoom and the hidden channel.
  QAction* metres = menuAction(*window, "Lengths in &metres");
  ASSERT_NE(metres, nullptr);
  metres->trigger();
  settle();
  EXPECT_NEAR(chart()->visibleRange().x0, panned.x0, 1e-9);
  EXPECT_FALSE(chart()->seriesVisible(names[1]));
  // A double click shows everything again.
  send(QEvent::MouseButtonDblClick, middle, Qt::LeftButton, Qt::LeftButton);
  const auto reset = chart()->visibleRange();
  EXPECT_DOUBLE_EQ(reset.x0, chart()->xMin());
  EXPECT_DOUBLE_EQ(reset.x1, chart()->xMax());
  EXPECT_TRUE(warnings().empty()) << warnings().front();
}

// Undo and redo show the builds made before instead of building again (trajex_gui_bench
// measures them on CMU 86_01: under 100 ms against about a second for a build).
TEST_F(Gui, UndoAndRedoShowRememberedBuildsWithoutBuilding) {
  open("asf-amc/02/02_01.amc");
  const auto opened = window->session().sharedBuild();
  window->setExaggeration("cartoon", 0.1, 0, true);
  settle();
  const auto exaggerated = window->session().sharedBuild();
  ASSERT_NE(exaggerated, opened);
  int builds = 0;
  const auto counting =
      QObject::connect(&window->session(), &trajex::gui::Session::buildStarted, [&] { ++builds; });
  window->undoStack().undo();
  settle();
  EXPECT_EQ(window->session().sharedBuild(), opened);
  window->undoStack().redo();
  settle();
  EXPECT_EQ(window->session().sharedBuild(), exaggerated);
  EXPECT_EQ(builds, 0);
  // A new scene builds.
  window->addChild(6, "sync");
  settle();
  EXPECT_EQ(builds, 1);
  EXPECT_EQ(characters(), 2);
  QObject::disconnect(counting);
  // Another document forgets them.
  open("asf-amc/02/02_01.amc");
  EXPECT_NE(window->session().sharedBuild(), opened);
  EXPECT_TRUE(warnings().empty()) << warnings().front();
}

// An edit of a long take shows its result around the frame on screen first (a preview that
// solves the IK there only), then the whole take: the preview's frames there are the whole
// build's, and frames away from it keep the last result until it arrives. A filter edit, a
// stretch and a new child alike; moving a character is previewed over the whole take.
TEST_F(Gui, EditsOfALongTakeArePreviewedBeforeTheWholeBuild) {
  open("asf-amc/86/86_01.amc");
  // The largest distance between two builds' character `i` over the frames within 0.25 s of f.
  auto gap = [](const trajex::gui::Build& a, const trajex::gui::Build& b, int i, int f) {
    const auto& pa = a.characters[i].positions;
    const auto& pb = b.characters[i].positions;
    double worst = 0;
    for (int g = f - 30; g <= f + 30; ++g)
      for (int j = 0; j < pa.jointCount(); ++j)
        worst = std::max(worst, (pa.position(j, g) - pb.position(j, g)).norm());
    return worst;
  };
  struct Edit {
    const char* name;
    int frame;
    std::function<void()> make;
    int character;
  };
  const std::vector<Edit> edits{
      {"cartoon filter", 2000, [&] { window->setExaggeration("cartoon", 0.1, 0, true); }, 0},
      {"stretch", 1400, [&] { window->setStretch({"rwrist"}, 1000, 1400, 2); }, 0},
      {"child", 2000, [&] { window->addChild(6, "sync"); }, 1},
  };
  for (const Edit& e : edits) {
    SCOPED_TRACE(e.name);
    window->seek(e.frame);
    settle();
    const auto before = window->session().sharedBuild();
    const auto shown = buildsShownBy(e.make);
    ASSERT_EQ(shown.size(), 2u);
    ASSERT_TRUE(shown[0]->preview);
    ASSERT_FALSE(shown[1]->preview);
    EXPECT_LT(gap(*shown[0], *shown[1], e.character, e.frame), 1e-9)
        << "the preview shows what the whole build shows";
    if (e.character < static_cast<int>(before->characters.size())) {
      EXPECT_GT(gap(*shown[1], *before, e.character, e.frame), 0.3) << "the edit changes them";
      EXPECT_EQ(shown[0]->characters[0].positions.position(0, 100),
                before->characters[0].positions.position(0, 100))
          << "far frames wait for the build";
    }
  }

  // Moving and turning a character is previewed over the whole take, exactly.
  const auto shown = buildsShownBy([&] { window->placeCharacter(0, 20, -10, 35, 0); });
  ASSERT_EQ(shown.size(), 2u);
  ASSERT_TRUE(shown[0]->preview);
  const auto& placedPreview = shown[0]->characters[0].positions;
  const auto& placedWhole = shown[1]->characters[0].positions;
  double placedWorst = 0;
  for (int f = 0; f < placedWhole.frameCount(); f += 7)
    for (int j = 0; j < placedWhole.jointCount(); ++j)
      placedWorst =
          std::max(placedWorst, (placedPreview.position(j, f) - placedWhole.position(j, f)).norm());
  EXPECT_LT(placedWorst, 1e-6);
  // In time too: the child the last build made, placed again (trajex_gui_bench times it) — its
  // poses the same, 60 frames later, moved rigidly.
  const auto delayed = buildsShownBy([&] { window->placeCharacter(1, 0, -30, 20, 0.5); });
  ASSERT_EQ(delayed.size(), 1u);
  const auto& later = delayed[0]->characters[1].positions;
  const auto& earlier = shown[1]->characters[1].positions;
  ASSERT_EQ(later.frameCount(), earlier.frameCount() + 60);
  double shape = 0;
  for (int f = 0; f < earlier.frameCount(); f += 13)
    for (int j = 1; j < earlier.jointCount(); ++j)
      shape =
          std::max(shape, std::abs((later.position(j, f + 60) - later.position(0, f + 60)).norm() -
                                   (earlier.position(j, f) - earlier.position(0, f)).norm()));
  EXPECT_LT(shape, 1e-9);
  EXPECT_TRUE(warnings().empty()) << warnings().front();
}

// A take exported while a preview is on screen is the whole take the build then makes, not the
// preview's frames around one frame.
TEST_F(Gui, ATakeExportedDuringAPreviewIsTheWholeTake) {
  open("asf-amc/86/86_01.amc");
  window->seek(2000);
  settle();
  const QString path = tmp.filePath("during_preview.bvh");
  bool exported = false;
  ASSERT_TRUE(atFirstPreview([&] { window->setExaggeration("cartoon", 0.1, 0, true); },
                             [&] { exported = window->exportTake(0, path); }));
  ASSERT_TRUE(exported);
  const auto written = trajex::core::io::readTake(path.toStdString());
  const auto positions = trajex::core::jointPositions(written.skeleton, written.motion);
  const auto& whole = window->session().build()->characters[0].positions;
  ASSERT_EQ(positions.frameCount(), whole.frameCount());
  double worst = 0;
  for (int f = 0; f < whole.frameCount(); f += 11)
    for (int j = 0; j < whole.jointCount(); ++j)
      worst = std::max(worst, (positions.position(j, f) - whole.position(j, f)).norm());
  EXPECT_LT(worst, 1e-3) << "the BVH's six decimals";
}

// Cancelling a build whose preview is on screen leaves the last whole result, not the preview.
TEST_F(Gui, CancellingAfterAPreviewShowsTheLastWholeResult) {
  open("asf-amc/86/86_01.amc");
  window->seek(2000);
  settle();
  const auto before = window->session().sharedBuild();
  ASSERT_TRUE(atFirstPreview([&] { window->setExaggeration("cartoon", 0.1, 0, true); },
                             [&] { window->session().cancel(); }));
  EXPECT_FALSE(window->session().build()->preview);
  EXPECT_EQ(window->session().sharedBuild(), before);
}

TEST_F(Gui, ChangingSigmaUpdatesThePlots) {
  open("asf-amc/02/02_05.amc");
  const double before = window->chart(MainWindow::ResponsePlot)->yMax();
  window->setExaggeration("cartoon", 0.05, 0, true);
  settle();
  const double after = window->chart(MainWindow::ResponsePlot)->yMax();
  EXPECT_GT(after, 1.2 * before) << "a narrower σ shows faster changes";
  // The bone-length plot now has the filter's change and the IK's.
  EXPECT_GT(window->chart(MainWindow::BoneLengthPlot)->yMax(), 1.0);  // percent
  ASSERT_TRUE(window->session().build()->bonesAfterIk);
  EXPECT_LT(window->session().build()->bonesAfterIk->maxRelative(), 1e-6);
  window->undoStack().undo();
  settle();
  EXPECT_FALSE(window->session().scene().characters[0].exaggerate);
}

TEST_F(Gui, StretchesEndPointsAndDragsAHandle) {
  open("asf-amc/02/02_05.amc");
  window->setStretch({"rwrist"}, 300, 420, 3);
  settle();
  ASSERT_EQ(window->handleCount(), 1);
  EXPECT_EQ(window->handleJoint(0), "rwrist");
  // Shown over the stretched frames only.
  window->seek(100);
  EXPECT_FALSE(window->sceneView()->handleVisible(0)) << "frame 100, before the stretch";
  window->seek(360);
  EXPECT_TRUE(window->sceneView()->handleVisible(0)) << "frame 360, inside it";
  const auto* b = window->session().build();
  const int rw = *b->characters[0].take.skeleton.find("rwrist");
  // The handle is the stretched end point; after IK the wrist ends near it, bones intact.
  auto handle = [&] { return window->sceneView()->handlePosition(0); };
  const Eigen::Vector3d stretchedEnd = b->characters[0].positions.position(rw, 420);
  EXPECT_LT((stretchedEnd - handle()).norm(), 1.5);
  ASSERT_TRUE(b->bonesAfterIk);
  EXPECT_LT(b->bonesAfterIk->maxRelative(), 1e-6);
  // Ctrl-drag the handle 40 pixels to the right, with real mouse events.
  const Eigen::Vector2d at = window->sceneView()->toPixel(handle());
  const double dpr = window->view3d().devicePixelRatioF();
  const QPointF from(at.x() / dpr, window->view3d().height() - at.y() / dpr);
  const QPointF to = from + QPointF(40, 0);
  auto send = [&](QEvent::Type type, QPointF where, Qt::MouseButtons buttons) {
    QMouseEvent e(type, where, window->view3d().mapToGlobal(where), Qt::LeftButton, buttons,
                  Qt::ControlModifier);
    QApplication::sendEvent(view3dInput(), &e);
  };
  send(QEvent::MouseButtonPress, from, Qt::LeftButton);
  send(QEvent::MouseMove, from + QPointF(20, 0), Qt::LeftButton);
  send(QEvent::MouseMove, to, Qt::LeftButton);
  send(QEvent::MouseButtonRelease, to, Qt::NoButton);
  settle();
  const auto& e = window->session().scene().characters[0].exaggerate;
  ASSERT_TRUE(e && e->targets.size() == 1u) << "the drag set an absolute target";
  const Eigen::Vector3d target(e->targets[0].second[0], e->targets[0].second[1],
                               e->targets[0].second[2]);
  EXPECT_GT((target - stretchedEnd).norm(), 1.0) << "it moved";
  b = window->session().build();  // a new build: the old pointer is gone
  EXPECT_LT((b->characters[0].positions.position(rw, 420) - target).norm(), 1.5);
  // The moved handle lands under the mouse.
  const Eigen::Vector2d now = window->sceneView()->toPixel(window->sceneView()->handlePosition(0));
  EXPECT_NEAR(now.x() / dpr, to.x(), 2.0);
  // For a look: the window with the dragged end point.
  fs::create_directories(TRAJEX_TEST_OUTPUT_DIR);
  window->seek(420);
  settle();
  window->screenshot().save(QString(TRAJEX_TEST_OUTPUT_DIR) + "/stretched_end_point.png");
  // The panel says in full what is in effect: its label is as tall as its three lines need.
  const auto* inEffect = window->findChild<QLabel*>("inEffect");
  ASSERT_NE(inEffect, nullptr);
  EXPECT_GE(inEffect->height(), inEffect->heightForWidth(inEffect->width()));
  // And which joints the dragged end points are of.
  const auto* joints = window->findChild<QLineEdit*>("stretchJoints");
  ASSERT_NE(joints, nullptr);
  EXPECT_EQ(joints->text().toStdString(), "rwrist");
  window->undoStack().undo();
  settle();
  EXPECT_EQ(window->session().scene().characters[0].exaggerate->stretch, 3);
}

TEST_F(Gui, AddsAChildAndUndoes) {
  open("asf-amc/02/02_01.amc");
  window->addChild(6, "sync");
  settle();
  EXPECT_EQ(characters(), 2);
  const auto& child = window->session().build()->characters[1];
  EXPECT_LT(child.positions.data().col(1).maxCoeff(),
            window->session().build()->characters[0].positions.data().col(1).maxCoeff());
  window->undoStack().undo();
  settle();
  EXPECT_EQ(characters(), 1);
  window->undoStack().redo();
  settle();
  EXPECT_EQ(characters(), 2);
  const QString scene = tmp.filePath("scene.json");
  ASSERT_TRUE(window->saveScene(scene));
  EXPECT_TRUE(window->undoStack().isClean());
  ASSERT_TRUE(window->openScene(scene));
  settle();
  EXPECT_EQ(characters(), 2);
}

// File > Export: a character as glTF and the whole scene as one glTF file (each character its
// own figure) through the same writer as the command line, every joint where the 3D view puts
// it; a scene given a BVH name and a take given a name no writer has are refused and write
// nothing.
TEST_F(Gui, ExportsACharacterAndTheSceneAsGltf) {
  open("asf-amc/02/02_01.amc");
  window->addChild(6, "sync");
  settle();
  ASSERT_EQ(characters(), 2);
  ASSERT_TRUE(window->exportTake(1, tmp.filePath("child.gltf")))
      << window->lastError().toStdString();
  ASSERT_TRUE(window->exportScene(tmp.filePath("scene.glb"))) << window->lastError().toStdString();
  const Build& b = *window->session().build();
  const trajex::test::GltfFile child(tmp.filePath("child.gltf").toStdString());
  const trajex::test::GltfFile scene(tmp.filePath("scene.glb").toStdString());
  ASSERT_EQ(child.figures().size(), 1u);
  ASSERT_EQ(scene.figures().size(), 2u);
  auto worst = [](const trajex::test::GltfFile& file, const trajex::test::GltfFigure& figure,
                  const BuiltCharacter& c) {
    const double metres = c.take.skeleton.lengthUnit().metresPerUnit;
    double error = 0;
    for (int f = 0; f < c.positions.frameCount(); f += 7) {
      const auto world = file.worldTransforms(figure.keyTimes.at(f));
      for (int j = 0; j < c.positions.jointCount(); ++j)
        error = std::max(error, (Eigen::Vector3d(world[figure.joints[j]].topRightCorner<3, 1>()) -
                                 metres * c.positions.position(j, f))
                                    .norm());
    }
    return error;
  };
  EXPECT_LE(worst(child, child.figures()[0], b.characters[1]), 1e-5);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(scene.figures()[i].name, b.characters[i].name);
    EXPECT_LE(worst(scene, scene.figures()[i], b.characters[i]), 1e-5) << i;
  }
  window->setQuiet(true);
  EXPECT_FALSE(window->exportScene(tmp.filePath("scene.bvh")));
  EXPECT_NE(window->lastError().indexOf(".glb or .gltf"), -1) << window->lastError().toStdString();
  EXPECT_FALSE(window->exportTake(0, tmp.filePath("child.fbx")));
  EXPECT_NE(window->lastError().indexOf(".bvh, .glb or .gltf"), -1)
      << window->lastError().toStdString();
  EXPECT_FALSE(fs::exists(tmp.filePath("scene.bvh").toStdString()));
  EXPECT_FALSE(fs::exists(tmp.filePath("child.fbx").toStdString()));
}

TEST_F(Gui, SegmentsAreMadeEditedExportedAndScored) {
  open("asf-amc/86/86_01.amc");
  window->runSegmentation("body", 1, 0.45);
  settle();
  ASSERT_EQ(window->session().segments().size(), 7u);
  const QString csv = tmp.filePath("s.csv");
  ASSERT_TRUE(window->exportSegmentsCsv(csv));
  std::ifstream in(csv.toStdString());
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "segment,start_frame,end_frame,start_s,end_s,score,label");
  const QString score = window->compareWithLabels(
      QString::fromStdString(dataDir() + "/segmentation/cmu86_segments.csv"), "86_01", 1.0);
  EXPECT_TRUE(score.contains("F1 1.00")) << score.toStdString();
  window->mergeSegmentWithNext(0);
  EXPECT_EQ(window->session().segments().size(), 6u);
  window->undoStack().undo();
  EXPECT_EQ(window->session().segments().size(), 7u);
  window->seek(200);
  window->splitSegmentAt(200);
  EXPECT_EQ(window->session().segments().size(), 8u);
  window->renameSegment(0, "walk");
  EXPECT_EQ(window->session().segments()[0].label, "walk");
  ASSERT_TRUE(window->exportClips(tmp.filePath("clips")));
  EXPECT_TRUE(fs::exists(tmp.filePath("clips/86_01_01_walk.bvh").toStdString()));
}

// 86_09 sits down and stands up: with the panel's "Join transitions" (the default) each joins
// the activity it leads into and the five segments match the labels; unticked, the sit-down
// and the stand-up are segments of their own.
TEST_F(Gui, TheSegmentsPanelJoinsTransitionsUnlessAskedNotTo) {
  open("asf-amc/86/86_09.amc");
  auto* join = window->findChild<QCheckBox*>("joinTransitions");
  ASSERT_NE(join, nullptr);
  EXPECT_TRUE(join->isChecked());
  QPushButton* run = buttonLabelled(window.get(), "Segment the first take");
  ASSERT_NE(run, nullptr);
  run->click();
  settle();
  EXPECT_EQ(window->session().segments().size(), 5u);
  const QString labels = QString::fromStdString(dataDir() + "/segmentation/cmu86_segments.csv");
  const QString score = window->compareWithLabels(labels, "86_09", 1.0);
  EXPECT_TRUE(score.contains("F1 1.00")) << score.toStdString();
  join->setChecked(false);
  run->click();
  settle();
  EXPECT_EQ(window->session().segments().size(), 7u);
}

// Segments read as a user expects: rows and labels numbered alike, renamed segments exported
// under their new names, the score line only while it is about the segments shown, a label
// file's cuts drawn, each band's label over its own band in the plot, and the segments, label
// cuts and a playback range on the timeline, which jumps where it is clicked.
TEST_F(Gui, SegmentsReadClearlyInThePanelPlotsExportsAndTimeline) {
  open("asf-amc/86/86_01.amc");
  window->runSegmentation("body", 1, 0.45);
  settle();
  const auto& segments = window->session().segments();
  ASSERT_EQ(segments.size(), 7u);
  auto* table = window->findChild<QTableWidget*>();
  ASSERT_NE(table, nullptr);
  for (int row = 0; row < 7; ++row) {
    const QString number = table->verticalHeaderItem(row)
                               ? table->verticalHeaderItem(row)->text()
                               : QString::number(row + 1);  // Qt's default numbering
    EXPECT_EQ(table->item(row, 3)->text(), "segment " + number);
  }
  // Renamed through the table, as a user types it.
  table->item(1, 3)->setText("jump, \"high\"");
  EXPECT_EQ(segments[1].label, "jump, \"high\"");
  ASSERT_TRUE(window->exportSegmentsCsv(tmp.filePath("s.csv")));
  ASSERT_TRUE(window->exportSegmentsJson(tmp.filePath("s.json")));
  ASSERT_TRUE(window->exportClips(tmp.filePath("clips")));
  QFile csv(tmp.filePath("s.csv")), json(tmp.filePath("s.json"));
  ASSERT_TRUE(csv.open(QIODevice::ReadOnly) && json.open(QIODevice::ReadOnly));
  const QString csvText = csv.readAll();
  EXPECT_TRUE(csvText.contains(",\"jump, \"\"high\"\"\"\n")) << csvText.toStdString();
  EXPECT_TRUE(csvText.contains(",segment 1\n")) << csvText.toStdString();
  const auto parsed = nlohmann::json::parse(json.readAll().toStdString());
  EXPECT_EQ(parsed["segments"][1]["label"], "jump, \"high\"");
  EXPECT_TRUE(fs::exists(tmp.filePath("clips/86_01_02_jump_high.bvh").toStdString()));
  EXPECT_TRUE(fs::exists(tmp.filePath("clips/86_01_07_segment_7.bvh").toStdString()));

  // The score stays through a rename and goes with a merge, a new run, another take.
  QLabel* score = nullptr;
  auto shownScore = [&] {
    score = nullptr;
    for (QLabel* l : window->findChildren<QLabel*>())
      if (l->text().startsWith("Against")) score = l;
    return score ? score->text() : QString();
  };
  const QString labels = QString::fromStdString(dataDir() + "/segmentation/cmu86_segments.csv");
  ASSERT_FALSE(window->compareWithLabels(labels, "86_01", 1.0).isEmpty());
  EXPECT_TRUE(shownScore().contains("F1")) << shownScore().toStdString();
  const std::vector<int> truth = window->document().labelCuts();
  ASSERT_EQ(truth.size(), 6u);
  window->renameSegment(0, "walk");
  EXPECT_TRUE(shownScore().contains("F1")) << "a rename keeps the score";
  window->mergeSegmentWithNext(0);
  EXPECT_TRUE(shownScore().isEmpty()) << "a merge changes what was scored";
  window->undoStack().undo();
  ASSERT_FALSE(window->compareWithLabels(labels, "86_01", 1.0).isEmpty());
  auto cuts = [&] {
    std::vector<int> out;
    for (std::size_t i = 0; i + 1 < window->session().segments().size(); ++i)
      out.push_back(window->session().segments()[i].last);
    return out;
  };
  const std::vector<int> scored = cuts();
  window->runSegmentation("bones", 1, 0.4);
  settle();
  ASSERT_NE(cuts(), scored) << "the test needs another method that cuts elsewhere";
  EXPECT_TRUE(shownScore().isEmpty()) << "another method's segments keep the old score";
  window->undoStack().undo();
  settle();
  ASSERT_FALSE(window->compareWithLabels(labels, "86_01", 1.0).isEmpty());
  settle();

  // The segment plot: each wide band's label is at the top of its own band.
  for (QDockWidget* dock : window->findChildren<QDockWidget*>())
    if (dock->windowTitle() == "Segmentation cue") dock->raise();
  settle();
  const QImage plot = window->plotView(MainWindow::SegmentPlot).grabFramebuffer();
  const trajex::vis::ChartView& chart = *window->chart(MainWindow::SegmentPlot);
  const double dt = window->document().frameTime();
  const double dpr = window->plotView(MainWindow::SegmentPlot).devicePixelRatioF();
  int labelled = 0;
  for (const auto& s : window->session().segments()) {
    const auto [x0, top] = chart.toScreen(s.first * dt, chart.yMax());
    const double x1 = chart.toScreen((s.last + 1) * dt, chart.yMax()).first;
    if (x1 - x0 < 80 * dpr) continue;
    int dark = 0;
    for (int y = static_cast<int>(top) - static_cast<int>(18 * dpr); y < top - 3; ++y)
      for (int x = static_cast<int>(0.5 * (x0 + x1) - 20 * dpr);
           x < static_cast<int>(0.5 * (x0 + x1) + 20 * dpr); ++x) {
        const QColor c = plot.pixelColor(x, plot.height() - 1 - y);
        dark += c.red() < 90 && c.green() < 90 && c.blue() < 90;
      }
    EXPECT_GT(dark, 10) << s.label;
    ++labelled;
  }
  EXPECT_GE(labelled, 4);
  // The label file's cuts, green, in the plot.
  {
    const double x = chart.toScreen((truth[2] + 0.5) * dt, 0).first;
    const double y =
        0.5 * (chart.toScreen(0, chart.yMin()).second + chart.toScreen(0, chart.yMax()).second);
    int green = 0;
    for (int dx = -2; dx <= 2; ++dx) {
      const QColor c =
          plot.pixelColor(static_cast<int>(x) + dx, plot.height() - 1 - static_cast<int>(y));
      green += c.green() > c.red() + 40 && c.green() > c.blue() + 20;
    }
    EXPECT_GT(green, 0);
  }

  // The timeline strip: bands in the plot's shades, the label cuts, jumps where clicked.
  auto* strip = window->findChild<trajex::gui::TimelineStrip*>();
  ASSERT_NE(strip, nullptr);
  const QImage shot = strip->grab().toImage();
  const auto& s2 = window->session().segments()[2];
  const QColor middle = shot.pixelColor(
      static_cast<int>(strip->xOf((s2.first + s2.last) / 2) * shot.devicePixelRatio()), 2);
  EXPECT_GT(middle.blue(), middle.red() + 30) << "the third band is blue";
  int greenTicks = 0;
  for (const int cut : truth) {
    const int x = static_cast<int>(strip->xOf(cut + 0.5) * shot.devicePixelRatio());
    for (int dx = -1; dx <= 1; ++dx) {
      const QColor c = shot.pixelColor(x + dx, shot.height() / 2);
      if (c.green() > c.red() + 40) {
        ++greenTicks;
        break;
      }
    }
  }
  EXPECT_EQ(greenTicks, static_cast<int>(truth.size()));
  QTest::mouseClick(strip, Qt::LeftButton, {}, QPoint(static_cast<int>(strip->xOf(3000)), 5));
  EXPECT_NEAR(window->frame(), 3000, 0.01 * window->frameCount());

  // A playback range set with I and O: playing loops inside it.
  window->seek(1000);
  QTest::keyClick(window.get(), Qt::Key_I);
  window->seek(1100);
  QTest::keyClick(window.get(), Qt::Key_O);
  window->seek(1050);
  window->play(true);
  int lowest = window->frame(), highest = lowest, wraps = 0, last = lowest;
  QElapsedTimer clock;
  clock.start();
  while (clock.elapsed() < 1800) {
    QTest::qWait(10);
    lowest = std::min(lowest, window->frame());
    highest = std::max(highest, window->frame());
    wraps += window->frame() < last;
    last = window->frame();
  }
  window->play(false);
  EXPECT_GE(lowest, 1000);
  EXPECT_LE(highest, 1100);
  EXPECT_GE(wraps, 1);
  QTest::keyClick(window.get(), Qt::Key_I, Qt::AltModifier);

  // Another take: no label cuts, no score.
  open("asf-amc/02/02_01.amc");
  EXPECT_TRUE(window->document().labelCuts().empty());
  EXPECT_TRUE(shownScore().isEmpty());
  EXPECT_TRUE(warnings().empty()) << warnings().front();
}

TEST_F(Gui, MainWindowMatchesItsScreenshot) {
  open("asf-amc/02/02_05.amc");
  window->setExaggeration("cartoon", 0.1, 0, true);
  settle();
  window->runSegmentation("body", 1, 0.45);
  window->seek(300);
  settle();
  const QString actual = tmp.filePath("main_window.png");
  ASSERT_TRUE(window->screenshot().save(actual));
  auto image = trajex::vis::readPng(actual.toStdString());
  EXPECT_GT(trajex::vis::greyVariance(image), 20);
  const fs::path baseline = fs::path(TRAJEX_PROJECT_DATA_DIR) / "baselines" / "gui_main_window.png";
  if (std::getenv("TRAJEX_UPDATE_BASELINES")) {
    trajex::vis::writePng(baseline.string(), image);
    return;
  }
  ASSERT_TRUE(fs::exists(baseline)) << baseline;
  const auto c = trajex::vis::compareImages(image, trajex::vis::readPng(baseline.string()));
  if (!c.sameSize || c.error > 2.0) {
    const fs::path out = fs::path(TRAJEX_TEST_OUTPUT_DIR);
    fs::create_directories(out);
    trajex::vis::writePng((out / "gui_main_window.actual.png").string(), image);
    if (c.difference)
      trajex::vis::writePng((out / "gui_main_window.diff.png").string(), c.difference);
    ADD_FAILURE() << "main window differs from " << baseline << " (error " << c.error << "); see "
                  << out;
  }
}

TEST_F(Gui, AScriptedSessionRaisesNoWarnings) {
  int actions = 0;
  auto act = [&](auto&& f) {
    f();
    settle();
    ++actions;
  };
  act([&] { open("asf-amc/02/02_01.amc"); });
  act([&] { window->seek(120); });
  act([&] { window->step(5); });
  act([&] { window->step(-2); });
  act([&] { window->selectJoint("lwrist"); });
  act([&] { window->setSpeed(2); });
  act([&] {
    window->play(true);
    QTest::qWait(300);
    window->play(false);
  });
  act([&] { window->setExaggeration("cartoon", 0.08, 0.01, true); });
  act([&] { window->setExaggeration("seed", 0.1, 0, false); });
  act([&] { window->undoStack().undo(); });
  act([&] { window->undoStack().redo(); });
  act([&] { window->addChild(8, "velocity"); });
  act([&] { window->placeCharacter(1, 10, -20, 15, 0.2); });
  act([&] { window->addTake(QString::fromStdString(dataDir() + "/bvh/cmu-other/02_01.bvh")); });
  act([&] { window->removeCharacter(2); });
  act([&] { window->runSegmentation("bones", 1, 0.3); });
  act([&] { window->runSegmentation("ppca", 1, 0.3); });
  act([&] { window->setShowTrajectories(false); });
  act([&] { window->setShowTrajectories(true); });
  act([&] { ASSERT_TRUE(window->exportTake(0, tmp.filePath("e.bvh"))); });
  act([&] { ASSERT_TRUE(window->exportTake(1, tmp.filePath("child.glb"))); });
  act([&] { ASSERT_TRUE(window->exportScene(tmp.filePath("scene.gltf"))); });
  act([&] { ASSERT_TRUE(window->exportViewPng(tmp.filePath("v.png"))); });
  act([&] {
    ASSERT_TRUE(window->exportPlotPng(MainWindow::TrajectoryPlot, tmp.filePath("p.png")));
  });
  act([&] { ASSERT_TRUE(window->exportVideo(0, 60, tmp.filePath("v.ogv"))); });
  act([&] { ASSERT_TRUE(window->exportVideo(0, 60, tmp.filePath("v.mp4"))); });
  act([&] {
    // The BVH in metres reads back in metres.
    ASSERT_TRUE(window->exportTake(0, tmp.filePath("m.bvh"), trajex::core::OutputUnits::Metres));
    EXPECT_DOUBLE_EQ(trajex::core::io::readBvh(tmp.filePath("m.bvh").toStdString())
                         .skeleton.lengthUnit()
                         .metresPerUnit,
                     1.0);
  });
  act([&] { ASSERT_TRUE(window->saveScene(tmp.filePath("s.json"))); });
  act([&] { window->removeExaggeration(); });
  act([&] {
    QTest::keyClick(window.get(), Qt::Key_Space);
    QTest::qWait(200);
    QTest::keyClick(window.get(), Qt::Key_Space);
  });
  act([&] { QTest::keyClick(window.get(), Qt::Key_Right); });
  act([&] { QTest::keyClick(window.get(), Qt::Key_Z, Qt::ControlModifier); });
  // A plot dock floated (its native view moves to a window of its own), played over, docked.
  auto* plotDock = window->findChild<QDockWidget*>("plot0");
  ASSERT_NE(plotDock, nullptr);
  act([&] { plotDock->setFloating(true); });
  act([&] {
    const int painted = window->plotView(MainWindow::TrajectoryPlot).framesPainted();
    window->seek(30);
    QTest::qWait(100);
    EXPECT_GT(window->plotView(MainWindow::TrajectoryPlot).framesPainted(), painted);
  });
  act([&] { plotDock->setFloating(false); });
  EXPECT_GE(actions, 20);
  EXPECT_TRUE(window->lastError().isEmpty()) << window->lastError().toStdString();
  for (const auto& w : warnings()) ADD_FAILURE() << w;
  // Exports never touch the input and leave no partial files.
  for (const auto& e : fs::directory_iterator(tmp.path().toStdString()))
    EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
}

}  // namespace

int main(int argc, char** argv) {
  // Listing tests (gtest_discover_tests at build time) needs no display.
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]).rfind("--gtest_list_tests", 0) == 0)
      qputenv("QT_QPA_PLATFORM", "offscreen");
  QSurfaceFormat::setDefaultFormat(trajex::gui::vtkSurfaceFormat());
  QTemporaryDir settings;
  QSettings::setDefaultFormat(QSettings::IniFormat);
  QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settings.path());
  QApplication app(argc, argv);
  QApplication::setOrganizationName("trajex-tests");
  qInstallMessageHandler(messageHandler);
  vtkNew<CapturingOutputWindow> vtkWarnings;
  vtkOutputWindow::SetInstance(vtkWarnings);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
