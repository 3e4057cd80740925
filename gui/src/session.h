#pragma once

// What the desktop application works on: a scene (the multi-character scene of trajex::scene —
// the opened take is its first character, with its exaggeration; more characters are other
// takes or retargeted children, each placed) and the segments of the first take. The scene is
// rebuilt on a worker thread whenever it changes; the window shows the last completed build.
// The last few builds are kept, so going back to a scene (undo, redo) shows its build at once,
// and so are the characters of recent builds, so an edit builds only the characters it changes.
// Other long work on a build (segmenting the take, the plots' filter responses) runs on a
// worker too, through run(). No widgets here: panels edit the session through undo commands.

#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <QtConcurrent/QtConcurrentRun>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "build.h"
#include "trajex/ops/compose.h"
#include "trajex/scene/scene.h"
#include "trajex/segmentation/segmentation.h"

namespace trajex::gui {

class Session : public QObject {
  Q_OBJECT
 public:
  explicit Session(QObject* parent = nullptr);
  ~Session() override;

  const scene::Scene& scene() const { return scene_; }
  // Replaces the scene and starts rebuilding it (a build in progress is cancelled), or shows a
  // build of it remembered from before (undo, redo).
  void setScene(const scene::Scene& scene);
  // The frame on screen, for the next setScene: an edit of a long take is then shown first
  // (built() with a Build::preview: the characters to build solved around that frame, or,
  // when they were only moved, moved all over) while the whole build follows.
  void setPreviewFrame(int frame) { previewFrame_ = frame; }
  // The last build shown (completed, remembered, or a preview of the one running), or null.
  const Build* build() const { return build_.get(); }
  std::shared_ptr<const Build> sharedBuild() const { return build_; }
  // A build, or work run(), is in progress.
  bool busy() const;
  void cancel();
  // Blocks until the current build and all work run() are done (tests, exports).
  void waitForBuild();

  // A new document: what run() started for the last one is dropped when it finishes.
  void startDocument();
  // Runs `job` on a worker thread, then `done` with its result on this thread unless the
  // document changed meanwhile. `job` must not touch the session; give it what it needs (a
  // sharedBuild() keeps a build alive while it runs).
  template <typename Result>
  void run(std::function<Result()> job, std::function<void(Result)> done) {
    auto* watcher = new QFutureWatcher<Result>(this);
    const int document = document_;
    ++jobs_;
    connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, document, done] {
      --jobs_;
      watcher->deleteLater();
      if (document == document_) done(watcher->result());
    });
    auto future = QtConcurrent::run(std::move(job));
    std::erase_if(running_, [](const QFuture<void>& f) { return f.isFinished(); });
    running_.push_back(QFuture<void>(future));
    watcher->setFuture(future);
  }

  const std::vector<SegmentEntry>& segments() const { return segments_; }
  void setSegments(std::vector<SegmentEntry> segments);
  const segmentation::Cue& cue() const { return cue_; }
  void setCue(segmentation::Cue cue);

  QString scenePath() const { return scenePath_; }
  void setScenePath(const QString& path) { scenePath_ = path; }

 signals:
  void buildStarted();
  void buildProgress(double fraction);
  void built();
  void buildFailed(const QString& message);
  void buildCancelled();
  void segmentsChanged();

 private:
  void start();
  void remember(const std::shared_ptr<const Build>& build);
  void showPreview(std::shared_ptr<const Build> preview, int generation);
  void dropPreview();

  // Builds of recent scenes, the latest last: an undo or redo finds its scene here. A few, since
  // a build of a long take with a child holds tens of megabytes.
  static constexpr std::size_t kRememberedBuilds = 6;
  std::vector<std::pair<scene::Scene, std::shared_ptr<const Build>>> remembered_;
  scene::Scene building_;  // the scene the running build is of
  // Counts builds started and remembered builds shown: a build finishing with another
  // generation than it started with was superseded.
  int generation_ = 0, startedGeneration_ = 0;
  int announcing_ = 0;  // remembered builds whose built() is still to come
  int previewFrame_ = -1;
  // The last whole build shown and its scene: what a preview is made from.
  std::shared_ptr<const Build> lastFull_;
  scene::Scene lastFullScene_;
  // The characters of recent builds: an edit of one character builds that one only.
  std::shared_ptr<ops::CharacterCache> cache_ = std::make_shared<ops::CharacterCache>();

  scene::Scene scene_;
  std::shared_ptr<const Build> build_;
  std::vector<SegmentEntry> segments_;
  segmentation::Cue cue_;
  QString scenePath_;
  QFutureWatcher<std::shared_ptr<const Build>> watcher_;
  std::shared_ptr<std::atomic<bool>> cancel_;
  bool pending_ = false;  // a newer scene waits for the running build to stop
  int document_ = 0;
  int jobs_ = 0;                        // run() jobs whose `done` has not run yet
  std::vector<QFuture<void>> running_;  // waited for on destruction
};

}  // namespace trajex::gui
