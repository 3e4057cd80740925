#pragma once

// The plots of the first take, each a chart view of its own: its selected joint's trajectory
// (original and exaggerated), the LoG response at the document's σ, the bone-length change
// before and after IK, and the segmentation cue with the segments. The charts come from
// trajex::vis; the response is filtered on a worker thread. After a build the charts are
// remade one per turn of the event loop, each drawn before the next is made, so no turn holds
// the UI thread for long. Each plot's playhead follows the document's frame (30 times a second
// while playing) and a click or drag on a plot seeks there. Each plot zooms and pans like a
// graph editor's (wheel: time about the mouse; Ctrl+wheel: values; Shift+wheel or middle-drag
// or Shift+drag: pan; double-click: everything again) and its right-click menu lists its
// channels to show or hide; both last through rebuilds until another take is opened.

#include <QObject>
#include <QPoint>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "trajex/vis/chart_view.h"
#include "vtk_view_widget.h"

class QMenu;

namespace trajex::core {
class Trajectories;
}

namespace trajex::gui {

class Document;
class Playback;
struct Build;

class Plots : public QObject {
  Q_OBJECT
 public:
  enum Plot { Trajectory, Response, BoneLength, Segments, Count };

  Plots(Document& document, Playback& playback, VtkSurface surface, QWidget* parent);
  ~Plots() override;

  VtkViewWidget& view(int plot) { return *views_[plot]; }
  vis::ChartView* chart(int plot) { return charts_[plot].get(); }
  // The right-click menu of a plot: reset the view, its channels (deleted when closed).
  QMenu* menu(int plot);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void invalidate(unsigned plots);  // bits 1 << Plot
  void rebuildNext();
  // Once the empty view is on screen: a small chart drawn there once (see plots.cpp).
  void warmUp(int plot);
  void rebuild(int plot);
  void requestResponse();
  void install(int plot, std::unique_ptr<vis::ChartView> chart);
  void showRange(int plot, vis::ChartView::Range range);
  // By `factor` about the data point under pixel (x, y): time, or values.
  void zoom(int plot, double x, double y, double factor, bool values);
  void pan(int plot, double dx, double dy);  // data units
  void resetView(int plot);
  void setChannelVisible(int plot, const std::string& name, bool shown);
  void showMenu(int plot, QPoint globalPosition);
  // Line samples a chart needs for its width (device pixels) at its zoom: more when zoomed in.
  double pixelsFor(int plot) const;

  Document& document_;
  Playback& playback_;
  VtkViewWidget* views_[Count] = {};
  std::unique_ptr<vis::ChartView> charts_[Count];
  bool warmedUp_[Count] = {};
  std::unique_ptr<vis::ChartView> warmCharts_[Count];  // until the view's first chart
  int decimatedFor_[Count] = {};  // the line samples (pixels) each chart was fitted to
  // Zoomed or panned by the user: the times shown, and the values (dropped when what the plot
  // shows changes: its unit, joint or σ).
  std::optional<std::pair<double, double>> times_[Count], values_[Count];
  std::set<std::string> hidden_[Count];  // channels the user hid
  unsigned dirty_ = 0;
  // The LoG response of the first take before any edit (the same in every build of a document:
  // `responseTake_` names it) at σ `responseSigma_`.
  std::shared_ptr<const core::Trajectories> response_;
  std::string responseTake_;
  double responseSigma_ = 0;
  bool responseRequested_ = false;
  qint64 lastPlayheadUpdate_ = 0;
};

}  // namespace trajex::gui
