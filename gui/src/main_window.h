#pragma once

// trajex-gui's main window, assembled from its parts: the 3D view (SceneViewport) in the
// middle, docks with the joint tree, the plots and the Exaggerate, Characters and Segments
// panels, the timeline underneath, the menus, the status bar and the file actions. The parts
// work on one Document (session, undo history, frame, selected joint) and follow its signals;
// the public actions below are what a user (or a test) does, forwarded to the part that does it.

#include <Eigen/Core>
#include <QMainWindow>
#include <QStringList>
#include <memory>

#include "document.h"
#include "ui_steps.h"
#include "vtk_view_widget.h"

class QLabel;
class QMenu;
class QProgressBar;
class QPushButton;
class QUndoStack;

namespace trajex::vis {
class ChartView;
class SceneView;
}  // namespace trajex::vis

namespace trajex::gui {

class CharactersPanel;
class ExaggerationPanel;
class Playback;
class Plots;
class SceneViewport;
class SegmentsPanel;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  // The VTK views are drawn on native windows unless `surface` says otherwise (see
  // vtk_view_widget.h).
  explicit MainWindow(VtkSurface surface = VtkSurface::NativeWindow, QWidget* parent = nullptr);
  ~MainWindow() override;

  // The actions a user (or a test) takes; each reports errors in a dialog unless `quiet`.
  bool openFile(const QString& path);
  bool openScene(const QString& path);
  bool saveScene(const QString& path) { return document_.saveScene(path); }
  void setExaggeration(const QString& mode, double sigmaS, double amount, bool keepFeet) {
    document_.setExaggeration(mode, sigmaS, amount, keepFeet);
  }
  void removeExaggeration() { document_.removeExaggeration(); }
  // End points of `joints` over frames [first, last] moved to K times their chord.
  void setStretch(const QStringList& joints, int first, int last, double factor);
  // End-point targets (the take's own coordinates) for joints over frames [first, last].
  void setTargets(const std::vector<std::pair<std::string, Eigen::Vector3d>>& targets, int first,
                  int last);
  // Moves end-point handle `handle` to under pixel (x, y) (VTK display pixels), as a Ctrl-drag
  // in the 3D view does, and makes the moved end points the targets.
  void dragHandle(int handle, double x, double y);
  int handleCount() const;
  std::string handleJoint(int handle) const;
  void addChild(double age, const QString& method) { document_.addChild(age, method); }
  void addTake(const QString& path) { document_.addTake(path); }
  void placeCharacter(int index, double dx, double dz, double headingDeg, double timeOffsetS) {
    document_.placeCharacter(index, dx, dz, headingDeg, timeOffsetS);
  }
  void removeCharacter(int index) { document_.removeCharacter(index); }
  // On a worker thread: the segments arrive (one undo step) when it is done.
  void runSegmentation(const QString& method, double minLengthS, double threshold,
                       bool joinTransitions = true) {
    document_.runSegmentation(method, minLengthS, threshold, joinTransitions);
  }
  void mergeSegmentWithNext(int index) { document_.mergeSegmentWithNext(index); }
  void splitSegmentAt(int frame) { document_.splitSegmentAt(frame); }
  void deleteSegment(int index) { document_.deleteSegment(index); }
  void renameSegment(int index, const QString& label) { document_.renameSegment(index, label); }
  bool exportSegmentsCsv(const QString& path) { return document_.exportSegmentsCsv(path); }
  bool exportSegmentsJson(const QString& path) { return document_.exportSegmentsJson(path); }
  bool exportClips(const QString& folder) { return document_.exportClips(folder); }
  bool exportTake(int character, const QString& path,
                  core::OutputUnits units = core::OutputUnits::File) {
    return document_.exportTake(character, path, units);
  }
  bool exportScene(const QString& path) { return document_.exportScene(path); }
  bool exportViewPng(const QString& path);
  // The whole window as it looks, its VTK views included.
  QImage screenshot();
  bool exportPlotPng(int plot, const QString& path);
  bool exportVideo(int first, int last, const QString& path);
  QString compareWithLabels(const QString& labels, const QString& trial, double toleranceS);
  void seek(int frame) { document_.setFrame(frame); }
  void play(bool on);
  void step(int frames);
  void setLoop(bool on);
  void setSpeed(double speed);
  void selectJoint(const QString& name) { document_.selectJoint(name); }
  void setShowTrajectories(bool on) { document_.setShowTrajectories(on); }
  void setShowBodies(bool on) { document_.setShowBodies(on); }

  // State for tests and the status bar.
  Document& document() { return document_; }
  Session& session() { return document_.session(); }
  // Nothing left to do: no build or worker job running and every UI step after the last edit
  // done and drawn (tests and benchmarks wait for this).
  bool settled() { return !document_.session().busy() && document_.steps().idle(); }
  QUndoStack& undoStack() { return document_.undoStack(); }
  int frame() const { return document_.frame(); }
  int frameCount() const { return document_.frameCount(); }
  bool playing() const;
  VtkViewWidget& view3d();
  VtkViewWidget& plotView(int plot);
  vis::ChartView* chart(int plot);
  vis::SceneView* sceneView();
  QString selectedJoint() const { return document_.selectedJoint(); }
  QString lastError() const { return lastError_; }
  void setQuiet(bool quiet) { quiet_ = quiet; }
  double measuredFps() const;
  // Help ▸ Keyboard shortcuts: every menu action's key, and the mouse in the 3D view (HTML).
  QString shortcutsText() const;

  enum Plot { TrajectoryPlot, ResponsePlot, BoneLengthPlot, SegmentPlot, PlotCount };

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  void startDocument(const scene::Scene& scene, const QString& path, const QString& scenePath);
  void buildDocks();
  void buildMenus();
  void buildStatusBar();
  void updateStatus();
  bool confirmDiscard();
  // Saves the scene to its file, or to one the user picks; false if not saved.
  bool saveSceneOrAsk();
  void fail(const QString& title, const QString& message);
  // A save dialog for a take (BVH or glTF) or, with severalTakes, a scene (glTF only); the
  // chosen filter's extension is added to a name typed without one. With `units`, the BVH
  // filter is offered once per length unit and the chosen one's is returned there.
  QString saveTakeFileName(const QString& title, bool severalTakes,
                           core::OutputUnits* units = nullptr);
  void addRecent(const QString& path);
  void refreshRecentMenu();
  bool writeImage(const QImage& image, const QString& path);

  Document document_;
  VtkSurface surface_;
  Playback* playback_;
  SceneViewport* viewport_;
  Plots* plots_;
  ExaggerationPanel* exaggeration_;
  CharactersPanel* characters_;
  SegmentsPanel* segments_;
  QMenu* recentMenu_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QPushButton* cancelButton_ = nullptr;
  QLabel* statusLabel_ = nullptr;
  qint64 lastStatusUpdate_ = 0;
  QString lastError_;
  bool quiet_ = false;
};

}  // namespace trajex::gui
