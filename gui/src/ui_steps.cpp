#include "ui_steps.h"

#include "vtk_view_widget.h"

namespace trajex::gui {

UiSteps::UiSteps(QObject* parent) : QObject(parent) {
  timeout_.setSingleShot(true);
  timeout_.setInterval(40);
  connect(&timeout_, &QTimer::timeout, this, [this] {
    disconnect(painted_);
    waiting_ = false;
    schedule();
  });
}

void UiSteps::post(int key, std::function<void()> step) {
  for (const auto& queued : queue_)
    if (queued.first == key) return;
  queue_.emplace_back(key, std::move(step));
  schedule();
}

void UiSteps::awaitPaint(VtkViewWidget& view) {
  waiting_ = true;
  painted_ = connect(&view.vtk(), &VtkBridge::painted, this, [this] {
    disconnect(painted_);
    timeout_.stop();
    waiting_ = false;
    schedule();
  });
  timeout_.start();
}

void UiSteps::schedule() {
  if (scheduled_ || waiting_ || running_ || queue_.empty()) return;
  scheduled_ = true;
  // A timer, not a posted event: the paints posted before it run in a dispatch of their own.
  QTimer::singleShot(0, this, &UiSteps::runNext);
}

void UiSteps::runNext() {
  scheduled_ = false;
  if (queue_.empty() || waiting_) return;
  auto step = std::move(queue_.front().second);
  queue_.pop_front();
  running_ = true;
  step();
  running_ = false;
  schedule();
}

}  // namespace trajex::gui
