#include "trajex/vis/scene_view.h"

#include <vtkActor.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkFloatArray.h>
#include <vtkGlyph3DMapper.h>
#include <vtkLightKit.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkShaderProperty.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>
#include <vtkTubeFilter.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "trajex/core/error.h"

namespace trajex::vis {

CharacterInput characterInput(const std::string& name, const core::Skeleton& skeleton,
                              const core::Trajectories& positions, bool reference) {
  CharacterInput c;
  c.name = name;
  c.parents.assign(skeleton.parents().begin(), skeleton.parents().end());
  for (int j = 0; j < skeleton.jointCount(); ++j) c.jointNames.push_back(skeleton.name(j));
  c.positions = positions;
  c.reference = reference;
  return c;
}

namespace {

// Every other pixel, in a checkerboard, is left undrawn: the actor looks about half transparent
// but is drawn as opaque geometry. True translucency makes VTK peel depth layers, several passes
// over every pixel of the frame; with Mesa's software rasterizer one translucent skeleton took
// the desktop application's playback from about 90 to 21 frames per second.
void drawScreenDoor(vtkActor* actor) {
  actor->GetShaderProperty()->AddFragmentShaderReplacement(
      "//VTK::Clip::Impl", true,
      "//VTK::Clip::Impl\n"
      "  if (mod(floor(gl_FragCoord.x) + floor(gl_FragCoord.y), 2.0) > 0.5) discard;\n",
      false);
}

// Bones as tubes and joints as spheres over one vtkPoints, so a new frame only moves points.
// The joints are drawn as point sprites shaded as spheres (one vertex each) rather than as
// sphere meshes: with Mesa's software rasterizer the meshes' 20,000 triangles for two
// characters cost more than everything else in a frame. A sprite's size is in pixels, so it is
// set from the camera before every render (fitJointSprites).
struct SkeletonActors {
  vtkNew<vtkPoints> points;
  vtkNew<vtkPolyData> bones;
  vtkNew<vtkTubeFilter> tubes;
  vtkNew<vtkPolyDataMapper> boneMapper;
  vtkNew<vtkActor> boneActor;
  vtkNew<vtkPolyData> joints;
  vtkNew<vtkPolyDataMapper> jointMapper;
  vtkNew<vtkActor> jointActor;
  double jointRadius = 0;

