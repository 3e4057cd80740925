#pragma once

// Work the UI thread does after an edit (remaking the 3D scene, a chart), one step per turn of
// the event loop, and each step's view drawn before the next step starts: the turns stay short
// enough that input and playback never wait long. Without this, the new 3D scene and every
// chart were made in one turn and drawn together in the next, 60-130 ms on CMU 86_01.

#include <QObject>
#include <QTimer>
#include <deque>
#include <functional>

namespace trajex::gui {

class VtkViewWidget;

class UiSteps : public QObject {
  Q_OBJECT
 public:
  explicit UiSteps(QObject* parent = nullptr);

  // Queues `step` unless one with the same `key` is queued already (a step reads the state
  // when it runs, so one is enough).
  void post(int key, std::function<void()> step);
  // Called by a step: the next step waits until `view` has painted (at most 40 ms: a hidden
  // view does not paint).
  void awaitPaint(VtkViewWidget& view);
  bool idle() const { return queue_.empty() && !running_ && !waiting_; }

 private:
  void schedule();
  void runNext();

  std::deque<std::pair<int, std::function<void()>>> queue_;
  bool scheduled_ = false;
  bool running_ = false;
  bool waiting_ = false;
  QTimer timeout_;
  QMetaObject::Connection painted_;
};

}  // namespace trajex::gui
