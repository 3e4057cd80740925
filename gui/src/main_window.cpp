#include "main_window.h"

#include <vtkCamera.h>
#include <vtkRenderer.h>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDateTime>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QDragEnterEvent>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSlider>
#include <QSpinBox>
#include <QStatusBar>
#include <QStyle>
#include <QTimer>
#include <QToolBar>
#include <QToolButton>
#include <QTreeWidget>
#include <QUndoStack>
#include <QVBoxLayout>
#include <filesystem>

#include "trajex/core/error.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/io/formats.h"
#include "trajex/core/io/reader.h"
#include "trajex/vis/chart_view.h"
#include "trajex/vis/offscreen.h"
#include "trajex/vis/plots.h"
#include "trajex/vis/scene_view.h"
#include "undo_commands.h"
#include "vtk_view_widget.h"

namespace trajex::gui {

namespace fs = std::filesystem;

MainWindow::MainWindow(VtkSurface surface, QWidget* parent)
    : QMainWindow(parent), surface_(surface), undo_(new QUndoStack(this)) {
  setWindowTitle("trajex");
  setAcceptDrops(true);
  setDockNestingEnabled(true);
  view3d_ = new VtkViewWidget(true, surface_, this);
  setCentralWidget(view3d_);
  connect(&view3d_->vtk(), &VtkBridge::clicked, this, &MainWindow::pickJoint);
  connect(&view3d_->vtk(), &VtkBridge::dragStarted, this, [this](double x, double y) {
    // The handle drawn nearest the press, within 15 pixels.
    draggedHandle_ = -1;
    double best = 15 * devicePixelRatioF();
    for (int h = 0; scene_ && h < static_cast<int>(handles_.size()); ++h) {
      const double d = (scene_->toPixel(handles_[h].point) - Eigen::Vector2d(x, y)).norm();
      if (d < best) {
        best = d;
        draggedHandle_ = h;
      }
    }
  });
  connect(&view3d_->vtk(), &VtkBridge::dragged, this, [this](double x, double y) {
    if (draggedHandle_ < 0 || !scene_) return;
    handles_[draggedHandle_].point = scene_->fromPixel({x, y}, handles_[draggedHandle_].point);
    scene_->moveHandle(draggedHandle_, handles_[draggedHandle_].point);
    view3d_->requestPaint();
  });
  connect(&view3d_->vtk(), &VtkBridge::dragFinished, this, [this](double x, double y) {
    if (draggedHandle_ >= 0) dragHandle(draggedHandle_, x, y);
    draggedHandle_ = -1;
  });
  connect(&view3d_->vtk(), &VtkBridge::painted, this, [this] {
    // Frames painted per second over the last second, for the status bar.
    const qint64 now = QDateTime::currentMSecsSinceEpoch();
    if (lastFpsSample_ == 0) lastFpsSample_ = now;
    if (now - lastFpsSample_ >= 1000) {
      measuredFps_ = 1000.0 * (view3d_->framesPainted() - paintsAtLastSecond_) /
                     static_cast<double>(now - lastFpsSample_);
      paintsAtLastSecond_ = view3d_->framesPainted();
      lastFpsSample_ = now;
      updateStatus();
    }
  });

  joints_ = new QTreeWidget(this);
  joints_->setHeaderLabels({"Joint"});
  connect(joints_, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem* item) {
    if (!item || item->text(0) == selectedJoint_) return;
    selectedJoint_ = item->text(0);
    rebuildScene();
    rebuildPlots();
  });
  auto* jointDock = new QDockWidget("Joints", this);
  jointDock->setObjectName("joints");
  jointDock->setWidget(joints_);
  addDockWidget(Qt::LeftDockWidgetArea, jointDock);

  buildTimeline();
  buildPlots();
  auto* exaggerate = new QDockWidget("Exaggerate", this);
  exaggerate->setObjectName("exaggerate");
  exaggerate->setWidget(buildExaggerationPanel());
  auto* characters = new QDockWidget("Characters", this);
  characters->setObjectName("characters");
  characters->setWidget(buildCharactersPanel());
  auto* segments = new QDockWidget("Segments", this);
  segments->setObjectName("segments");
  segments->setWidget(buildSegmentationPanel());
  addDockWidget(Qt::RightDockWidgetArea, exaggerate);
  tabifyDockWidget(exaggerate, characters);
  tabifyDockWidget(characters, segments);
  exaggerate->raise();
  buildMenus();

  progress_ = new QProgressBar(this);
  progress_->setRange(0, 100);
  progress_->setMaximumWidth(200);
  progress_->hide();
  cancelButton_ = new QPushButton("Cancel", this);
  cancelButton_->hide();
  connect(cancelButton_, &QPushButton::clicked, this, [this] { session_.cancel(); });
  statusLabel_ = new QLabel(this);
  statusBar()->addWidget(statusLabel_, 1);
  statusBar()->addPermanentWidget(progress_);
  statusBar()->addPermanentWidget(cancelButton_);

