#pragma once

// The play clock: while playing, the document's frame follows real time at a speed (0.25× to
// 4×), looping or stopping at the end. No widgets; the timeline shows and drives it.

#include <QObject>
#include <QTimer>

namespace trajex::gui {

class Document;

class Playback : public QObject {
  Q_OBJECT
 public:
  explicit Playback(Document& document, QObject* parent = nullptr);

  bool playing() const { return timer_.isActive(); }
  void play(bool on);
  void step(int frames);  // pauses first
  double speed() const { return speed_; }
  void setSpeed(double speed);
  bool loop() const { return loop_; }
  void setLoop(bool on);

 signals:
  void playingChanged(bool playing);
  void speedChanged(double speed);
  void loopChanged(bool on);

 private:
  void tick();

  Document& document_;
  QTimer timer_;
  double playTime_ = 0;  // seconds into the take while playing
  qint64 lastTick_ = 0;
  double speed_ = 1;
  bool loop_ = true;
  bool ticking_ = false;  // the frame change is the clock's own
};

}  // namespace trajex::gui
