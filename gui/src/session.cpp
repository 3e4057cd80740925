#include "session.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QMetaObject>
#include <QPointer>
#include <QUnhandledException>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>
#include <utility>

#include "scene_edits.h"
#include "trajex/core/error.h"
#include "trajex/core/ik.h"
#include "trajex/core/kinematics.h"
#include "trajex/ops/compose.h"

namespace trajex::gui {

namespace {

// What the views show of a composed scene.
std::shared_ptr<Build> toBuild(ops::ComposeResult composed) {
  auto out = std::make_shared<Build>();
  if (composed.characters.empty()) return out;
  // The first character before its exaggeration (as ops::compose read it, not read again):
  // the plots compare with it and the view draws it see-through over the result.
  ops::ComposedCharacter& first = composed.characters.front();
  out->primary = first.source;
  out->primaryPositions = first.sourcePositions;
  out->filterTargets = first.targets;
  if (out->filterTargets)
    out->bonesBeforeIk =
        core::boneLengths(out->primary.skeleton, out->primaryPositions, *out->filterTargets);
  for (auto& p : composed.characters)
    out->characters.push_back(
        {p.name, p.take, core::jointPositions(p.take.skeleton, p.take.motion), p.summary});
  if (out->filterTargets && !out->characters.empty() &&
      out->characters[0].positions.frameCount() == out->primaryPositions.frameCount() &&
      out->characters[0].positions.jointCount() == out->primaryPositions.jointCount()) {
    // The result is placed; compare bone lengths on the same frames unplaced (lengths do not
    // change under placement, but the frames must line up).
    out->bonesAfterIk = core::boneLengths(out->primary.skeleton, out->primaryPositions,
                                          out->characters[0].positions);
  }
  out->preview = composed.preview;
  return out;
}

// The build itself, on a worker thread: the characters `cache` holds are reused, those built
// are kept there. Throws core::InputError for bad files, IkCancelled when cancelled.
std::shared_ptr<Build> buildScene(const scene::Scene& scene, ops::CharacterCache& cache,
                                  const std::shared_ptr<std::atomic<bool>>& cancel,
                                  const std::function<void(double)>& report) {
  QElapsedTimer timer;
  timer.start();
  ops::ComposeOptions options;
  options.cache = &cache;
  options.progress = [&](double f) {
    report(f);
    return !*cancel;
  };
  auto out = toBuild(ops::compose(scene, options));
  out->seconds = static_cast<double>(timer.nsecsElapsed()) / 1e9;
  return out;
}

// What the views need from a build beyond the build itself, made on the worker too so the UI
// thread only draws: the original placed like the exaggerated character.
std::shared_ptr<const Build> prepareForViews(std::shared_ptr<Build> out,
                                             const scene::Scene& scene) {
  if (out->filterTargets && !out->characters.empty() && !scene.characters.empty() &&
      out->characters[0].positions.frameCount() == out->primaryPositions.frameCount())
    out->primaryPlaced = edits::placed(scene.characters[0], out->primaryPositions);
  return out;
}

// Edits shown before their whole build arrives.
enum class Preview {
  None,
  Placement,  // characters moved or turned: the last positions moved alike (exact)
  Frames,     // characters to build: the frames around the one shown first
};

// Whether the characters of `next` differ from those of `last` only by their offset and heading.
bool onlyPlacementChanged(const scene::Scene& last, const scene::Scene& next) {
  if (next.characters.size() != last.characters.size()) return false;
  bool changed = false;
  for (std::size_t i = 0; i < next.characters.size(); ++i) {
    scene::CharacterSpec moved = last.characters[i];
    moved.offset = next.characters[i].offset;
    moved.headingDeg = next.characters[i].headingDeg;
    if (!(moved == next.characters[i])) return false;
    changed |= !(moved == last.characters[i]);
  }
  return changed;
}

// A take this long or longer is previewed: shorter ones build whole about as fast as a preview
// (which solves the IK chunk around the frame shown, and an end frame's when the passes that
// meet it reach there: one or two, once per pass).
constexpr int kPreviewedFrames = 4 * core::kIkChunkFrames;

// Which preview shows the change from `last` (the scene `build` is of) to `next`, whose
// characters `cache` may hold.
Preview previewable(const scene::Scene& last, const scene::Scene& next, const Build& build,
                    const ops::CharacterCache& cache) {
  if (last.characters.empty() || next.characters.empty() || !next.contacts.empty() ||
      !last.contacts.empty())
    return Preview::None;  // a contact ties characters' results together
  if (onlyPlacementChanged(last, next) && build.characters.size() == next.characters.size())
    return Preview::Placement;
  int longest = 0;
  for (const BuiltCharacter& c : build.characters)
    longest = std::max(longest, c.positions.frameCount());
  if (longest < kPreviewedFrames) return Preview::None;
  for (const scene::CharacterSpec& c : next.characters)
    if (!cache.find(c)) return Preview::Frames;
  return Preview::None;  // built from the cache: about as fast as a preview
}

// The last build with every character placed as `next` places it (positions, and the original
// under the first): rigid motions, exact.
std::shared_ptr<const Build> placementPreview(const Build& last, const scene::Scene& lastScene,
                                              const scene::Scene& next) {
  auto out = std::make_shared<Build>(last);
  out->preview = true;
  for (std::size_t i = 0; i < next.characters.size(); ++i) {
    const Eigen::Isometry3d move =
        scene::placement(next.characters[i]) * scene::placement(lastScene.characters[i]).inverse();
    if (move.isApprox(Eigen::Isometry3d::Identity())) continue;
    auto apply = [&](core::Trajectories& p) {
      for (int f = 0; f < p.frameCount(); ++f)
        for (int j = 0; j < p.jointCount(); ++j) p.setPosition(j, f, move * p.position(j, f));
    };
    apply(out->characters[i].positions);
    if (i == 0 && out->primaryPlaced) apply(*out->primaryPlaced);
  }
  return out;
}

// `next` built around scene frame `frame` (ops::ComposeOptions::previewFrame): the characters
// the cache holds whole, the others solved over the IK chunks around the frame only, which are
// the whole build's there. On CMU 86_01 0.1–0.2 s. A character the last build has too (the
// same file, placed alike) shows its last result away from the frame until the whole build
// arrives; a new one shows its pose before the IK there.
std::shared_ptr<const Build> framesPreview(const Build& last, const scene::Scene& lastScene,
                                           const scene::Scene& next, int frame,
                                           ops::CharacterCache& cache) {
  std::vector<char> cached;
  for (const scene::CharacterSpec& c : next.characters) cached.push_back(cache.find(c) != nullptr);
  ops::ComposeOptions options;
  options.cache = &cache;
  options.previewFrame = frame;
  auto out = toBuild(ops::compose(next, options));
  for (std::size_t i = 0; i < out->characters.size() && i < last.characters.size(); ++i) {
    const scene::CharacterSpec& a = lastScene.characters[i];
    const scene::CharacterSpec& b = next.characters[i];
    core::Trajectories& shown = out->characters[i].positions;
    const core::Trajectories& before = last.characters[i].positions;
    if (cached[i] || a.file != b.file || a.offset != b.offset || a.headingDeg != b.headingDeg ||
        a.timeOffsetS != b.timeOffsetS || shown.frameCount() != before.frameCount() ||
        shown.jointCount() != before.jointCount())
      continue;
    const double fps = out->characters[i].take.motion.fps();
    const int around = static_cast<int>(std::lround(options.previewAroundS * fps));
    const int first = std::clamp(frame - around, 0, shown.frameCount() - 1);
    const int count = std::clamp(frame + around, first, shown.frameCount() - 1) - first + 1;
    core::Trajectories spliced = before;
    spliced.data().middleRows(first, count) = shown.data().middleRows(first, count);
    shown = std::move(spliced);
  }
  return prepareForViews(std::move(out), next);
}

// Waits for a job. Waiting rethrows what the job threw, which its finished handler has reported
// (a failed build as buildFailed); here, and in the destructor most of all, it must only wait.
template <class Future>
void waitFor(Future& future) {
  try {
    future.waitForFinished();
  } catch (...) {
  }
}

}  // namespace

Session::Session(QObject* parent) : QObject(parent) {
  connect(&watcher_, &QFutureWatcher<std::shared_ptr<const Build>>::finished, this, [this] {
    // Superseded by a remembered build shown meanwhile: dropped (kept if it completed).
    const bool superseded = startedGeneration_ != generation_ && !pending_;
    try {
      std::shared_ptr<const Build> result;
      try {
        result = watcher_.result();
      } catch (const QUnhandledException& wrapped) {
        // QtConcurrent hands on what the build threw wrapped, and the wrapper's own what() says
        // only "std::exception": rethrow the original, with its file and line.
        if (wrapped.exception()) std::rethrow_exception(wrapped.exception());
        throw;
      }
      if (pending_ && building_ == scene_) {
        // The scene changed and came back while it was building (an undo and a redo): this
        // result is the one wanted.
        pending_ = false;
        previewFrame_ = -1;
      } else if (pending_) {  // a newer scene came in while this one was building
        pending_ = false;
        start();
        return;
      }
      if (superseded) {
        remember(result);
        return;
      }
      build_ = std::move(result);
      lastFull_ = build_;
      lastFullScene_ = building_;
      remember(build_);
      emit built();
    } catch (const core::IkCancelled&) {
      if (pending_) {
        pending_ = false;
        start();
        return;
      }
      if (!superseded) {
        dropPreview();
        emit buildCancelled();
      }
    } catch (const std::exception& e) {
      if (pending_) {
        pending_ = false;
        start();
        return;
      }
      if (!superseded) dropPreview();
      if (!superseded) emit buildFailed(QString::fromStdString(e.what()));
    }
  });
}

Session::~Session() {
  if (cancel_) *cancel_ = true;
  waitFor(watcher_);
  for (auto& f : running_) waitFor(f);
}

void Session::startDocument() {
  ++document_;
  remembered_.clear();
  lastFull_.reset();
  // A build of the last document still running keeps its own.
  cache_ = std::make_shared<ops::CharacterCache>();
  std::erase_if(running_, [](const QFuture<void>& f) { return f.isFinished(); });
}

void Session::setScene(const scene::Scene& scene) {
  scene_ = scene;
  const auto known = std::find_if(remembered_.begin(), remembered_.end(),
                                  [&](const auto& r) { return r.first == scene_; });
  if (known != remembered_.end()) {
    // Built before: shown in the next turn of the event loop, as a build arriving would be. A
    // build still running is of another scene: stopped, its result dropped.
    if (watcher_.isRunning()) *cancel_ = true;
    pending_ = false;
    previewFrame_ = -1;
    build_ = known->second;
    lastFull_ = build_;
    lastFullScene_ = scene_;
    std::rotate(known, known + 1, remembered_.end());  // the latest last
    const int generation = ++generation_;
    ++announcing_;
    QMetaObject::invokeMethod(
        this,
        [this, generation] {
          --announcing_;
          if (generation == generation_) emit built();
        },
        Qt::QueuedConnection);
    return;
  }
  if (watcher_.isRunning()) {
    *cancel_ = true;
    pending_ = true;
    return;
  }
  start();
}

void Session::remember(const std::shared_ptr<const Build>& build) {
  std::erase_if(remembered_, [&](const auto& r) { return r.first == building_; });
  remembered_.emplace_back(building_, build);
  if (remembered_.size() > kRememberedBuilds) remembered_.erase(remembered_.begin());
}

void Session::start() {
  startedGeneration_ = ++generation_;
  building_ = scene_;
  cancel_ = std::make_shared<std::atomic<bool>>(false);
  emit buildStarted();
  const scene::Scene scene = scene_;
  auto cancel = cancel_;
  QPointer<Session> self(this);
  // What must be built again is shown first around the frame on screen, a placement all over.
  std::shared_ptr<const Build> base;
  const int frame = std::exchange(previewFrame_, -1);
  const Preview kind = frame >= 0 && lastFull_
                           ? previewable(lastFullScene_, scene_, *lastFull_, *cache_)
                           : Preview::None;
  if (kind != Preview::None) base = lastFull_;
  const scene::Scene baseScene = lastFullScene_;
  const int generation = generation_;
  auto cache = cache_;
  watcher_.setFuture(
      QtConcurrent::run([scene, cancel, self, base, baseScene, kind, frame, generation, cache] {
        if (base) {
          std::shared_ptr<const Build> preview;
          try {
            preview = kind == Preview::Placement
                          ? placementPreview(*base, baseScene, scene)
                          : framesPreview(*base, baseScene, scene, frame, *cache);
          } catch (const std::exception&) {
            // The whole build that follows reports what is wrong.
          }
          if (preview && self)
            QMetaObject::invokeMethod(
                self.data(),
                [self, preview, generation] {
                  if (self) self->showPreview(preview, generation);
                },
                Qt::QueuedConnection);
        }
        return prepareForViews(buildScene(scene, *cache, cancel,
                                          [self](double f) {
                                            if (self)
                                              QMetaObject::invokeMethod(
                                                  self.data(),
                                                  [self, f] {
                                                    if (self) emit self->buildProgress(f);
                                                  },
                                                  Qt::QueuedConnection);
                                          }),
                               scene);
      }));
}

void Session::showPreview(std::shared_ptr<const Build> preview, int generation) {
  // Not when the scene changed meanwhile, nor when the build it previews was cancelled.
  if (generation != generation_ || pending_ || (cancel_ && *cancel_)) return;
  build_ = std::move(preview);
  emit built();
}

void Session::dropPreview() {
  // A build that did not complete leaves the last whole one on screen, not half of its preview.
  if (!build_ || !build_->preview) return;
  build_ = lastFull_;
  emit built();
}

bool Session::busy() const {
  return watcher_.isRunning() || pending_ || jobs_ > 0 || announcing_ > 0;
}

void Session::cancel() {
  pending_ = false;
  if (cancel_) *cancel_ = true;
}

void Session::waitForBuild() {
  while (busy()) {
    waitFor(watcher_);
    for (auto& f : running_) waitFor(f);
    QCoreApplication::processEvents(QEventLoop::AllEvents, 50);
  }
  QCoreApplication::processEvents();
}

void Session::setSegments(std::vector<SegmentEntry> segments) {
  segments_ = std::move(segments);
  emit segmentsChanged();
}

void Session::setCue(segmentation::Cue cue) {
  cue_ = std::move(cue);
}

}  // namespace trajex::gui
