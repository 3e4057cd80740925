#pragma once

// The 3D view of every character: the scene of the last build drawn by trajex::vis (each
// character, the selected joint's path, the original see-through under an exaggerated one, the
// end-point handles), posed at the document's frame. A click picks the nearest joint, a
// Ctrl-drag moves an end-point handle. It asks vis for the drawing and the document for the
// data; the positions it draws are computed elsewhere (scene_edits.h, the build).

#include <QObject>
#include <memory>
#include <vector>

#include "scene_edits.h"
#include "vtk_view_widget.h"

namespace trajex::vis {
class SceneView;
}

namespace trajex::gui {

class Document;

class SceneViewport : public QObject {
  Q_OBJECT
 public:
  SceneViewport(Document& document, VtkSurface surface, QWidget* parent);
  ~SceneViewport() override;

  VtkViewWidget& view() { return *view_; }
  vis::SceneView* sceneView() { return scene_.get(); }
  const std::vector<edits::Handle>& handles() const { return handles_; }
  // Moves handle `handle` to under pixel (x, y) (VTK display pixels) and drops it there.
  void dragHandle(int handle, double x, double y);
  void resetCamera();
  double measuredFps() const { return measuredFps_; }

 signals:
  void jointPicked(const QString& joint, const QString& character);
  // A handle was dropped: every handle where it is now, in scene coordinates.
  void handlesDropped(const std::vector<edits::Handle>& handles);
  void fpsMeasured(double fps);

 private:
  void scheduleRebuild();
  void rebuild();
  void warmUpReference();
  void pick(double x, double y);

  Document& document_;
  VtkViewWidget* view_;
  std::unique_ptr<vis::SceneView> scene_;
  std::vector<edits::Handle> handles_;
  int draggedHandle_ = -1;
  bool cameraFramed_ = false;
  bool referenceWarmedUp_ = false;
  double measuredFps_ = 0;
  int paintsAtLastSample_ = 0;
  qint64 lastFpsSample_ = 0;
};

}  // namespace trajex::gui