  connect(&session_, &Session::buildStarted, this, [this] {
    progress_->setValue(0);
    progress_->show();
    cancelButton_->show();
  });
  connect(&session_, &Session::buildProgress, this,
          [this](double f) { progress_->setValue(static_cast<int>(100 * f)); });
  connect(&session_, &Session::built, this, &MainWindow::onBuilt);
  connect(&session_, &Session::buildFailed, this, [this](const QString& message) {
    progress_->hide();
    cancelButton_->hide();
    fail("Cannot build the scene", message);
  });
  connect(&session_, &Session::buildCancelled, this, [this] {
    progress_->hide();
    cancelButton_->hide();
    statusBar()->showMessage("Cancelled; the view shows the last result", 4000);
  });
  connect(&session_, &Session::segmentsChanged, this, [this] {
    refreshSegmentsTable();
    rebuildSegmentPlot();
  });
  connect(undo_, &QUndoStack::cleanChanged, this,
          [this](bool clean) { setWindowModified(!clean); });

  QSettings settings;
  restoreGeometry(settings.value("window/geometry").toByteArray());
  restoreState(settings.value("window/state").toByteArray());
  refreshRecentMenu();
  updateStatus();
}

MainWindow::~MainWindow() {
  session_.cancel();
  session_.waitForBuild();
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu("&File");
  file->addAction("&Open take…", QKeySequence::Open, this, [this] {
    if (!confirmDiscard()) return;
    const QString path = QFileDialog::getOpenFileName(
        this, "Open a take", QString(),
        QString("Takes (%1);;All files (*)")
            .arg(QString::fromStdString(core::io::takeFilePatterns())));
    if (!path.isEmpty()) openFile(path);
  });
  recentMenu_ = file->addMenu("Open &recent");
  file->addAction("Open &scene…", this, [this] {
    if (!confirmDiscard()) return;
    const QString path =
        QFileDialog::getOpenFileName(this, "Open a scene", QString(), "Scenes (*.json)");
    if (!path.isEmpty()) openScene(path);
  });
  file->addAction("&Save scene", QKeySequence::Save, this, [this] {
    QString path = session_.scenePath();
    if (path.isEmpty())
      path = QFileDialog::getSaveFileName(this, "Save the scene", QString(), "Scenes (*.json)");
    if (!path.isEmpty()) saveScene(path);
  });
  file->addAction("Save scene &as…", QKeySequence::SaveAs, this, [this] {
    const QString path =
        QFileDialog::getSaveFileName(this, "Save the scene", QString(), "Scenes (*.json)");
    if (!path.isEmpty()) saveScene(path);
  });
  file->addSeparator();
  QMenu* exportMenu = file->addMenu("&Export");
  exportMenu->addAction("Character as &BVH…", this, [this] {
    const int row = std::max(0, characterList_->currentRow());
    const QString path = QFileDialog::getSaveFileName(this, "Export BVH", QString(), "BVH (*.bvh)");
    if (!path.isEmpty()) exportBvh(row, path);
  });
  exportMenu->addAction("3D view as &PNG…", this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, "Export PNG", QString(), "PNG (*.png)");
    if (!path.isEmpty()) exportViewPng(path);
  });
  exportMenu->addAction("Plots as P&NG…", this, [this] {
    const QString path =
        QFileDialog::getSaveFileName(this, "Export plot", QString(), "PNG (*.png)");
    if (path.isEmpty()) return;
    for (int p = 0; p < PlotCount; ++p)
      exportPlotPng(p, QString(path).replace(".png", QString("_%1.png").arg(p)));
  });
  exportMenu->addAction("&Video of frames…", this, [this] {
    bool ok = false;
    const QString range = QInputDialog::getText(
        this, "Export video", "Frames (first:last, 0-based):", QLineEdit::Normal,
        QString("0:%1").arg(std::max(0, frameCount() - 1)), &ok);
    if (!ok) return;
    const QStringList parts = range.split(':');
    const int first = parts.value(0).toInt(), last = parts.value(1).toInt();
    if (parts.size() != 2 || first < 0 || last <= first || last >= frameCount()) {
      fail("Export video",
           "expected first:last inside the take, e.g. 0:" + QString::number(frameCount() - 1));
      return;
    }
    const QString path =
        QFileDialog::getSaveFileName(this, "Export video", QString(), "Ogg Theora (*.ogv)");
    if (!path.isEmpty()) exportVideo(first, last, path);
  });
  file->addSeparator();
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);

  QMenu* edit = menuBar()->addMenu("&Edit");
  QAction* undo = undo_->createUndoAction(this, "&Undo");
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = undo_->createRedoAction(this, "&Redo");
  redo->setShortcut(QKeySequence::Redo);
  edit->addAction(undo);
  edit->addAction(redo);

  QMenu* view = menuBar()->addMenu("&View");
  QAction* trajectories = view->addAction("Show &trajectories");
  trajectories->setCheckable(true);
  trajectories->setChecked(true);
  connect(trajectories, &QAction::toggled, this, &MainWindow::setShowTrajectories);
  QAction* original = view->addAction("Show the &original over the result");
  original->setCheckable(true);
  original->setChecked(true);
  connect(original, &QAction::toggled, this, [this](bool on) {
    showOriginal_ = on;
    rebuildScene();
  });
  view->addAction("&Reset camera", QKeySequence("R"), this, [this] {
    cameraFramed_ = false;
    rebuildScene();
  });

  QMenu* playback = menuBar()->addMenu("&Playback");
  playback->addAction("&Play / pause", QKeySequence(Qt::Key_Space), this,
                      [this] { play(!playing()); });
  playback->addAction("Step &forward", QKeySequence(Qt::Key_Right), this, [this] { step(1); });
  playback->addAction("Step &back", QKeySequence(Qt::Key_Left), this, [this] { step(-1); });
  playback->addAction("To the &start", QKeySequence(Qt::Key_Home), this, [this] { seek(0); });
  playback->addAction("To the &end", QKeySequence(Qt::Key_End), this,
                      [this] { seek(frameCount() - 1); });

  QMenu* help = menuBar()->addMenu("&Help");
  help->addAction("&About trajex", this, [this] {
    QMessageBox::about(this, "trajex",
                       "trajex — motion-capture analysis and stylisation.\n"
                       "Exaggeration after the inverted-LoG trajectory filter and the cartoon "
                       "animation filter (Wang et al. 2006); segmentation compared with Barbič et "
                       "al. 2004.");
  });
}

