#pragma once

// A 3D view of characters: skeletons as tubes and spheres (one colour per character), a ground
// grid, lights, trajectories as polylines (the original in grey, the filtered or stretched one in
// the character's colour), ghost postures (start in blue, end in red, as in the exaggeration
// paper's figure), target markers and joint labels. The view owns a vtkRenderer and nothing
// else: whoever shows it — an offscreen window, a Qt widget — adds renderer() to a render window
// of its own.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "trajex/core/body.h"
#include "trajex/core/skeleton.h"
#include "trajex/core/surface_filter.h"
#include "trajex/core/trajectories.h"
#include "trajex/vis/palette.h"

class vtkRenderer;

namespace trajex::vis {

struct CharacterInput {
  std::string name;
  std::vector<int> parents;  // per joint, −1 for a root; parent < child
  std::vector<std::string> jointNames;
  core::Trajectories positions;  // the motion shown, in file units
  // A reference drawn see-through in grey (the take before exaggeration, over the result)
  // instead of in the character's own colour.
  bool reference = false;
};

// A skeleton's motion as a character to draw (the one place a Skeleton and its trajectories
// become a CharacterInput).
CharacterInput characterInput(const std::string& name, const core::Skeleton& skeleton,
                              const core::Trajectories& positions, bool reference = false);

enum class TrajectoryStyle { Original, Modified };

class SceneView {
 public:
  SceneView();
  ~SceneView();
  SceneView(const SceneView&) = delete;
  SceneView& operator=(const SceneView&) = delete;

  vtkRenderer* renderer() const;

  // Returns the character's index; its colour is characterColor(index).
  int addCharacter(CharacterInput character);
  // The same with the positions shared rather than copied (character.positions is ignored):
  // copying a long take's positions costs the UI thread several milliseconds per character on
  // every rebuild of the desktop view.
  int addCharacter(CharacterInput character, std::shared_ptr<const core::Trajectories> positions);
  int characterCount() const;
  int frameCount() const;  // the longest character's
  // A joint's path over frames [first, last] of `path` (the character's own motion or another,
  // e.g. the take before filtering).
  void addTrajectory(int character, int joint, const core::Trajectories& path, int first, int last,
                     TrajectoryStyle style);
  // A translucent copy of the character's skeleton in the posture of `source` at `frame`.
  void addGhost(int character, const core::Trajectories& source, int frame, const Rgb& color);
  void addMarkers(std::span<const Eigen::Vector3d> points, const Rgb& color);
  // A marker that can be moved afterwards (an end-point target dragged in the desktop view).
  int addHandle(const Eigen::Vector3d& point, const Rgb& color);
  void moveHandle(int handle, const Eigen::Vector3d& point);
  Eigen::Vector3d handlePosition(int handle) const;
  void setHandleVisible(int handle, bool shown);
  bool handleVisible(int handle) const;
  int handleCount() const;
  void setJointLabels(bool shown);
  // A body around a character (trajex::body builds it on the character's skeleton; `scale`
  // takes its length unit to the character's positions'), posed from the character's joint
  // positions on every frame with `skinning` — or, given `surface` (a surface exaggeration of
  // the body, core/surface_filter.h, frame f of it at the character's frame f), drawn as that.
  void addBody(int character, std::shared_ptr<const core::BodyMesh> body, double scale = 1,
               core::Skinning skinning = core::Skinning::DualQuaternion,
               std::shared_ptr<const core::SurfaceSequence> surface = nullptr);
  // Whether a character's stick figure is drawn (it is, unless hidden; inside a body it does not
  // show).
  void setSkeletonVisible(int character, bool shown);
  bool hasBody(int character) const;

  // Poses every character at `frame` (characters shorter than that hold their last frame).
  void setFrame(int frame);
  int frame() const;

  // Points the camera across the main direction of travel, a little from above, so everything
  // drawn (skeletons over frames [first, last], trajectories, ghosts, markers) fills a window of
  // the given aspect ratio; also sizes and places the ground grid under it.
  void frameCamera(int first, int last, double aspect);
  // The ground grid alone, under everything drawn over frames [first, last] (frameCamera places
  // it too): for a view that keeps another view's camera.
  void placeGround(int first, int last);
  bool hasGround() const;
  // The camera turned on nothing and moved along its view direction so a sphere of `radius`
  // around `center` fills the view (as a 3D package's "frame selected" does); the view keeps
  // its direction.
  void frameSphere(const Eigen::Vector3d& center, double radius, double aspect);
  // The camera carried along by `offset` (a view that follows a character).
  void moveCamera(const Eigen::Vector3d& offset);
  // Where character `character`'s joints stand at the current frame: their centre and the
  // radius of the sphere around it that holds them all.
  std::pair<Eigen::Vector3d, double> postureSphere(int character) const;

  // Where a joint is drawn, in world coordinates, at the current frame.
  Eigen::Vector3d jointPosition(int character, int joint) const;
  // The pixel (origin bottom left, as in captured images) a world point lands on; needs the
  // renderer to be shown in a window.
  Eigen::Vector2d toPixel(const Eigen::Vector3d& world) const;
  // The world point under a pixel at the depth of `atDepthOf` (for dragging in the view plane).
  Eigen::Vector3d fromPixel(const Eigen::Vector2d& pixel, const Eigen::Vector3d& atDepthOf) const;

 private:
  struct Framed;
  std::optional<Framed> framed(int first, int last) const;
  void placeGround(const Framed& framing);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace trajex::vis
