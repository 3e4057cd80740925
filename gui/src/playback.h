#pragma once

// The play clock: while playing, the document's frame follows real time at a speed (0.25× to
// 4×) over the playback range (the whole take unless one is set, as Blender's preview range),
// looping or stopping at its end. No widgets; the timeline shows and drives it.

#include <QObject>
#include <QTimer>
#include <algorithm>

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
  // Frames [first, last] played; a new document plays all of its take again.
  void setRange(int first, int last);
  void setRangeStart(int first) { setRange(first, std::max(first, rangeLast())); }
  void setRangeEnd(int last) { setRange(std::min(rangeFirst(), last), last); }
  void clearRange();
  bool hasRange() const { return rangeFirst_ >= 0; }
  int rangeFirst() const;
  int rangeLast() const;

 signals:
  void playingChanged(bool playing);
  void speedChanged(double speed);
  void loopChanged(bool on);
  void rangeChanged();

 private:
  void tick();

  Document& document_;
  QTimer timer_;
  double playTime_ = 0;  // seconds into the take while playing
  qint64 lastTick_ = 0;
  double speed_ = 1;
  bool loop_ = true;
  bool ticking_ = false;                  // the frame change is the clock's own
  int rangeFirst_ = -1, rangeLast_ = -1;  // -1: the whole take
};

}  // namespace trajex::gui