void MainWindow::buildTimeline() {
  // A toolbar under everything, the width of the window, like a video editor's transport.
  auto* panel = new QWidget(this);
  auto* row = new QHBoxLayout(panel);
  row->setContentsMargins(4, 2, 4, 2);
  auto button = [&](QStyle::StandardPixmap icon, const QString& tip) {
    auto* b = new QToolButton(panel);
    b->setIcon(style()->standardIcon(icon));
    b->setToolTip(tip);
    row->addWidget(b);
    return b;
  };
  connect(button(QStyle::SP_MediaSkipBackward, "To the start (Home)"), &QToolButton::clicked, this,
          [this] { seek(0); });
  connect(button(QStyle::SP_MediaSeekBackward, "Step back (Left)"), &QToolButton::clicked, this,
          [this] { step(-1); });
  playButton_ = button(QStyle::SP_MediaPlay, "Play / pause (Space)");
  playButton_->setCheckable(true);
  connect(playButton_, &QToolButton::toggled, this, &MainWindow::play);
  connect(button(QStyle::SP_MediaSeekForward, "Step forward (Right)"), &QToolButton::clicked, this,
          [this] { step(1); });
  slider_ = new QSlider(Qt::Horizontal, panel);
  slider_->setRange(0, 0);
  row->addWidget(slider_, 1);
  connect(slider_, &QSlider::valueChanged, this, [this](int f) {
    if (f != frame_) seek(f);
  });
  frameLabel_ = new QLabel("frame 0", panel);
  frameLabel_->setMinimumWidth(150);
  row->addWidget(frameLabel_);
  speedBox_ = new QComboBox(panel);
  for (const char* s : {"0.25×", "0.5×", "1×", "2×", "4×"}) speedBox_->addItem(s);
  speedBox_->setCurrentIndex(2);
  connect(speedBox_, &QComboBox::currentIndexChanged, this, [this](int i) {
    static const double speeds[] = {0.25, 0.5, 1, 2, 4};
    speed_ = speeds[i];
  });
  row->addWidget(speedBox_);
  loopBox_ = new QCheckBox("Loop", panel);
  loopBox_->setChecked(true);
  connect(loopBox_, &QCheckBox::toggled, this, [this](bool on) { loop_ = on; });
  row->addWidget(loopBox_);
  auto* bar = new QToolBar("Timeline", this);
  bar->setObjectName("timeline");
  bar->setMovable(false);
  bar->addWidget(panel);
  addToolBar(Qt::BottomToolBarArea, bar);

  timer_ = new QTimer(this);
  timer_->setTimerType(Qt::PreciseTimer);
  timer_->setInterval(0);  // as fast as frames can be shown; the clock decides the frame
  connect(timer_, &QTimer::timeout, this, [this] {
    const qint64 now = QDateTime::currentMSecsSinceEpoch();
    playTime_ += speed_ * static_cast<double>(now - lastTick_) / 1000.0;
    lastTick_ = now;
    const int n = frameCount();
    if (n == 0) return;
    int f = static_cast<int>(playTime_ / frameTime());
    if (f >= n) {
      if (loop_) {
        playTime_ = 0;
        f = 0;
      } else {
        play(false);
        f = n - 1;
      }
    }
    if (f != frame_) {
      frame_ = f;
      updateFrameViews();
    }
  });
}

