#pragma once

// The plots of the first take, each a chart view of its own: its selected joint's trajectory
// (original and exaggerated), the LoG response at the document's σ, the bone-length change
// before and after IK, and the segmentation cue with the segments. The charts come from
// trajex::vis; the response is filtered on a worker thread. After a build the charts are
// remade one per turn of the event loop, each drawn before the next is made, so no turn holds
// the UI thread for long. Each plot's playhead follows the document's frame (30 times a second
// while playing) and a click on a plot seeks there.

#include <QObject>
#include <memory>
#include <string>

#include "vtk_view_widget.h"

namespace trajex::core {
class Trajectories;
}
namespace trajex::vis {
class ChartView;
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

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void invalidate(unsigned plots);  // bits 1 << Plot
  void rebuildNext();
  void rebuild(int plot);
  void requestResponse();
  void install(int plot, std::unique_ptr<vis::ChartView> chart);

  Document& document_;
  Playback& playback_;
  VtkViewWidget* views_[Count] = {};
  std::unique_ptr<vis::ChartView> charts_[Count];
  int decimatedFor_[Count] = {};  // the width (device pixels) each chart's lines were fitted to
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