  // opacity < 1 is true translucency (the ghosts in rendered stills); screenDoor draws the
  // skeleton see-through at the cost of an opaque one (the reference in the desktop view).
  void build(const std::vector<int>& parents, double radius, const Rgb& color, double opacity,
             bool screenDoor = false) {
    points->SetNumberOfPoints(static_cast<vtkIdType>(parents.size()));
    vtkNew<vtkCellArray> lines;
    for (std::size_t j = 0; j < parents.size(); ++j)
      if (parents[j] >= 0) {
        const vtkIdType ends[2] = {parents[j], static_cast<vtkIdType>(j)};
        lines->InsertNextCell(2, ends);
      }
    bones->SetPoints(points);
    bones->SetLines(lines);
    tubes->SetInputData(bones);
    tubes->SetRadius(radius);
    tubes->SetNumberOfSides(12);
    tubes->CappingOn();
    boneMapper->SetInputConnection(tubes->GetOutputPort());
    boneActor->SetMapper(boneMapper);
    jointRadius = 1.8 * radius;
    vtkNew<vtkCellArray> vertices;
    for (std::size_t j = 0; j < parents.size(); ++j) {
      const vtkIdType id = static_cast<vtkIdType>(j);
      vertices->InsertNextCell(1, &id);
    }
    joints->SetPoints(points);
    joints->SetVerts(vertices);
    jointMapper->SetInputData(joints);
    jointActor->SetMapper(jointMapper);
    jointActor->GetProperty()->SetRenderPointsAsSpheres(true);
    for (vtkActor* a : {boneActor.Get(), jointActor.Get()}) {
      a->GetProperty()->SetColor(color[0], color[1], color[2]);
      a->GetProperty()->SetOpacity(screenDoor ? 1.0 : opacity);
      if (screenDoor) drawScreenDoor(a);
      a->GetProperty()->SetSpecular(0.2);
      a->GetProperty()->SetSpecularPower(20);
    }
  }
  void pose(const core::Trajectories& source, int frame) {
    for (int j = 0; j < source.jointCount(); ++j) {
      const Eigen::Vector3d p = source.position(j, frame);
      points->SetPoint(j, p.x(), p.y(), p.z());
    }
    points->Modified();
  }
  void addTo(vtkRenderer* renderer) {
    renderer->AddActor(boneActor);
    renderer->AddActor(jointActor);
  }
  // Sprite diameter in pixels for a sphere of jointRadius at the skeleton's depth (its joints
  // lie within a few percent of that depth at any distance the camera frames them from).
  void fitJointSprites(vtkRenderer* renderer) {
    if (points->GetNumberOfPoints() == 0) return;
    vtkCamera* camera = renderer->GetActiveCamera();
    const int* size = renderer->GetSize();
    double bounds[6];
    points->GetBounds(bounds);
    const Eigen::Vector3d center(0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
                                 0.5 * (bounds[4] + bounds[5]));
    double halfHeight = camera->GetParallelScale();  // world units over half the viewport
    if (!camera->GetParallelProjection()) {
      const Eigen::Vector3d eye(camera->GetPosition());
      const Eigen::Vector3d focus(camera->GetFocalPoint());
      const double depth = (center - eye).dot((focus - eye).normalized());
      halfHeight = std::max(depth, 1e-9) * std::tan(0.5 * camera->GetViewAngle() * M_PI / 180.0);
    }
    const double pixels = 2.0 * jointRadius * 0.5 * size[1] / std::max(halfHeight, 1e-12);
    jointActor->GetProperty()->SetPointSize(static_cast<float>(std::clamp(pixels, 1.0, 255.0)));
  }
};

// A skinned body: its surface re-posed from the character's joint positions on every frame, or
// a frame of its surface exaggeration.
struct BodyActors {
  std::shared_ptr<const core::BodyMesh> body;
  double scale = 1;
  core::Skinning skinning = core::Skinning::DualQuaternion;
  std::shared_ptr<const core::SurfaceSequence> exaggerated;
  std::vector<Eigen::Vector3f> positions, normals;
  vtkNew<vtkPoints> points;
  vtkNew<vtkFloatArray> pointNormals;
  vtkNew<vtkPolyData> surface;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;

  void build(const Rgb& color) {
    const int n = body->vertexCount();
    positions.resize(n);
    normals.resize(n);
    points->SetDataTypeToFloat();
    points->SetNumberOfPoints(n);
    pointNormals->SetNumberOfComponents(3);
    pointNormals->SetNumberOfTuples(n);
    vtkNew<vtkCellArray> triangles;
    for (const auto& t : body->triangles) {
      const vtkIdType ids[3] = {t[0], t[1], t[2]};
      triangles->InsertNextCell(3, ids);
    }
    surface->SetPoints(points);
    surface->SetPolys(triangles);
    surface->GetPointData()->SetNormals(pointNormals);
    mapper->SetInputData(surface);
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(color[0], color[1], color[2]);
    actor->GetProperty()->SetSpecular(0.25);
    actor->GetProperty()->SetSpecularPower(25);
  }
  void pose(const core::Trajectories& source, int frame) {
    if (exaggerated && exaggerated->frameCount > 0) {
      const auto shown = exaggerated->frame(std::clamp(frame, 0, exaggerated->frameCount - 1));
      positions.assign(shown.begin(), shown.end());
      core::surfaceNormals(body->triangles, positions, normals);  // none are skinned
    } else {
      const std::vector<core::JointPose> poses =
          core::posesFromPositions(*body, source, frame, scale);
      core::skin(*body, poses, skinning, positions, normals);
    }
    auto* p = static_cast<float*>(points->GetVoidPointer(0));
    auto* d = pointNormals->GetPointer(0);
    const float s = static_cast<float>(scale);
    for (std::size_t v = 0; v < positions.size(); ++v)
      for (int k = 0; k < 3; ++k) {
        p[3 * v + k] = s * positions[v][k];
        d[3 * v + k] = normals[v][k];
      }
    points->Modified();
    pointNormals->Modified();
  }
};

struct Character {
  CharacterInput input;  // without its positions: those are shared, below
  std::shared_ptr<const core::Trajectories> positions;
  Rgb color;
  double radius = 0;
  std::unique_ptr<SkeletonActors> actors;
  std::unique_ptr<BodyActors> body;
  std::vector<vtkSmartPointer<vtkBillboardTextActor3D>> labels;
};

// Character height in file units: the vertical extent of its first posture.
double standingHeight(const core::Trajectories& p) {
  if (p.frameCount() == 0) return 1;
  double lo = 1e300, hi = -1e300;
  for (int j = 0; j < p.jointCount(); ++j) {
    lo = std::min(lo, p.position(j, 0).y());
    hi = std::max(hi, p.position(j, 0).y());
  }
  return hi > lo ? hi - lo : 1;
}

// 1, 2 or 5 times a power of ten, near `x`.
double niceStep(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= x * 0.75) return m * p;
  return 10 * p;
}

vtkSmartPointer<vtkActor> polylineActor(const std::vector<Eigen::Vector3d>& path, const Rgb& color,
                                        double width) {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> cells;
  cells->InsertNextCell(static_cast<int>(path.size()));
  for (const auto& p : path) cells->InsertCellPoint(points->InsertNextPoint(p.x(), p.y(), p.z()));
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetLines(cells);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(color[0], color[1], color[2]);
  actor->GetProperty()->SetLineWidth(static_cast<float>(width));
  actor->GetProperty()->SetRenderLinesAsTubes(true);
  actor->GetProperty()->LightingOff();
  return actor;
}

}  // namespace