void MainWindow::buildPlots() {
  static const char* titles[] = {"Trajectory", "LoG response", "Bone length", "Segmentation cue"};
  QDockWidget* previous = nullptr;
  QDockWidget* first = nullptr;
  for (int p = 0; p < PlotCount; ++p) {
    plotViews_[p] = new VtkViewWidget(false, surface_, this);
    plotViews_[p]->setMinimumHeight(180);
    plotViews_[p]->vtk().setPlayhead([this, p]() -> std::optional<VtkBridge::Playhead> {
      if (!charts_[p] || frameCount() == 0) return std::nullopt;
      const double t = frame_ * frameTime();
      const auto [x, y0] = charts_[p]->toScreen(t, charts_[p]->yMin());
      const double y1 = charts_[p]->toScreen(t, charts_[p]->yMax()).second;
      return VtkBridge::Playhead{x, y0, y1};
    });
    connect(&plotViews_[p]->vtk(), &VtkBridge::clicked, this, [this, p](double x, double y) {
      // Clicking a plot seeks the timeline to the time under the mouse.
      if (!charts_[p]) return;
      const auto [t, value] = charts_[p]->fromScreen(x, y);
      (void)value;
      if (std::isfinite(t) && frameTime() > 0) seek(static_cast<int>(std::lround(t / frameTime())));
    });
    auto* dock = new QDockWidget(titles[p], this);
    dock->setObjectName(QString("plot%1").arg(p));
    dock->setWidget(plotViews_[p]);
    addDockWidget(Qt::BottomDockWidgetArea, dock);
    if (previous) tabifyDockWidget(previous, dock);
    previous = dock;
    if (p == 0) first = dock;
  }
  first->raise();  // the trajectory plot in front
}

double MainWindow::frameTime() const {
  const Build* b = session_.build();
  return b && !b->characters.empty() ? b->characters[0].take.motion.frameTime() : 1.0 / 120;
}

int MainWindow::frameCount() const {
  return scene_ ? scene_->frameCount() : 0;
}
bool MainWindow::playing() const {
  return timer_->isActive();
}

void MainWindow::fail(const QString& title, const QString& message) {
  lastError_ = message;
  statusBar()->showMessage(message, 8000);
  if (!quiet_) QMessageBox::critical(this, title, message);
}

bool MainWindow::confirmDiscard() {
  if (undo_->isClean() || quiet_) return true;
  const auto answer = QMessageBox::question(
      this, "Unsaved changes", "The scene has changes that are not saved. Discard them?",
      QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Cancel);
  return answer == QMessageBox::Discard;
}

bool MainWindow::openFile(const QString& path) {
  scene::Scene s;
  scene::CharacterSpec c;
  c.file = QFileInfo(path).absoluteFilePath().toStdString();
  c.name = QFileInfo(path).completeBaseName().toStdString();
  s.characters.push_back(c);
  // Reading the take here, not only on the worker, gives the dialog its file and line at once.
  try {
    core::io::readTake(c.file);
  } catch (const std::exception& e) {
    fail("Cannot open " + QFileInfo(path).fileName(), QString::fromStdString(e.what()));
    return false;
  }
  startDocument(s, path, {});
  return true;
}

void MainWindow::startDocument(const scene::Scene& s, const QString& path,
                               const QString& scenePath) {
  undo_->clear();
  session_.setScenePath(scenePath);
  session_.setSegments({});
  session_.setCue({});
  cameraFramed_ = false;
  frame_ = 0;
  session_.setScene(s);
  addRecent(path);
  setWindowTitle(QFileInfo(path).fileName() + "[*] — trajex");
}

bool MainWindow::openScene(const QString& path) {
  try {
    const scene::Scene s = scene::readScene(path.toStdString());
    if (s.characters.empty())
      throw core::InputError(path.toStdString(), 0, "the scene has no characters");
    startDocument(s, path, path);
    return true;
  } catch (const std::exception& e) {
    fail("Cannot open the scene", QString::fromStdString(e.what()));
    return false;
  }
}

bool MainWindow::saveScene(const QString& path) {
  try {
    for (const auto& c : session_.scene().characters)
      if (fs::exists(path.toStdString()) && fs::equivalent(path.toStdString(), c.file))
        throw core::InputError(path.toStdString(), 0, "refusing to overwrite an input file");
    scene::writeScene(session_.scene(), path.toStdString());
    session_.setScenePath(path);
    undo_->setClean();
    statusBar()->showMessage("Saved " + path, 4000);
    return true;
  } catch (const std::exception& e) {
    fail("Cannot save the scene", QString::fromStdString(e.what()));
    return false;
  }
}

