#include "scene_viewport.h"

#include <vtkCamera.h>
#include <vtkCullerCollection.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include <QDateTime>
#include <QTimer>
#include <sstream>

#include "document.h"
#include "trajex/body/body_builder.h"
#include "trajex/core/error.h"
#include "trajex/core/retarget.h"
#include "trajex/ops/compose.h"
#include "trajex/ops/surface.h"
#include "trajex/vis/scene_view.h"
#include "ui_steps.h"

namespace trajex::gui {

namespace {
// How far a followed root moved from `from` to `to` along the floor: the camera does not bob
// with the hips.
Eigen::Vector3d alongTheFloor(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  return {to.x() - from.x(), 0, to.z() - from.z()};
}
}  // namespace

SceneViewport::SceneViewport(Document& document, VtkSurface surface, QWidget* parent)
    : QObject(parent), document_(document), view_(new VtkViewWidget(true, surface, parent)) {
  VtkBridge& vtk = view_->vtk();
  connect(&vtk, &VtkBridge::clicked, this, &SceneViewport::pick);
  connect(&vtk, &VtkBridge::dragStarted, this, [this](double x, double y) {
    // The handle drawn nearest the press, within 15 pixels.
    draggedHandle_ = -1;
    double best = 15 * view_->devicePixelRatioF();
    for (int h = 0; scene_ && h < static_cast<int>(handles_.size()); ++h) {
      if (!scene_->handleVisible(h)) continue;
      const double d = (scene_->toPixel(handles_[h].point) - Eigen::Vector2d(x, y)).norm();
      if (d < best) {
        best = d;
        draggedHandle_ = h;
      }
    }
  });
  connect(&vtk, &VtkBridge::dragged, this, [this](double x, double y) {
    if (draggedHandle_ < 0 || !scene_) return;
    handles_[draggedHandle_].point = scene_->fromPixel({x, y}, handles_[draggedHandle_].point);
    scene_->moveHandle(draggedHandle_, handles_[draggedHandle_].point);
    view_->requestPaint();
  });
  connect(&vtk, &VtkBridge::dragFinished, this, [this](double x, double y) {
    if (draggedHandle_ >= 0) dragHandle(draggedHandle_, x, y);
    draggedHandle_ = -1;
  });
  connect(&vtk, &VtkBridge::painted, this, [this] {
    // Frames painted per second over the last second, for the status bar.
    const qint64 now = QDateTime::currentMSecsSinceEpoch();
    if (lastFpsSample_ == 0) lastFpsSample_ = now;
    if (now - lastFpsSample_ >= 1000) {
      measuredFps_ = 1000.0 * (view_->framesPainted() - paintsAtLastSample_) /
                     static_cast<double>(now - lastFpsSample_);
      paintsAtLastSample_ = view_->framesPainted();
      lastFpsSample_ = now;
      emit fpsMeasured(measuredFps_);
    }
  });
  // Rebuilt in a turn of the event loop of its own, not in the handler of the build's arrival
  // with every other panel's update: each turn stays short.
  connect(&document_.session(), &Session::built, this, &SceneViewport::scheduleRebuild);
  // Once the empty view is on screen, its GL programs are made (warmUp).
  connect(&vtk, &VtkBridge::painted, this, [this] {
    if (!warmedUp_) document_.steps().post(UiStepWarmUp, [this] { warmUp(); });
  });
  connect(&document_, &Document::selectedJointChanged, this, &SceneViewport::scheduleRebuild);
  connect(&document_, &Document::viewOptionsChanged, this, &SceneViewport::scheduleRebuild);
  connect(&document_, &Document::started, this, [this] {
    cameraFramed_ = false;
    followed_ = -1;
  });
  connect(&document_, &Document::frameChanged, this, [this](int frame) {
    if (scene_) scene_->setFrame(frame);
    showHandles();
    follow();
    view_->requestPaint();
  });
}

SceneViewport::~SceneViewport() = default;

void SceneViewport::scheduleRebuild() {
  document_.steps().post(UiStepScene, [this] {
    rebuild();
    document_.steps().awaitPaint(*view_);
  });
}

void SceneViewport::warmUp() {
  // Everything a scene draws — a character, the see-through original, paths, a handle, the
  // floor — is drawn with GL programs of its own, and compiling them (Mesa's software
  // rasterizer) made the first paint of an opened take 60-70 ms long and the first
  // exaggeration's 25-40 ms longer, over the 50 ms an edit may hold the UI thread. They are
  // compiled once per view here, in a paint of their own before any take is opened: a small
  // scene behind a camera of its own, so it draws no pixel.
  if (warmedUp_) return;
  warmedUp_ = true;
  core::Trajectories chain(3, 2);  // three joints in a line, two frames, all at z >= 10
  for (int f = 0; f < 2; ++f)
    for (int j = 0; j < 3; ++j)
      chain.setPosition(j, f, Eigen::Vector3d(0.1 * f, 1.0 - 0.5 * j, 10));
  vis::SceneView warm;
  for (const bool reference : {false, true}) {
    vis::CharacterInput c;
    c.parents = {-1, 0, 1};
    c.positions = chain;
    c.reference = reference;
    warm.addCharacter(std::move(c));
  }
  warm.addTrajectory(0, 2, chain, 0, 1, vis::TrajectoryStyle::Modified);
  warm.addTrajectory(0, 2, chain, 0, 1, vis::TrajectoryStyle::Original);
  warm.addHandle(chain.position(2, 1), vis::kTargetMarker);
  warm.placeGround(0, 1);
  vtkSmartPointer<vtkRenderer> renderer = warm.renderer();
  // Not culled (a culled prop is not drawn, so its programs are not made), and behind the
  // camera: every joint lies at z >= 10 and the camera looks from the origin towards -z.
  renderer->GetCullers()->RemoveAllItems();
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetPosition(0, 0, 0);
  camera->SetFocalPoint(0, 0, -1);
  camera->SetViewUp(0, 1, 0);
  camera->SetClippingRange(0.1, 1);
  view_->vtk().warmUp(renderer);
  document_.steps().awaitPaint(*view_);
}

void SceneViewport::viewAll() {
  cameraFramed_ = false;
  rebuild();
}

void SceneViewport::frameSelected(int character) {
  if (!scene_ || character < 0 || character >= scene_->characterCount()) return;
  auto [center, radius] = scene_->postureSphere(character);
  // Centred on the selected joint, wide enough for the whole posture around it.
  const Build* b = document_.build();
  if (b && character < static_cast<int>(b->characters.size()) &&
      !document_.selectedJoint().isEmpty())
    if (const auto j =
            b->characters[character].take.skeleton.find(document_.selectedJoint().toStdString()))
      try {
        // The scene shown may still be of the last build (it is remade a turn later).
        const Eigen::Vector3d joint = scene_->jointPosition(character, *j);
        radius += (joint - center).norm();
        center = joint;
      } catch (const std::out_of_range&) {
      }
  scene_->frameSphere(
      center, radius,
      static_cast<double>(std::max(1, view_->width())) / std::max(1, view_->height()));
  followedAt_ = followedRoot();
  view_->requestPaint();
}

void SceneViewport::showHandles() {
  // A handle is where its joint ends: shown over the frames the edit moves, not on the rest of
  // the take, where it would mark a place the character never goes.
  const int frame = document_.frame();
  for (int h = 0; scene_ && h < static_cast<int>(handles_.size()); ++h)
    scene_->setHandleVisible(h, frame >= handles_[h].first && frame <= handles_[h].last);
}

void SceneViewport::setFollow(int character) {
  followed_ = character;
  if (followed_ >= 0) frameSelected(followed_);
}

Eigen::Vector3d SceneViewport::followedRoot() const {
  if (!scene_ || followed_ < 0 || followed_ >= scene_->characterCount())
    return Eigen::Vector3d::Zero();
  try {
    return scene_->jointPosition(followed_, 0);
  } catch (const std::out_of_range&) {  // a character without frames
    return Eigen::Vector3d::Zero();
  }
}

void SceneViewport::follow() {
  if (!scene_ || followed_ < 0 || followed_ >= scene_->characterCount()) return;
  const Eigen::Vector3d root = followedRoot();
  scene_->moveCamera(alongTheFloor(followedAt_, root));
  followedAt_ = root;
}

std::shared_ptr<const core::BodyMesh> SceneViewport::bodyOf(int i, const std::string& name,
                                                            const core::io::Take& take) {
  const auto& characters = document_.scene().characters;
  const double age = i < static_cast<int>(characters.size()) ? ops::bodyAge(characters[i]) : 0;
  body::BodyShape shape;
  shape.ageYears = age;
  if (take.motion.frameCount() > 0) shape.frame = take.motion.frameChannels(0);
  // A body depends on the skeleton, the age and, where translation channels place the joints
  // (Bandai Namco), the first frame: those make its key.
  std::ostringstream key;
  key.precision(17);
  key << name << '|' << take.skeleton.jointCount() << '|' << core::standingStature(take.skeleton)
      << '|' << age;
  bool placedByTranslations = false;
  for (int j = 0; j < take.skeleton.jointCount(); ++j)
    placedByTranslations = placedByTranslations || (take.skeleton.hasAnimatedTranslation(j) &&
                                                    take.skeleton.parent(j) >= 0);
  if (placedByTranslations)
    for (double v : shape.frame) key << '|' << v;
  auto& cached = bodyCache_[key.str()];
  if (!cached) {
    try {
      cached = std::make_shared<const core::BodyMesh>(body::buildBody(take.skeleton, shape));
    } catch (const core::InputError&) {
      // A skeleton without arms, legs or head gets no body: its stick figure stays.
      return nullptr;
    }
  }
  return cached;
}

SceneViewport::ShownSurface SceneViewport::surfaceOf(const std::shared_ptr<const Build>& b) {
  const auto& characters = document_.scene().characters;
  // Why the box, when ticked, has nothing to draw: said once on the status bar, not per rebuild.
  QString missing;
  if (document_.exaggerateSurface() && !document_.showBodies())
    missing = "Body surface: show the bodies (View ▸ Show bodies, B)";
  else if (document_.exaggerateSurface() &&
           (characters.empty() || !characters[0].exaggerate || !b->primaryPlaced ||
            characters[0].exaggerate->movesEndPoints()))
    missing = "Body surface: apply a whole-take filter (end points move the joints, not the body)";
  if (!document_.exaggerateSurface() || !missing.isEmpty()) {
    if (!missing.isEmpty() && missing != surfaceNote_) emit document_.message(missing);
    surfaceNote_ = missing;
    surface_ = {};
    surfaceBuild_ = nullptr;
    return {};
  }
  surfaceNote_.clear();
  if (surfaceBuild_ == b.get()) return surface_;
  surface_ = {};
  surfaceBuild_ = b.get();  // one attempt per build, whatever its outcome
  ShownSurface shown;
  const std::shared_ptr<const core::BodyMesh> body = bodyOf(0, b->characters[0].name, b->primary);
  if (!body) return {};
  ops::SurfaceRequest request;
  request.filter = *ops::exaggerateRequest(*characters[0].exaggerate, "").filter;
  ops::SurfaceResult result;
  try {
    result = ops::exaggerateSurface(b->primary, *b->primaryPlaced, *body, request);
  } catch (const core::InputError& e) {
    emit document_.message(QString("No body surface: %1").arg(e.what()));
    return {};
  }
  const core::SurfaceFilterReport& report = result.report.perFrame;
  shown.surface = std::make_shared<const core::SurfaceSequence>(std::move(result.surface));
  shown.positions = std::shared_ptr<const core::Trajectories>(b, &*b->primaryPlaced);
  shown.parents.assign(b->primary.skeleton.parents().begin(), b->primary.skeleton.parents().end());
  emit document_.message(
      QString("Body surface: volume change up to %1 %, %2 flipped triangle-frames")
          .arg(100 * report.maxFilteredVolumeChange(), 0, 'f', 1)
          .arg(report.flippedTriangleFrames()));
  surface_ = shown;
  return shown;
}

void SceneViewport::rebuild() {
  const std::shared_ptr<const Build> shared = document_.session().sharedBuild();
  const Build* b = shared.get();
  if (!b || b->characters.empty()) return;
  // The views share the build's positions (kept alive with it) instead of copying them: a copy
  // of each character's, on CMU 86_01, held the UI thread about 10 ms per character.
  auto sharedPositions = [&](const core::Trajectories& p) {
    return std::shared_ptr<const core::Trajectories>(shared, &p);
  };
  const bool trajectories = document_.showTrajectories() && !document_.selectedJoint().isEmpty();
  const std::string joint = document_.selectedJoint().toStdString();
  auto next = std::make_unique<vis::SceneView>();
  bodies_.clear();
  const ShownSurface surface = surfaceOf(shared);
  for (const BuiltCharacter& c : b->characters) {
    const bool surfaced = surface.surface && bodies_.empty();
    vis::CharacterInput ci;
    ci.name = c.name;
    if (surfaced)
      ci.parents = surface.parents;
    else
      ci.parents.assign(c.take.skeleton.parents().begin(), c.take.skeleton.parents().end());
    // No joint names: the view shows no labels, and a label actor per joint per character
    // made a rebuild several milliseconds longer.
    const int index = next->addCharacter(
        std::move(ci), surfaced ? surface.positions : sharedPositions(c.positions));
    if (surfaced) {
      bodies_.push_back(bodyOf(index, c.name, b->primary));
      next->addBody(index, bodies_.back(), 1, core::Skinning::DualQuaternion, surface.surface);
    } else {
      bodies_.push_back(document_.showBodies() ? bodyOf(index, c.name, c.take) : nullptr);
      if (bodies_.back()) next->addBody(index, bodies_.back());
    }
    // The path of what is drawn: with a filtered surface, the joints as captured.
    const core::Skeleton& skeleton = surfaced ? b->primary.skeleton : c.take.skeleton;
    const core::Trajectories& positions = surfaced ? *surface.positions : c.positions;
    if (trajectories)
      if (const auto j = skeleton.find(joint))
        next->addTrajectory(index, *j, positions, 0, positions.frameCount() - 1,
                            vis::TrajectoryStyle::Modified);
  }
  // The exaggerated character's take before exaggeration, placed as the scene places the
  // character (placed on the worker with the build): its path in grey and, optionally, its
  // skeleton translucent over the result.
  if (b->primaryPlaced) {
    const core::Trajectories& original = *b->primaryPlaced;
    if (trajectories)
      if (const auto j = b->primary.skeleton.find(joint))
        next->addTrajectory(0, *j, original, 0, original.frameCount() - 1,
                            vis::TrajectoryStyle::Original);
    if (document_.showOriginal()) {
      vis::CharacterInput reference;
      reference.name = "original";
      reference.parents.assign(b->primary.skeleton.parents().begin(),
                               b->primary.skeleton.parents().end());
      reference.reference = true;
      next->addCharacter(std::move(reference),
                         sharedPositions(original));  // last, so the others keep their colours
    }
  }
  // End-point handles: where the moved joints end (before IK), placed like the character.
  handles_ = edits::endPointHandles(document_.scene().characters[0], *b);
  for (const auto& h : handles_) next->addHandle(h.point, vis::kTargetMarker);
  next->setFrame(document_.frame());
  view_->setRenderer(next->renderer());
  // The camera is kept across rebuilds (so edits do not move the view) unless asked.
  if (!cameraFramed_ || !scene_) {
    next->frameCamera(
        0, next->frameCount() - 1,
        static_cast<double>(std::max(1, view_->width())) / std::max(1, view_->height()));
    cameraFramed_ = true;
  } else {
    next->renderer()->GetActiveCamera()->DeepCopy(scene_->renderer()->GetActiveCamera());
    // The floor comes with the framing; a view that keeps the camera places its own.
    next->placeGround(0, next->frameCount() - 1);
    next->renderer()->ResetCameraClippingRange();
  }
  scene_ = std::move(next);
  showHandles();
  followedAt_ = followedRoot();
  view_->requestPaint();
}

ExportedView::ExportedView(const SceneViewport& viewport, int width, int height)
    : build_(viewport.document().session().sharedBuild()),
      window_(width, height),
      followed_(viewport.followed()) {
  if (!build_ || build_->characters.empty())
    throw core::InputError("nothing to export: no take is open");
  const SceneViewport::ShownSurface& surface = viewport.surface();
  for (const BuiltCharacter& c : build_->characters) {
    const bool surfaced = surface.surface && scene_.characterCount() == 0;
    vis::CharacterInput ci;
    ci.name = c.name;
    if (surfaced)
      ci.parents = surface.parents;
    else
      ci.parents.assign(c.take.skeleton.parents().begin(), c.take.skeleton.parents().end());
    const int index = scene_.addCharacter(
        std::move(ci), surfaced ? surface.positions
                                : std::shared_ptr<const core::Trajectories>(build_, &c.positions));
    if (index < static_cast<int>(viewport.bodies().size()) && viewport.bodies()[index])
      scene_.addBody(index, viewport.bodies()[index], 1, core::Skinning::DualQuaternion,
                     surfaced ? surface.surface : nullptr);
  }
  window_.show(scene_.renderer());
  scene_.placeGround(0, scene_.frameCount() - 1);
  if (const vis::SceneView* shown = viewport.sceneView())
    scene_.renderer()->GetActiveCamera()->DeepCopy(shown->renderer()->GetActiveCamera());
  else
    scene_.frameCamera(0, scene_.frameCount() - 1, window_.aspect());
  scene_.setFrame(viewport.document().frame());
  if (followed_ >= scene_.characterCount() ||
      (followed_ >= 0 && build_->characters[followed_].positions.frameCount() == 0))
    followed_ = -1;
  if (followed_ >= 0) followedAt_ = scene_.jointPosition(followed_, 0);
  scene_.renderer()->ResetCameraClippingRange();
}

vis::Image ExportedView::render(int frame) {
  scene_.setFrame(frame);
  if (followed_ >= 0) {
    const Eigen::Vector3d root = scene_.jointPosition(followed_, 0);
    scene_.moveCamera(alongTheFloor(followedAt_, root));
    followedAt_ = root;
  }
  scene_.renderer()->ResetCameraClippingRange();
  return window_.capture();
}

void SceneViewport::dragHandle(int handle, double x, double y) {
  if (handle < 0 || handle >= static_cast<int>(handles_.size()) || !scene_) return;
  handles_[handle].point = scene_->fromPixel({x, y}, handles_[handle].point);
  emit handlesDropped(handles_);
}

void SceneViewport::pick(double x, double y) {
  if (!scene_) return;
  // The joint drawn nearest the click, within 15 pixels.
  double best = 15 * view_->devicePixelRatioF();
  int bestCharacter = -1, bestJoint = -1;
  const Build* b = document_.build();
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
  emit jointPicked(
      QString::fromStdString(b->characters[bestCharacter].take.skeleton.name(bestJoint)),
      QString::fromStdString(b->characters[bestCharacter].name));
}

}  // namespace trajex::gui
