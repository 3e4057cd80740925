#pragma once

// The 3D view of every character: the scene of the last build drawn by trajex::vis (each
// character, the selected joint's path, the original see-through under an exaggerated one, the
// end-point handles), posed at the document's frame. A click picks the nearest joint, a
// Ctrl-drag moves an end-point handle. It asks vis for the drawing and the document for the
// data; the positions it draws are computed elsewhere (scene_edits.h, the build).

#include <QObject>
#include <QString>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "scene_edits.h"
#include "trajex/vis/image.h"
#include "trajex/vis/offscreen.h"
#include "trajex/vis/scene_view.h"
#include "vtk_view_widget.h"

namespace trajex::gui {

class Document;
class SceneViewport;
struct Build;
struct BuiltCharacter;

// What an exported image or video shows: the characters and the floor from the 3D view's
// camera as it is when the export starts, without end-point handles, the selected joint's path
// or the see-through original, rendered offscreen at a size of its own (the vertical view angle
// is kept, so a wider image shows more at the sides). A view that follows a character keeps
// following it in a video.
class ExportedView {
 public:
  ExportedView(const SceneViewport& viewport, int width, int height);
  vis::Image render(int frame);

 private:
  std::shared_ptr<const Build> build_;  // whose positions the scene draws
  vis::OffscreenWindow window_;
  vis::SceneView scene_;
  int followed_;
  Eigen::Vector3d followedAt_ = Eigen::Vector3d::Zero();
};

class SceneViewport : public QObject {
  Q_OBJECT
 public:
  SceneViewport(Document& document, VtkSurface surface, QWidget* parent);
  ~SceneViewport() override;

  VtkViewWidget& view() { return *view_; }
  vis::SceneView* sceneView() { return scene_.get(); }
  const vis::SceneView* sceneView() const { return scene_.get(); }
  const std::vector<edits::Handle>& handles() const { return handles_; }
  // Moves handle `handle` to under pixel (x, y) (VTK display pixels) and drops it there.
  void dragHandle(int handle, double x, double y);
  // The camera as a 3D package's: everything over the whole take (Home), the chosen
  // character's posture now around the selected joint (F), and carried along with that
  // character's root as it travels (-1: not following).
  void viewAll();
  void frameSelected(int character);
  void setFollow(int character);
  int followed() const { return followed_; }
  const Document& document() const { return document_; }
  double measuredFps() const { return measuredFps_; }
  // The body drawn around each character of the last rebuild (null: none).
  const std::vector<std::shared_ptr<const core::BodyMesh>>& bodies() const { return bodies_; }
  // The first character's body surface exaggerated (the Exaggerate panel's "Body surface"), and
  // the positions it is drawn over (the take as captured, placed); null when not shown.
  struct ShownSurface {
    std::shared_ptr<const core::SurfaceSequence> surface;
    std::shared_ptr<const core::Trajectories> positions;
    std::vector<int> parents;
  };
  const ShownSurface& surface() const { return surface_; }

 signals:
  void jointPicked(const QString& joint, const QString& character);
  // A handle was dropped: every handle where it is now, in scene coordinates.
  void handlesDropped(const std::vector<edits::Handle>& handles);
  void fpsMeasured(double fps);

 private:
  void scheduleRebuild();
  void rebuild();
  void warmUp();
  // Character i's body, built once per skeleton, age and first frame and kept.
  std::shared_ptr<const core::BodyMesh> bodyOf(int i, const std::string& name,
                                               const core::io::Take& take);
  // The surface exaggeration of the first character's body for build `b` (worked out once per
  // build), or nothing when it is not asked for or the scene has no whole-take filter.
  ShownSurface surfaceOf(const std::shared_ptr<const Build>& b);
  void pick(double x, double y);
  void follow();
  void showHandles();
  Eigen::Vector3d followedRoot() const;

  Document& document_;
  std::vector<std::shared_ptr<const core::BodyMesh>> bodies_;
  std::map<std::string, std::shared_ptr<const core::BodyMesh>> bodyCache_;
  ShownSurface surface_;
  const Build* surfaceBuild_ = nullptr;  // the build surface_ was worked out for
  QString surfaceNote_;                  // why the last rebuild drew no surface, as said
  VtkViewWidget* view_;
  std::unique_ptr<vis::SceneView> scene_;
  std::vector<edits::Handle> handles_;
  int draggedHandle_ = -1;
  bool cameraFramed_ = false;
  int followed_ = -1;
  Eigen::Vector3d followedAt_ = Eigen::Vector3d::Zero();  // its root when the camera last moved
  bool warmedUp_ = false;
  double measuredFps_ = 0;
  int paintsAtLastSample_ = 0;
  qint64 lastFpsSample_ = 0;
};

}  // namespace trajex::gui