void MainWindow::addRecent(const QString& path) {
  QSettings settings;
  QStringList recent = settings.value("recent").toStringList();
  recent.removeAll(QFileInfo(path).absoluteFilePath());
  recent.prepend(QFileInfo(path).absoluteFilePath());
  while (recent.size() > 8) recent.removeLast();
  settings.setValue("recent", recent);
  refreshRecentMenu();
}

void MainWindow::refreshRecentMenu() {
  recentMenu_->clear();
  for (const QString& path : QSettings().value("recent").toStringList())
    recentMenu_->addAction(path, this, [this, path] {
      if (!confirmDiscard()) return;
      path.endsWith(".json") ? openScene(path) : openFile(path);
    });
  recentMenu_->setEnabled(!recentMenu_->isEmpty());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!confirmDiscard()) {
    event->ignore();
    return;
  }
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
  event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  const auto urls = event->mimeData()->urls();
  if (urls.isEmpty() || !confirmDiscard()) return;
  const QString path = urls.front().toLocalFile();
  path.endsWith(".json") ? openScene(path) : openFile(path);
}

void MainWindow::onBuilt() {
  progress_->hide();
  cancelButton_->hide();
  const Build* b = session_.build();
  if (!b || b->characters.empty()) return;
  // The joint tree of the first character.
  const core::Skeleton& s = b->characters[0].take.skeleton;
  if (joints_->topLevelItemCount() == 0 ||
      joints_->property("skeleton").toString() !=
          QString::fromStdString(session_.scene().characters[0].file)) {
    joints_->blockSignals(true);
    joints_->clear();
    std::vector<QTreeWidgetItem*> items(s.jointCount());
    for (int j = 0; j < s.jointCount(); ++j) {
      items[j] =
          s.parent(j) < 0 ? new QTreeWidgetItem(joints_) : new QTreeWidgetItem(items[s.parent(j)]);
      items[j]->setText(0, QString::fromStdString(s.name(j)));
    }
    joints_->expandAll();
    joints_->setProperty("skeleton", QString::fromStdString(session_.scene().characters[0].file));
    joints_->blockSignals(false);
    if (selectedJoint_.isEmpty() || !s.find(selectedJoint_.toStdString())) {
      for (const char* name : {"rwrist", "RightWrist", "RightHand", "Hand_R"})
        if (s.find(name)) {
          selectedJoint_ = name;
          break;
        }
      if (selectedJoint_.isEmpty())
        selectedJoint_ = QString::fromStdString(s.name(s.jointCount() - 1));
    }
  }
  refreshCharactersList();
  rebuildScene();
  rebuildPlots();
  slider_->blockSignals(true);
  slider_->setRange(0, std::max(0, frameCount() - 1));
  if (stretchLast_->maximum() != std::max(0, frameCount() - 1)) {  // a new take
    stretchFirst_->setRange(0, std::max(0, frameCount() - 1));
    stretchLast_->setRange(0, std::max(0, frameCount() - 1));
    stretchLast_->setValue(std::max(0, frameCount() - 1));
  }
  slider_->blockSignals(false);
  seek(std::min(frame_, std::max(0, frameCount() - 1)));
  statusBar()->showMessage(
      QString("Built %1 character(s) in %2 s").arg(b->characters.size()).arg(b->seconds, 0, 'f', 2),
      4000);
}

