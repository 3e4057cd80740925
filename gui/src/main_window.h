#pragma once

// trajex-gui's main window: the 3D view of every character, docks with the joint tree, the
// timeline, the plots (trajectory, LoG response, bone-length change, segmentation cue) and the
// exaggeration, characters and segmentation panels. Widgets never build VTK pipelines: the
// views come from trajex::vis, edits go through the undo stack to the Session.

#include <Eigen/Core>
#include <QMainWindow>
#include <QStringList>
#include <memory>
#include <optional>

#include "session.h"
#include "vtk_view_widget.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QProgressBar;
class QPushButton;
class QSlider;
class QSpinBox;
class QTableWidget;
class QTimer;
class QToolButton;
class QTreeWidget;
class QUndoStack;
class QMenu;

namespace trajex::vis {
class ChartView;
class SceneView;
}  // namespace trajex::vis

namespace trajex::gui {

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
  bool saveScene(const QString& path);
  void setExaggeration(const QString& mode, double sigmaS, double amount, bool keepFeet);
  void removeExaggeration();
  // End points of `joints` over frames [first, last] moved to K times their chord.
  void setStretch(const QStringList& joints, int first, int last, double factor);
  // End-point targets (the take's own coordinates) for joints over frames [first, last].
  void setTargets(const std::vector<std::pair<std::string, Eigen::Vector3d>>& targets, int first,
                  int last);
  // Moves end-point handle `handle` to under pixel (x, y) (VTK display pixels), as a Ctrl-drag
  // in the 3D view does, and makes the moved end points the targets.
  void dragHandle(int handle, double x, double y);
  int handleCount() const { return static_cast<int>(handles_.size()); }
  std::string handleJoint(int handle) const { return handles_.at(handle).joint; }
  void addChild(double age, const QString& method);
  void addTake(const QString& path);
  void placeCharacter(int index, double dx, double dz, double headingDeg, double timeOffsetS);
  void removeCharacter(int index);
  void runSegmentation(const QString& method, double minLengthS, double threshold);
  void mergeSegmentWithNext(int index);
  void splitSegmentAt(int frame);
  void deleteSegment(int index);
  void renameSegment(int index, const QString& label);
  bool exportSegmentsCsv(const QString& path);
  bool exportSegmentsJson(const QString& path);
  bool exportClips(const QString& folder);
  bool exportBvh(int character, const QString& path);
  bool exportViewPng(const QString& path);
  // The whole window as it looks, its VTK views included.
  QImage screenshot();
  bool exportPlotPng(int plot, const QString& path);
  bool exportVideo(int first, int last, const QString& path);
  QString compareWithLabels(const QString& labels, const QString& trial, double toleranceS);
  void seek(int frame);
  void play(bool on);
  void step(int frames);
  void setLoop(bool on);
  void setSpeed(double speed);
  void selectJoint(const QString& name);
  void setShowTrajectories(bool on);

  // State for tests and the status bar.
  Session& session() { return session_; }
  QUndoStack& undoStack() { return *undo_; }
  int frame() const { return frame_; }
  int frameCount() const;
  bool playing() const;
  VtkViewWidget& view3d() { return *view3d_; }
  VtkViewWidget& plotView(int plot) { return *plotViews_[plot]; }
  vis::ChartView* chart(int plot) { return charts_[plot].get(); }
  vis::SceneView* sceneView() { return scene_.get(); }
  QString selectedJoint() const { return selectedJoint_; }
  QString lastError() const { return lastError_; }
  void setQuiet(bool quiet) { quiet_ = quiet; }
  double measuredFps() const { return measuredFps_; }

  enum Plot { TrajectoryPlot, ResponsePlot, BoneLengthPlot, SegmentPlot, PlotCount };

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  // A new document: the scene opened from `path`, an empty undo history, no segments.
  void startDocument(const scene::Scene& scene, const QString& path, const QString& scenePath);
  void buildMenus();
  void buildTimeline();
  void buildPlots();
  QWidget* buildExaggerationPanel();
  QWidget* buildCharactersPanel();
  QWidget* buildSegmentationPanel();
  void onBuilt();
  void rebuildScene();
  void rebuildPlots();
  void rebuildSegmentPlot();
  void refreshSegmentsTable();
  void refreshCharactersList();
  void updateFrameViews();
  void updateStatus();
  void pickJoint(double x, double y);
  bool confirmDiscard();
  void fail(const QString& title, const QString& message);
  void addRecent(const QString& path);
  void refreshRecentMenu();
  bool writeImage(const QImage& image, const QString& path);
  double frameTime() const;

  Session session_;
  VtkSurface surface_;
  QUndoStack* undo_;
  VtkViewWidget* view3d_;
  std::unique_ptr<vis::SceneView> scene_;
  VtkViewWidget* plotViews_[PlotCount] = {};
  std::unique_ptr<vis::ChartView> charts_[PlotCount];
  QTreeWidget* joints_ = nullptr;
  QSlider* slider_ = nullptr;
  QToolButton* playButton_ = nullptr;
  QComboBox* speedBox_ = nullptr;
  QCheckBox* loopBox_ = nullptr;
  QLabel* frameLabel_ = nullptr;
  QTimer* timer_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QPushButton* cancelButton_ = nullptr;
  QLabel* statusLabel_ = nullptr;
  // exaggeration panel
  QComboBox* modeBox_ = nullptr;
  QDoubleSpinBox* sigmaBox_ = nullptr;
  QDoubleSpinBox* amountBox_ = nullptr;
  QCheckBox* keepFeetBox_ = nullptr;
  // characters panel
  QListWidget* characterList_ = nullptr;
  QDoubleSpinBox* ageBox_ = nullptr;
  QComboBox* retargetMethodBox_ = nullptr;
  QDoubleSpinBox* offsetX_ = nullptr;
  QDoubleSpinBox* offsetZ_ = nullptr;
  QDoubleSpinBox* heading_ = nullptr;
  QDoubleSpinBox* timeOffset_ = nullptr;
  // segmentation panel
  QComboBox* segmentMethodBox_ = nullptr;
  QDoubleSpinBox* minLengthBox_ = nullptr;
  QDoubleSpinBox* thresholdBox_ = nullptr;
  QTableWidget* segmentTable_ = nullptr;
  QLabel* evaluationLabel_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  bool showTrajectories_ = true;
  bool showOriginal_ = true;
  bool refreshingTable_ = false;
  int frame_ = 0;
  double playTime_ = 0;  // seconds into the take while playing
  double speed_ = 1;
  bool loop_ = true;
  qint64 lastTick_ = 0;
  qint64 lastPlayheadUpdate_ = 0;
  qint64 lastStatusUpdate_ = 0;
  double measuredFps_ = 0;
  int paintsAtLastSecond_ = 0;
  qint64 lastFpsSample_ = 0;
  QString selectedJoint_;
  QString lastError_;
  bool quiet_ = false;
  bool cameraFramed_ = false;
  // End-point handles in the 3D view: which joint each moves, and where it is (scene
  // coordinates) while dragged.
  struct Handle {
    std::string joint;
    Eigen::Vector3d point;
  };
  std::vector<Handle> handles_;
  int draggedHandle_ = -1;
  QLineEdit* stretchJoints_ = nullptr;
  QSpinBox* stretchFirst_ = nullptr;
  QSpinBox* stretchLast_ = nullptr;
  QDoubleSpinBox* stretchFactor_ = nullptr;
  QDoubleSpinBox* sigma1Box_ = nullptr;  // the end-point fit's widths, frames
  QDoubleSpinBox* sigma2Box_ = nullptr;
};

}  // namespace trajex::gui