struct SceneView::Impl {
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkLightKit> lights;
  std::vector<Character> characters;
  std::vector<std::unique_ptr<SkeletonActors>> ghosts;
  std::vector<vtkSmartPointer<vtkActor>> extras;  // trajectories and markers
  std::vector<Eigen::Vector3d> extraPoints;       // what they cover, for the camera
  std::vector<std::pair<vtkSmartPointer<vtkActor>, Eigen::Vector3d>> handles;
  vtkSmartPointer<vtkActor> ground;
  bool labels = false;
  int frame = 0;
  unsigned long spriteObserver = 0;

  ~Impl() { renderer->RemoveObserver(spriteObserver); }
  void fitJointSprites(vtkObject*, unsigned long, void*) {
    for (auto& c : characters) c.actors->fitJointSprites(renderer);
    for (auto& g : ghosts) g->fitJointSprites(renderer);
  }
};

SceneView::SceneView() : impl_(std::make_unique<Impl>()) {
  vtkRenderer* r = impl_->renderer;
  r->GradientBackgroundOn();
  r->SetBackground(kBackgroundBottom[0], kBackgroundBottom[1], kBackgroundBottom[2]);
  r->SetBackground2(kBackgroundTop[0], kBackgroundTop[1], kBackgroundTop[2]);
  impl_->lights->SetKeyLightIntensity(0.85);
  impl_->lights->AddLightsToRenderer(r);
  r->UseDepthPeelingOn();  // the ghosts are translucent
  impl_->spriteObserver =
      r->AddObserver(vtkCommand::StartEvent, impl_.get(), &Impl::fitJointSprites);
}

SceneView::~SceneView() = default;

vtkRenderer* SceneView::renderer() const {
  return impl_->renderer;
}

int SceneView::addCharacter(CharacterInput input) {
  auto positions = std::make_shared<const core::Trajectories>(std::move(input.positions));
  input.positions = {};
  return addCharacter(std::move(input), std::move(positions));
}

int SceneView::addCharacter(CharacterInput input,
                            std::shared_ptr<const core::Trajectories> positions) {
  if (!positions || static_cast<int>(input.parents.size()) != positions->jointCount())
    throw core::InputError("a character needs one parent per joint");
  Character c;
  c.positions = std::move(positions);
  const int index = static_cast<int>(impl_->characters.size());
  c.color = input.reference ? kOriginalTrajectory : characterColor(index);
  c.radius = 0.012 * standingHeight(*c.positions);
  c.actors = std::make_unique<SkeletonActors>();
  c.actors->build(input.parents, input.reference ? 0.8 * c.radius : c.radius,
                  input.reference ? kReferenceSkeleton : c.color, 1.0, input.reference);
  c.actors->addTo(impl_->renderer);
  c.input = std::move(input);
  for (std::size_t j = 0; j < c.input.jointNames.size(); ++j) {
    auto label = vtkSmartPointer<vtkBillboardTextActor3D>::New();
    label->SetInput(c.input.jointNames[j].c_str());
    label->GetTextProperty()->SetFontSize(13);
    label->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
    label->SetDisplayOffset(6, 4);
    label->SetVisibility(impl_->labels);
    impl_->renderer->AddActor(label);
    c.labels.push_back(label);
  }
  impl_->characters.push_back(std::move(c));
  setFrame(impl_->frame);
  return index;
}