void MainWindow::rebuildScene() {
  const Build* b = session_.build();
  if (!b) return;
  // The camera is kept across rebuilds (so edits do not move the view) unless asked.
  auto next = std::make_unique<vis::SceneView>();
  for (const BuiltCharacter& c : b->characters) {
    vis::CharacterInput ci;
    ci.name = c.name;
    ci.parents.assign(c.take.skeleton.parents().begin(), c.take.skeleton.parents().end());
    for (int j = 0; j < c.take.skeleton.jointCount(); ++j)
      ci.jointNames.push_back(c.take.skeleton.name(j));
    ci.positions = c.positions;
    const int index = next->addCharacter(std::move(ci));
    if (showTrajectories_ && !selectedJoint_.isEmpty())
      if (const auto j = c.take.skeleton.find(selectedJoint_.toStdString()))
        next->addTrajectory(index, *j, c.positions, 0, c.positions.frameCount() - 1,
                            vis::TrajectoryStyle::Modified);
  }
  // The exaggerated character's take before exaggeration, placed as the scene places the
  // character (scene::placement): its path in grey
  // and, optionally, its skeleton translucent over the result.
  if (b->filterTargets &&
      b->characters[0].positions.frameCount() == b->primaryPositions.frameCount()) {
    const Eigen::Isometry3d where = scene::placement(session_.scene().characters[0]);
    core::Trajectories original = b->primaryPositions;
    for (int f = 0; f < original.frameCount(); ++f)
      for (int k = 0; k < original.jointCount(); ++k)
        original.setPosition(k, f, where * original.position(k, f));
    if (showTrajectories_ && !selectedJoint_.isEmpty())
      if (const auto j = b->primary.skeleton.find(selectedJoint_.toStdString()))
        next->addTrajectory(0, *j, original, 0, original.frameCount() - 1,
                            vis::TrajectoryStyle::Original);
    if (showOriginal_) {
      vis::CharacterInput reference;
      reference.name = "original";
      reference.parents.assign(b->primary.skeleton.parents().begin(),
                               b->primary.skeleton.parents().end());
      reference.positions = std::move(original);
      reference.reference = true;
      next->addCharacter(std::move(reference));  // last, so the others keep their colours
    }
  }
  // End-point handles: where the moved joints end (before IK), placed like the character.
  handles_.clear();
  const auto& first = session_.scene().characters[0];
  if (first.exaggerate && first.exaggerate->movesEndPoints() && b->filterTargets) {
    const auto& e = *first.exaggerate;
    const int last = e.last < 0 ? b->filterTargets->frameCount() - 1 : e.last;
    std::vector<std::string> joints = e.joints;
    if (!e.targets.empty()) {
      joints.clear();
      for (const auto& t : e.targets) joints.push_back(t.first);
    }
    const Eigen::Isometry3d where = scene::placement(first);
    for (const std::string& name : joints)
      if (const auto j = b->primary.skeleton.find(name)) {
        const Eigen::Vector3d p = where * b->filterTargets->position(*j, last);
        next->addHandle(p, vis::kTargetMarker);
        handles_.push_back({name, p});
      }
  }
  next->setFrame(frame_);
  view3d_->setRenderer(next->renderer());
  if (!cameraFramed_ || !scene_) {
    next->frameCamera(
        0, next->frameCount() - 1,
        static_cast<double>(std::max(1, view3d_->width())) / std::max(1, view3d_->height()));
    cameraFramed_ = true;
  } else {
    next->renderer()->GetActiveCamera()->DeepCopy(scene_->renderer()->GetActiveCamera());
    next->renderer()->ResetCameraClippingRange();
  }
  scene_ = std::move(next);
  view3d_->requestPaint();
}

void MainWindow::rebuildPlots() {
  const Build* b = session_.build();
  if (!b) return;
  vis::PlotContext context;
  for (int j = 0; j < b->primary.skeleton.jointCount(); ++j)
    context.jointNames.push_back(b->primary.skeleton.name(j));
  context.frameTime = b->primary.motion.frameTime();
  context.unit = vis::lengthUnitLabel(b->primary.skeleton.lengthUnit().metresPerUnit);
  if (const auto& e = session_.scene().characters[0].exaggerate; e && e->movesEndPoints())
    context.modifiedLabel = "end points moved";
  const auto joint = b->primary.skeleton.find(selectedJoint_.toStdString());
  const std::vector<int> joints = joint ? std::vector<int>{*joint} : std::vector<int>{0};
  const double fps = b->primary.motion.fps();
  auto install = [&](int p, std::unique_ptr<vis::ChartView> chart) {
    plotViews_[p]->setRenderer(chart->renderer());
    charts_[p] = std::move(chart);
  };
  try {
    auto trajectory = std::make_unique<vis::ChartView>(devicePixelRatioF());
    plotTrajectories(*trajectory, context, b->primaryPositions, b->filterTargets, joints);
    install(TrajectoryPlot, std::move(trajectory));
    auto response = std::make_unique<vis::ChartView>(devicePixelRatioF());
    const core::Sigma sigma{sigmaBox_->value(), core::SigmaUnit::Seconds};
    context.title = QString("LoG response, sigma %1 s").arg(sigmaBox_->value()).toStdString();
    plotResponses(*response, context, core::logResponse(b->primaryPositions, sigma, fps), joints);
    install(ResponsePlot, std::move(response));
    auto bones = std::make_unique<vis::ChartView>(devicePixelRatioF());
    context.title = b->bonesBeforeIk ? "Bone-length change: filtered (solid), after IK (dashed)"
                                     : "Bone-length change (exaggerate to see it)";
    if (b->bonesBeforeIk)
      plotBoneLengths(*bones, context, *b->bonesBeforeIk, b->bonesAfterIk, {});
    else
      bones->finish();
    install(BoneLengthPlot, std::move(bones));
  } catch (const std::exception& e) {
    fail("Cannot plot", QString::fromStdString(e.what()));
  }
  rebuildSegmentPlot();
}

