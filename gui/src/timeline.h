#pragma once

// The timeline under everything, like a video editor's transport: to the start, step back,
// play/pause, step forward, a slider over the take with the strip of segments, label cuts and
// the playback range under it (timeline_strip.h), the frame and time, speed and loop. It
// drives the play clock and the document's frame and follows them (ten times a second while
// playing).

#include <QWidget>

class QCheckBox;
class QComboBox;
class QLabel;
class QSlider;
class QToolButton;

namespace trajex::gui {

class Document;
class Playback;
class TimelineStrip;

class Timeline : public QWidget {
  Q_OBJECT
 public:
  Timeline(Document& document, Playback& playback, QWidget* parent = nullptr);

 private:
  void showFrame(int frame);

  Document& document_;
  Playback& playback_;
  QToolButton* play_;
  QSlider* slider_;
  TimelineStrip* strip_;
  QLabel* frameLabel_;
  QComboBox* speed_;
  QCheckBox* loop_;
  qint64 lastUpdate_ = 0;
};

}  // namespace trajex::gui