int SceneView::characterCount() const {
  return static_cast<int>(impl_->characters.size());
}

int SceneView::frameCount() const {
  int n = 0;
  for (const auto& c : impl_->characters) n = std::max(n, c.positions->frameCount());
  return n;
}

void SceneView::addTrajectory(int character, int joint, const core::Trajectories& path, int first,
                              int last, TrajectoryStyle style) {
  const Character& c = impl_->characters.at(character);
  first = std::clamp(first, 0, path.frameCount() - 1);
  last = std::clamp(last, first, path.frameCount() - 1);
  std::vector<Eigen::Vector3d> points;
  for (int f = first; f <= last; ++f) points.push_back(path.position(joint, f));
  const bool modified = style == TrajectoryStyle::Modified;
  auto actor = polylineActor(points, modified ? c.color : kOriginalTrajectory, modified ? 4 : 3);
  impl_->renderer->AddActor(actor);
  impl_->extras.push_back(actor);
  impl_->extraPoints.insert(impl_->extraPoints.end(), points.begin(), points.end());
}

void SceneView::addGhost(int character, const core::Trajectories& source, int frame,
                         const Rgb& color) {
  const Character& c = impl_->characters.at(character);
  auto ghost = std::make_unique<SkeletonActors>();
  ghost->build(c.input.parents, 0.8 * c.radius, color, 0.45);
  frame = std::clamp(frame, 0, source.frameCount() - 1);
  ghost->pose(source, frame);
  ghost->addTo(impl_->renderer);
  for (int j = 0; j < source.jointCount(); ++j)
    impl_->extraPoints.push_back(source.position(j, frame));
  impl_->ghosts.push_back(std::move(ghost));
}

