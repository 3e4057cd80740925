#pragma once

// The strip under the timeline's slider: the segments as bands with their labels, a label
// file's cuts as green ticks, the playback range (frames outside it shaded) and the current
// frame, over the same frames as the slider above it. A click or drag anywhere on it jumps
// there, as on Blender's timeline.

#include <QWidget>

class QSlider;

namespace trajex::gui {

class Document;
class Playback;

class TimelineStrip : public QWidget {
  Q_OBJECT
 public:
  // `alignedWith`: the slider above, whose handle's centre the frames line up with.
  TimelineStrip(Document& document, Playback& playback, const QSlider& alignedWith,
                QWidget* parent = nullptr);

  // Where frame `frame` is drawn, in the strip's pixels, and the frame under pixel `x`.
  double xOf(double frame) const;
  int frameAt(double x) const;

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;

 private:
  double margin() const;

  Document& document_;
  Playback& playback_;
  const QSlider& slider_;
  qint64 lastUpdate_ = 0;
};

}  // namespace trajex::gui
