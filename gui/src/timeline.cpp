#include "timeline.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDateTime>
#include <QGridLayout>
#include <QLabel>
#include <QProxyStyle>
#include <QSlider>
#include <QStyle>
#include <QToolButton>

#include "document.h"
#include "playback.h"
#include "timeline_strip.h"

namespace trajex::gui {

namespace {

// The platform's style, except that the left button sets a slider's value where it is pressed.
class JumpToClickStyle : public QProxyStyle {
 public:
  int styleHint(StyleHint hint, const QStyleOption* option = nullptr,
                const QWidget* widget = nullptr,
                QStyleHintReturn* returnData = nullptr) const override {
    if (hint == QStyle::SH_Slider_AbsoluteSetButtons) return Qt::LeftButton;
    return QProxyStyle::styleHint(hint, option, widget, returnData);
  }
};

constexpr double kSpeeds[] = {0.25, 0.5, 1, 2, 4};

}  // namespace

Timeline::Timeline(Document& document, Playback& playback, QWidget* parent)
    : QWidget(parent), document_(document), playback_(playback) {
  // One row of controls; under the slider, the strip of segments and the playback range.
  auto* grid = new QGridLayout(this);
  grid->setContentsMargins(4, 2, 4, 2);
  grid->setVerticalSpacing(1);
  int column = 0;
  auto add = [&](QWidget* w) { grid->addWidget(w, 0, column++); };
  auto button = [&](QStyle::StandardPixmap icon, const QString& tip) {
    auto* b = new QToolButton(this);
    b->setIcon(style()->standardIcon(icon));
    b->setToolTip(tip);
    add(b);
    return b;
  };
  connect(button(QStyle::SP_MediaSkipBackward, "To the start (Shift+Left)"), &QToolButton::clicked,
          this, [this] { document_.setFrame(playback_.rangeFirst()); });
  connect(button(QStyle::SP_MediaSeekBackward, "Step back (Left)"), &QToolButton::clicked, this,
          [this] { playback_.step(-1); });
  play_ = button(QStyle::SP_MediaPlay, "Play / pause (Space)");
  play_->setCheckable(true);
  connect(play_, &QToolButton::toggled, &playback_, &Playback::play);
  connect(button(QStyle::SP_MediaSeekForward, "Step forward (Right)"), &QToolButton::clicked, this,
          [this] { playback_.step(1); });
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setRange(0, 0);
  // A click on the groove jumps to the frame under the mouse (as in Blender's timeline) instead
  // of stepping a page towards it.
  auto* jumpStyle = new JumpToClickStyle;
  jumpStyle->setParent(slider_);
  slider_->setStyle(jumpStyle);
  grid->addWidget(slider_, 0, column);
  grid->setColumnStretch(column, 1);
  strip_ = new TimelineStrip(document_, playback_, *slider_, this);
  grid->addWidget(strip_, 1, column++);
  connect(slider_, &QSlider::valueChanged, this, [this](int f) {
    if (f != document_.frame()) document_.setFrame(f);
  });
  frameLabel_ = new QLabel("frame 0", this);
  frameLabel_->setMinimumWidth(150);
  add(frameLabel_);
  speed_ = new QComboBox(this);
  for (const char* s : {"0.25×", "0.5×", "1×", "2×", "4×"}) speed_->addItem(s);
  speed_->setCurrentIndex(2);
  connect(speed_, &QComboBox::currentIndexChanged, this,
          [this](int i) { playback_.setSpeed(kSpeeds[i]); });
  add(speed_);
  loop_ = new QCheckBox("Loop", this);
  loop_->setChecked(playback_.loop());
  connect(loop_, &QCheckBox::toggled, &playback_, &Playback::setLoop);
  add(loop_);

  connect(&playback_, &Playback::playingChanged, this, [this](bool on) {
    play_->blockSignals(true);
    play_->setChecked(on);
    play_->setIcon(style()->standardIcon(on ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
    play_->blockSignals(false);
  });
  connect(&playback_, &Playback::speedChanged, this, [this](double speed) {
    for (int i = 0; i < 5; ++i)
      if (std::abs(kSpeeds[i] - speed) < 1e-9) speed_->setCurrentIndex(i);
  });
  connect(&playback_, &Playback::loopChanged, loop_, &QCheckBox::setChecked);
  connect(&document_, &Document::frameChanged, this, [this](int frame) {
    // While playing, ten times a second: the 3D view shows every frame it can.
    const qint64 now = QDateTime::currentMSecsSinceEpoch();
    if (playback_.playing() && now - lastUpdate_ < 100) return;
    lastUpdate_ = now;
    showFrame(frame);
  });
  connect(&document_.session(), &Session::built, this, [this] {
    slider_->blockSignals(true);
    slider_->setRange(0, std::max(0, document_.frameCount() - 1));
    slider_->blockSignals(false);
    showFrame(document_.frame());
  });
}

void Timeline::showFrame(int frame) {
  slider_->blockSignals(true);
  slider_->setValue(frame);
  slider_->blockSignals(false);
  frameLabel_->setText(QString("frame %1 / %2  %3 s")
                           .arg(frame)
                           .arg(std::max(0, document_.frameCount() - 1))
                           .arg(frame * document_.frameTime(), 0, 'f', 3));
}

}  // namespace trajex::gui