void MainWindow::rebuildSegmentPlot() {
  const Build* b = session_.build();
  if (!b) return;
  auto chart = std::make_unique<vis::ChartView>(devicePixelRatioF());
  vis::PlotContext context;
  context.frameTime = b->primary.motion.frameTime();
  std::vector<segmentation::Segment> segments;
  std::vector<std::string> names;
  for (const auto& s : session_.segments()) {
    segments.push_back({s.first, s.last, 1});
    names.push_back(s.label);
  }
  if (!session_.cue().values.empty()) {
    context.title = "Segmentation cue and segments";
    plotSegments(*chart, context, session_.cue(), segments, names);
  } else {
    chart->setTitle("Segmentation cue (run a segmentation)");
    chart->finish();
  }
  plotViews_[SegmentPlot]->setRenderer(chart->renderer());
  charts_[SegmentPlot] = std::move(chart);
  // Band labels need the chart's layout: place them after the next paint.
  QTimer::singleShot(0, this, [this] {
    if (charts_[SegmentPlot]) {
      plotViews_[SegmentPlot]->repaint();
      charts_[SegmentPlot]->placeLabels();
      plotViews_[SegmentPlot]->update();
    }
  });
}

void MainWindow::dragHandle(int handle, double x, double y) {
  if (handle < 0 || handle >= static_cast<int>(handles_.size()) || !scene_) return;
  handles_[handle].point = scene_->fromPixel({x, y}, handles_[handle].point);
  // Every handle becomes an absolute target, in the take's own coordinates (the scene turns and
  // offsets the character; undo that).
  const auto& first = session_.scene().characters[0];
  const Eigen::Isometry3d fromScene = scene::placement(first).inverse();
  std::vector<std::pair<std::string, Eigen::Vector3d>> targets;
  for (const Handle& h : handles_) targets.emplace_back(h.joint, fromScene * h.point);
  const auto& e = *first.exaggerate;
  setTargets(targets, e.first, e.last);
}

void MainWindow::seek(int f) {
  const int n = frameCount();
  frame_ = n > 0 ? std::clamp(f, 0, n - 1) : 0;
  playTime_ = frame_ * frameTime();
  updateFrameViews();
}

void MainWindow::step(int frames) {
  play(false);
  seek(frame_ + frames);
}

