#include "playback.h"

#include <QDateTime>

#include "document.h"

namespace trajex::gui {

Playback::Playback(Document& document, QObject* parent) : QObject(parent), document_(document) {
  timer_.setTimerType(Qt::PreciseTimer);
  timer_.setInterval(0);  // as fast as frames can be shown; the clock decides the frame
  connect(&timer_, &QTimer::timeout, this, &Playback::tick);
  // A seek from anywhere else moves the clock there.
  connect(&document_, &Document::frameChanged, this, [this](int frame) {
    if (!ticking_) playTime_ = frame * document_.frameTime();
  });
  connect(&document_, &Document::started, this, &Playback::clearRange);
}

int Playback::rangeFirst() const {
  // Inside the take as it is now (a scene can get shorter under a range).
  return hasRange() ? std::min(rangeFirst_, std::max(0, document_.frameCount() - 1)) : 0;
}

int Playback::rangeLast() const {
  const int end = std::max(0, document_.frameCount() - 1);
  return hasRange() ? std::min(rangeLast_, end) : end;
}

void Playback::setRange(int first, int last) {
  const int end = std::max(0, document_.frameCount() - 1);
  first = std::clamp(first, 0, end);
  last = std::clamp(last, first, end);
  if (first == 0 && last == end) return clearRange();
  if (first == rangeFirst_ && last == rangeLast_) return;
  rangeFirst_ = first;
  rangeLast_ = last;
  emit rangeChanged();
}

void Playback::clearRange() {
  if (!hasRange()) return;
  rangeFirst_ = rangeLast_ = -1;
  emit rangeChanged();
}

void Playback::play(bool on) {
  if (on == timer_.isActive()) return;
  if (on) {
    if (document_.frame() < rangeFirst() || document_.frame() >= rangeLast())
      document_.setFrame(rangeFirst());
    playTime_ = document_.frame() * document_.frameTime();
    lastTick_ = QDateTime::currentMSecsSinceEpoch();
    timer_.start();
    emit playingChanged(true);
  } else {
    timer_.stop();
    emit playingChanged(false);
    document_.setFrame(document_.frame());  // every view shows the frame playback stopped at
  }
}

void Playback::step(int frames) {
  play(false);
  document_.setFrame(document_.frame() + frames);
}

void Playback::setSpeed(double speed) {
  if (speed == speed_) return;
  speed_ = speed;
  emit speedChanged(speed);
}

void Playback::setLoop(bool on) {
  if (on == loop_) return;
  loop_ = on;
  emit loopChanged(on);
}

void Playback::tick() {
  const qint64 now = QDateTime::currentMSecsSinceEpoch();
  playTime_ += speed_ * static_cast<double>(now - lastTick_) / 1000.0;
  lastTick_ = now;
  if (document_.frameCount() == 0) return;
  int f = static_cast<int>(playTime_ / document_.frameTime());
  if (f > rangeLast()) {
    if (loop_) {
      f = rangeFirst();
      playTime_ = f * document_.frameTime();
    } else {
      play(false);
      f = rangeLast();
    }
  }
  if (f != document_.frame()) {
    ticking_ = true;
    document_.setFrame(f);
    ticking_ = false;
  }
}

}  // namespace trajex::gui