void SceneView::addMarkers(std::span<const Eigen::Vector3d> points, const Rgb& color) {
  if (points.empty()) return;
  // A few joint sizes across, so a marker stays visible beside the joint it is for.
  const double radius = impl_->characters.empty() ? 0.05 : 3.5 * impl_->characters.front().radius;
  vtkNew<vtkPoints> vp;
  for (const auto& p : points) {
    vp->InsertNextPoint(p.x(), p.y(), p.z());
    impl_->extraPoints.push_back(p);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(vp);
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(radius);
  sphere->SetThetaResolution(20);
  sphere->SetPhiResolution(14);
  vtkNew<vtkGlyph3DMapper> mapper;
  mapper->SetInputData(poly);
  mapper->SetSourceConnection(sphere->GetOutputPort());
  mapper->ScalingOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(color[0], color[1], color[2]);
  actor->GetProperty()->SetRepresentationToWireframe();
  actor->GetProperty()->SetLineWidth(1.5);
  actor->GetProperty()->LightingOff();
  impl_->renderer->AddActor(actor);
  impl_->extras.push_back(actor);
}

int SceneView::addHandle(const Eigen::Vector3d& point, const Rgb& color) {
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(impl_->characters.empty() ? 0.05 : 3.0 * impl_->characters.front().radius);
  sphere->SetThetaResolution(20);
  sphere->SetPhiResolution(14);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(sphere->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(color[0], color[1], color[2]);
  drawScreenDoor(actor);
  actor->SetPosition(point.x(), point.y(), point.z());
  impl_->renderer->AddActor(actor);
  impl_->handles.emplace_back(actor, point);
  impl_->extraPoints.push_back(point);
  return static_cast<int>(impl_->handles.size()) - 1;
}

void SceneView::moveHandle(int handle, const Eigen::Vector3d& point) {
  auto& h = impl_->handles.at(static_cast<std::size_t>(handle));
  h.second = point;
  h.first->SetPosition(point.x(), point.y(), point.z());
}

Eigen::Vector3d SceneView::handlePosition(int handle) const {
  return impl_->handles.at(static_cast<std::size_t>(handle)).second;
}

void SceneView::setHandleVisible(int handle, bool shown) {
  impl_->handles.at(static_cast<std::size_t>(handle)).first->SetVisibility(shown);
}

bool SceneView::handleVisible(int handle) const {
  return impl_->handles.at(static_cast<std::size_t>(handle)).first->GetVisibility() != 0;
}

int SceneView::handleCount() const {
  return static_cast<int>(impl_->handles.size());
}

Eigen::Vector3d SceneView::fromPixel(const Eigen::Vector2d& pixel,
                                     const Eigen::Vector3d& atDepthOf) const {
  vtkRenderer* r = impl_->renderer;
  r->SetWorldPoint(atDepthOf.x(), atDepthOf.y(), atDepthOf.z(), 1.0);
  r->WorldToDisplay();
  const double depth = r->GetDisplayPoint()[2];
  r->SetDisplayPoint(pixel.x(), pixel.y(), depth);
  r->DisplayToWorld();
  const double* w = r->GetWorldPoint();
  return w[3] != 0 ? Eigen::Vector3d(w[0], w[1], w[2]) / w[3] : atDepthOf;
}

void SceneView::setJointLabels(bool shown) {
  impl_->labels = shown;
  for (auto& c : impl_->characters)
    for (auto& l : c.labels) l->SetVisibility(shown);
}

void SceneView::addBody(int character, std::shared_ptr<const core::BodyMesh> body, double scale,
                        core::Skinning skinning,
                        std::shared_ptr<const core::SurfaceSequence> surface) {
  Character& c = impl_->characters.at(character);
  if (!body || body->parents.size() != c.input.parents.size())
    throw core::InputError("a body needs the joints of its character's skeleton");
  if (surface && surface->vertexCount != body->vertexCount())
    throw core::InputError("a body's surface sequence needs the body's vertices");
  if (c.body) impl_->renderer->RemoveActor(c.body->actor);
  c.body = std::make_unique<BodyActors>();
  c.body->body = std::move(body);
  c.body->scale = scale;
  c.body->skinning = skinning;
  c.body->exaggerated = std::move(surface);
  c.body->build(c.color);
  impl_->renderer->AddActor(c.body->actor);
  setFrame(impl_->frame);
}

bool SceneView::hasBody(int character) const {
  return impl_->characters.at(character).body != nullptr;
}

void SceneView::setSkeletonVisible(int character, bool shown) {
  SkeletonActors& a = *impl_->characters.at(character).actors;
  a.boneActor->SetVisibility(shown);
  a.jointActor->SetVisibility(shown);
}

void SceneView::setFrame(int frame) {
  impl_->frame = std::max(0, frame);
  for (auto& c : impl_->characters) {
    const int n = c.positions->frameCount();
    if (n == 0) continue;
    const int f = std::min(impl_->frame, n - 1);
    c.actors->pose(*c.positions, f);
    if (c.body) c.body->pose(*c.positions, f);
    for (std::size_t j = 0; j < c.labels.size(); ++j) {
      const Eigen::Vector3d p = c.positions->position(static_cast<int>(j), f);
      c.labels[j]->SetPosition(p.x(), p.y(), p.z());
    }
  }
}

int SceneView::frame() const {
  return impl_->frame;
}

Eigen::Vector3d SceneView::jointPosition(int character, int joint) const {
  const Character& c = impl_->characters.at(character);
  if (joint < 0 || joint >= c.positions->jointCount() || c.positions->frameCount() == 0)
    throw std::out_of_range("no joint " + std::to_string(joint) + " to draw");
  const int f = std::min(impl_->frame, c.positions->frameCount() - 1);
  return c.positions->position(joint, f);
}

Eigen::Vector2d SceneView::toPixel(const Eigen::Vector3d& world) const {
  vtkRenderer* r = impl_->renderer;
  r->SetWorldPoint(world.x(), world.y(), world.z(), 1.0);
  r->WorldToDisplay();
  const double* d = r->GetDisplayPoint();
  return {d[0], d[1]};
}

// Everything drawn over frames [first, last] (skeletons sampled, trajectories, ghosts, markers),
// its bounding box, the characters' summed travel on the floor and the tallest standing height.
struct SceneView::Framed {
  std::vector<Eigen::Vector3d> points;
  Eigen::Vector3d lo, hi;
  Eigen::Vector2d travel = Eigen::Vector2d::Zero();
  double height = 1;
};

std::optional<SceneView::Framed> SceneView::framed(int first, int last) const {
  Framed out;
  std::vector<Eigen::Vector3d>& pts = out.points;
  pts = impl_->extraPoints;
  Eigen::Vector2d& travel = out.travel;
  double height = 0;
  for (const auto& c : impl_->characters) {
    const auto& p = *c.positions;
    if (p.frameCount() == 0) continue;
    const int a = std::clamp(first, 0, p.frameCount() - 1);
    const int b = std::clamp(last, a, p.frameCount() - 1);
    const int step = std::max(1, (b - a) / 200);
    for (int f = a; f <= b; f += step)
      for (int j = 0; j < p.jointCount(); ++j) pts.push_back(p.position(j, f));
    for (int j = 0; j < p.jointCount(); ++j) pts.push_back(p.position(j, b));
    if (c.body) {
      // A body reaches past the joints (the head's top, the hands): a sample of its surface on
      // a few frames.
      BodyActors& body = *c.body;
      for (int k = 0; k <= 8; ++k) {
        body.pose(p, a + (b - a) * k / 8);
        for (vtkIdType v = 0; v < body.points->GetNumberOfPoints(); v += 8) {
          double x[3];
          body.points->GetPoint(v, x);
          pts.emplace_back(x[0], x[1], x[2]);
        }
      }
      body.pose(p, std::min(impl_->frame, p.frameCount() - 1));
    }
    const Eigen::Vector3d d = p.position(0, b) - p.position(0, a);
    travel += Eigen::Vector2d(d.x(), d.z()).cwiseAbs();
    height = std::max(height, standingHeight(p));
  }
  if (pts.empty()) return std::nullopt;
  out.height = height > 0 ? height : 1;
  out.lo = out.hi = pts.front();
  for (const auto& p : pts) {
    out.lo = out.lo.cwiseMin(p);
    out.hi = out.hi.cwiseMax(p);
  }
  return out;
}

void SceneView::frameCamera(int first, int last, double aspect) {
  const std::optional<Framed> framing = framed(first, last);
  if (!framing) return;
  const std::vector<Eigen::Vector3d>& pts = framing->points;
  const Eigen::Vector3d &lo = framing->lo, &hi = framing->hi;
  const Eigen::Vector2d& travel = framing->travel;
  const double height = framing->height;
  // Characters side by side along x, or a walk along x: look along z; a walk along z: along x.
  const Eigen::Vector3d extent = hi - lo;
  const bool alongX = extent.x() + travel.x() >= extent.z() + travel.y();
  const Eigen::Vector3d across = alongX ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(1, 0, 0);
  const Eigen::Vector3d center = 0.5 * (lo + hi);
  // Across the travel, turned a little towards its direction, and 15° from above.
  const Eigen::Vector3d sideways = alongX ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(0, 0, -1);
  const double elevation = 15.0 * M_PI / 180.0;
  const Eigen::Vector3d view = (std::cos(elevation) * (across + 0.35 * sideways).normalized() +
                                std::sin(elevation) * Eigen::Vector3d::UnitY())
                                   .normalized();
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  camera->SetViewAngle(30);
  camera->SetFocalPoint(center.data());
  camera->SetViewUp(0, 1, 0);
  // Distance so the projected points fit with a margin: try a far position, measure how much of
  // the view they fill, move in proportionally (the projection is exact for a pinhole camera).
  const double radius = 0.5 * extent.norm() + 1e-9;
  double distance = radius / std::sin(15.0 * M_PI / 180.0);
  for (int pass = 0; pass < 3; ++pass) {
    const Eigen::Vector3d eye = center + distance * view;
    camera->SetPosition(eye.data());
    camera->SetClippingRange(0.01 * distance, 10 * distance + 4 * radius);
    vtkMatrix4x4* m = camera->GetCompositeProjectionTransformMatrix(aspect, -1, 1);
    double fill = 0;
    for (const auto& p : pts) {
      const double in[4] = {p.x(), p.y(), p.z(), 1};
      double out[4];
      m->MultiplyPoint(in, out);
      if (out[3] <= 0) continue;
      fill = std::max({fill, std::abs(out[0] / out[3]), std::abs(out[1] / out[3])});
    }
    if (fill <= 0) break;
    distance *= fill / 0.85;  // 85 % of the half-width or half-height, whichever is tighter
  }
  // Clip planes around everything the camera was framed for, not just the current posture (a
  // later frame may stand elsewhere), with room for the ground grid's margin.
  const Eigen::Vector3d eye = center + distance * view;
  double nearest = 1e300, farthest = 0;
  for (const auto& p : pts) {
    const double depth = (p - eye).dot(-view);
    nearest = std::min(nearest, depth);
    farthest = std::max(farthest, depth);
  }
  const double slack = 2.0 * std::max(height, 1e-9);
  camera->SetClippingRange(std::max(0.01 * distance, nearest - slack), farthest + 2 * slack);
  placeGround(*framing);
}

void SceneView::frameSphere(const Eigen::Vector3d& center, double radius, double aspect) {
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  const Eigen::Vector3d eye(camera->GetPosition()), focal(camera->GetFocalPoint());
  const Eigen::Vector3d back = (eye - focal).normalized();
  // The tighter of the vertical and horizontal half angles, and a 15 % margin.
  const double halfV = 0.5 * camera->GetViewAngle() * M_PI / 180.0;
  const double halfH = std::atan(std::tan(halfV) * std::max(aspect, 1e-3));
  const double distance = std::max(radius, 1e-9) / 0.85 / std::sin(std::min(halfV, halfH));
  const Eigen::Vector3d at = center + distance * back;
  camera->SetFocalPoint(center.data());
  camera->SetPosition(at.data());
  impl_->renderer->ResetCameraClippingRange();
}

void SceneView::moveCamera(const Eigen::Vector3d& offset) {
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  const Eigen::Vector3d eye = Eigen::Vector3d(camera->GetPosition()) + offset;
  const Eigen::Vector3d focal = Eigen::Vector3d(camera->GetFocalPoint()) + offset;
  camera->SetPosition(eye.data());
  camera->SetFocalPoint(focal.data());
  impl_->renderer->ResetCameraClippingRange();
}

std::pair<Eigen::Vector3d, double> SceneView::postureSphere(int character) const {
  const Character& c = impl_->characters.at(static_cast<std::size_t>(character));
  const core::Trajectories& p = *c.positions;
  if (p.frameCount() == 0 || p.jointCount() == 0) return {Eigen::Vector3d::Zero(), 1.0};
  const int f = std::min(impl_->frame, p.frameCount() - 1);
  Eigen::Vector3d lo = p.position(0, f), hi = lo;
  for (int j = 1; j < p.jointCount(); ++j) {
    lo = lo.cwiseMin(p.position(j, f));
    hi = hi.cwiseMax(p.position(j, f));
  }
  return {0.5 * (lo + hi), std::max(0.5 * (hi - lo).norm(), 1e-6)};
}

void SceneView::placeGround(int first, int last) {
  if (const std::optional<Framed> framing = framed(first, last)) placeGround(*framing);
}

bool SceneView::hasGround() const {
  return impl_->ground && impl_->renderer->HasViewProp(impl_->ground);
}

// Ground grid: lines every 1, 2 or 5 × 10^k of about a quarter of the character's height, over
// the covered area and a margin, at the lowest point drawn.
void SceneView::placeGround(const Framed& framing) {
  const Eigen::Vector3d &lo = framing.lo, &hi = framing.hi;
  const double height = framing.height;
  if (impl_->ground) impl_->renderer->RemoveActor(impl_->ground);
  const double step = niceStep(0.5 * height);
  const double margin = 1.0 * height;
  const double x0 = std::floor((lo.x() - margin) / step) * step;
  const double x1 = std::ceil((hi.x() + margin) / step) * step;
  const double z0 = std::floor((lo.z() - margin) / step) * step;
  const double z1 = std::ceil((hi.z() + margin) / step) * step;
  const double y = lo.y() - 0.002 * height;
  vtkNew<vtkPoints> gp;
  vtkNew<vtkCellArray> gl;
  auto line = [&](double ax, double az, double bx, double bz) {
    const vtkIdType ids[2] = {gp->InsertNextPoint(ax, y, az), gp->InsertNextPoint(bx, y, bz)};
    gl->InsertNextCell(2, ids);
  };
  for (double x = x0; x <= x1 + 1e-9 * step; x += step) line(x, z0, x, z1);
  for (double z = z0; z <= z1 + 1e-9 * step; z += step) line(x0, z, x1, z);
  vtkNew<vtkPolyData> grid;
  grid->SetPoints(gp);
  grid->SetLines(gl);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(grid);
  impl_->ground = vtkSmartPointer<vtkActor>::New();
  impl_->ground->SetMapper(mapper);
  impl_->ground->GetProperty()->SetColor(0.55, 0.58, 0.62);
  impl_->ground->GetProperty()->LightingOff();
  impl_->renderer->AddActor(impl_->ground);
}

}  // namespace trajex::vis