void MainWindow::play(bool on) {
  if (on == timer_->isActive()) return;
  playButton_->blockSignals(true);
  playButton_->setChecked(on);
  playButton_->setIcon(style()->standardIcon(on ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
  playButton_->blockSignals(false);
  if (on) {
    if (frame_ >= frameCount() - 1) frame_ = 0;
    playTime_ = frame_ * frameTime();
    lastTick_ = QDateTime::currentMSecsSinceEpoch();
    timer_->start();
  } else {
    timer_->stop();
    updateFrameViews();  // the slider, status and plots show the frame playback stopped at
  }
}

void MainWindow::setLoop(bool on) {
  loopBox_->setChecked(on);
}

void MainWindow::setSpeed(double speed) {
  static const double speeds[] = {0.25, 0.5, 1, 2, 4};
  for (int i = 0; i < 5; ++i)
    if (std::abs(speeds[i] - speed) < 1e-9) speedBox_->setCurrentIndex(i);
}

void MainWindow::updateFrameViews() {
  if (scene_) scene_->setFrame(frame_);
  view3d_->requestPaint();
  // While playing, the 3D view shows every frame it can, the plots' playheads follow 30 times a
  // second and the slider and status texts 10 times. Moving a playhead shows the chart's last
  // frame again with the line over it (no render of the chart), but even that is a pass over
  // the plot's pixels with a software rasterizer. Hidden plot docks do not paint at all.
  const qint64 now = QDateTime::currentMSecsSinceEpoch();
  if (!playing() || now - lastPlayheadUpdate_ >= 33) {
    lastPlayheadUpdate_ = now;
    for (int p = 0; p < PlotCount; ++p)
      if (charts_[p] && plotViews_[p]->isVisible()) plotViews_[p]->vtk().requestPlayhead();
  }
  if (!playing() || now - lastStatusUpdate_ >= 100) {
    lastStatusUpdate_ = now;
    slider_->blockSignals(true);
    slider_->setValue(frame_);
    slider_->blockSignals(false);
    updateStatus();
  }
}

void MainWindow::updateStatus() {
  const int n = frameCount();
  frameLabel_->setText(QString("frame %1 / %2  %3 s")
                           .arg(frame_)
                           .arg(std::max(0, n - 1))
                           .arg(frame_ * frameTime(), 0, 'f', 3));
  statusLabel_->setText(QString("frame %1  |  %2 s  |  %3 fps  |  joint %4")
                            .arg(frame_)
                            .arg(frame_ * frameTime(), 0, 'f', 3)
                            .arg(measuredFps_, 0, 'f', 1)
                            .arg(selectedJoint_.isEmpty() ? "-" : selectedJoint_));
}

void MainWindow::pickJoint(double x, double y) {
  if (!scene_) return;
  // The joint drawn nearest the click, within 15 pixels.
  double best = 15 * devicePixelRatioF();
  int bestCharacter = -1, bestJoint = -1;
  const Build* b = session_.build();
  for (int c = 0; b && c < static_cast<int>(b->characters.size()); ++c)
    for (int j = 0; j < b->characters[c].positions.jointCount(); ++j) {
      const Eigen::Vector2d p = scene_->toPixel(scene_->jointPosition(c, j));
      const double d = (p - Eigen::Vector2d(x, y)).norm();
      if (d < best) {
        best = d;
        bestCharacter = c;
        bestJoint = j;
      }
    }
  if (bestJoint < 0) return;
  const QString name =
      QString::fromStdString(b->characters[bestCharacter].take.skeleton.name(bestJoint));
  statusBar()->showMessage(
      QString("Picked %1 of %2")
          .arg(name, QString::fromStdString(b->characters[bestCharacter].name)),
      4000);
  selectJoint(name);
}

void MainWindow::selectJoint(const QString& name) {
  const auto found = joints_->findItems(name, Qt::MatchExactly | Qt::MatchRecursive);
  if (!found.isEmpty()) joints_->setCurrentItem(found.front());
}

void MainWindow::setShowTrajectories(bool on) {
  showTrajectories_ = on;
  rebuildScene();
}

bool MainWindow::writeImage(const QImage& image, const QString& path) {
  // Through a temporary file renamed into place: never a partial image.
  const QString temporary = path + ".partial.png";
  if (image.isNull() || !image.save(temporary, "PNG")) {
    QFile::remove(temporary);
    fail("Cannot export", "cannot write " + path);
    return false;
  }
  std::error_code ec;
  fs::rename(temporary.toStdString(), path.toStdString(), ec);
  if (ec) {
    QFile::remove(temporary);
    fail("Cannot export", "cannot write " + path + ": " + QString::fromStdString(ec.message()));
    return false;
  }
  return true;
}

bool MainWindow::exportViewPng(const QString& path) {
  return writeImage(view3d_->grabFramebuffer(), path);
}

QImage MainWindow::screenshot() {
  QImage image = grab().toImage();
  // Views in native windows are not part of what QWidget::grab() draws: every view's frame is
  // drawn in (for widget views, over the same pixels).
  QPainter painter(&image);
  for (VtkViewWidget* view : findChildren<VtkViewWidget*>())
    if (view->isVisible())
      painter.drawImage(QRect(view->mapTo(this, QPoint(0, 0)), view->size()),
                        view->grabFramebuffer());
  return image;
}

bool MainWindow::exportPlotPng(int plot, const QString& path) {
  return writeImage(plotViews_[plot]->grabFramebuffer(), path);
}

bool MainWindow::exportBvh(int character, const QString& path) {
  const Build* b = session_.build();
  try {
    if (!b || character < 0 || character >= static_cast<int>(b->characters.size()))
      throw core::InputError(path.toStdString(), 0, "no such character to export");
    for (const auto& c : session_.scene().characters)
      if (fs::exists(path.toStdString()) && fs::equivalent(path.toStdString(), c.file))
        throw core::InputError(path.toStdString(), 0, "refusing to overwrite an input file");
    const auto& c = b->characters[character];
    core::io::writeBvh(path.toStdString(), c.take.skeleton, c.take.motion);
    statusBar()->showMessage("Wrote " + path, 4000);
    return true;
  } catch (const std::exception& e) {
    fail("Cannot export", QString::fromStdString(e.what()));
    return false;
  }
}

bool MainWindow::exportVideo(int first, int last, const QString& path) {
  const Build* b = session_.build();
  if (!b) return false;
  try {
    // A scene of its own for the offscreen window: a renderer lives in one window at a time.
    vis::OffscreenWindow window(1280, 720);
    vis::SceneView view;
    for (const BuiltCharacter& c : b->characters) {
      vis::CharacterInput ci;
      ci.parents.assign(c.take.skeleton.parents().begin(), c.take.skeleton.parents().end());
      ci.positions = c.positions;
      view.addCharacter(std::move(ci));
    }
    window.show(view.renderer());
    view.frameCamera(first, last, window.aspect());
    // Real time at the take's rate, or 30 fps for faster takes (CMU's 120 fps).
    const double videoFps = 1 / frameTime() > 60 ? 30 : 1 / frameTime();
    vis::VideoWriter writer(path.toStdString(), videoFps);
    progress_->show();
    for (int k = 0; k / videoFps <= (last - first) * frameTime() + 1e-9; ++k) {
      view.setFrame(first + static_cast<int>(std::lround(k / videoFps / frameTime())));
      writer.add(window.capture());
      progress_->setValue(
          static_cast<int>(100.0 * k / videoFps / std::max(1e-9, (last - first) * frameTime())));
      QCoreApplication::processEvents(QEventLoop::ExcludeUserInputEvents);
    }
    writer.finish();
    progress_->hide();
    statusBar()->showMessage("Wrote " + path, 4000);
    return true;
  } catch (const std::exception& e) {
    progress_->hide();
    fail("Cannot export the video", QString::fromStdString(e.what()));
    return false;
  }
}

}  // namespace trajex::gui
