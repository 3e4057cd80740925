#include "session.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QMetaObject>
#include <QPointer>
#include <QUnhandledException>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>

#include "scene_edits.h"
#include "trajex/core/error.h"
#include "trajex/core/ik.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/kinematics.h"
#include "trajex/ops/compose.h"

namespace trajex::gui {

namespace {

// The build itself, on a worker thread. Throws core::InputError for bad files, IkCancelled when
// cancelled.
std::shared_ptr<const Build> buildScene(const scene::Scene& scene,
                                        const std::shared_ptr<std::atomic<bool>>& cancel,
                                        const std::function<void(double)>& report) {
  QElapsedTimer timer;
  timer.start();
  auto out = std::make_shared<Build>();
  if (scene.characters.empty()) return out;
  ops::ComposeResult composed = ops::compose(scene, [&](double f) {
    report(f);
    return !*cancel;
  });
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
  out->seconds = static_cast<double>(timer.nsecsElapsed()) / 1e9;
  return out;
}

// What the views need from a build beyond the build itself, made on the worker too so the UI
// thread only draws: the original placed like the exaggerated character.
std::shared_ptr<const Build> prepareForViews(std::shared_ptr<const Build> built,
                                             const scene::Scene& scene) {
  // Freshly made by buildScene and not shared yet.
  auto out = std::const_pointer_cast<Build>(std::move(built));
  if (out->filterTargets && !out->characters.empty() && !scene.characters.empty() &&
      out->characters[0].positions.frameCount() == out->primaryPositions.frameCount())
    out->primaryPlaced = edits::placed(scene.characters[0], out->primaryPositions);
  return out;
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
      if (pending_) {  // a newer scene came in while this one was building
        pending_ = false;
        start();
        return;
      }
      if (superseded) {
        remember(result);
        return;
      }
      build_ = std::move(result);
      remember(build_);
      emit built();
    } catch (const core::IkCancelled&) {
      if (pending_) {
        pending_ = false;
        start();
        return;
      }
      if (!superseded) emit buildCancelled();
    } catch (const std::exception& e) {
      if (pending_) {
        pending_ = false;
        start();
        return;
      }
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
    build_ = known->second;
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
  watcher_.setFuture(QtConcurrent::run([scene, cancel, self] {
    return prepareForViews(buildScene(scene, cancel,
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
