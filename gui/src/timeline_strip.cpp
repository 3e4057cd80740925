#include "timeline_strip.h"

#include <QDateTime>
#include <QMouseEvent>
#include <QPainter>
#include <QSlider>
#include <QStyle>
#include <algorithm>
#include <cmath>

#include "document.h"
#include "playback.h"
#include "trajex/vis/palette.h"

namespace trajex::gui {

namespace {
QColor qColor(const vis::Rgb& c, int alpha = 255) {
  return QColor::fromRgbF(static_cast<float>(c[0]), static_cast<float>(c[1]),
                          static_cast<float>(c[2]), static_cast<float>(alpha / 255.0));
}
// The segment plot's alternating band shades (vis/src/plots.cpp).
const QColor kShades[] = {QColor::fromRgbF(0.55f, 0.75f, 0.95f),
                          QColor::fromRgbF(0.95f, 0.80f, 0.45f)};
}  // namespace

TimelineStrip::TimelineStrip(Document& document, Playback& playback, const QSlider& alignedWith,
                             QWidget* parent)
    : QWidget(parent), document_(document), playback_(playback), slider_(alignedWith) {
  setMinimumHeight(fontMetrics().height() + 6);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  setToolTip(
      "Segments and a label file's cuts (green). Click or drag to jump; I / O set the playback "
      "range, Alt+I clears it.");
  auto refresh = [this] { update(); };
  connect(&document_.session(), &Session::segmentsChanged, this, refresh);
  connect(&document_.session(), &Session::built, this, refresh);
  connect(&document_, &Document::labelsChanged, this, refresh);
  connect(&playback_, &Playback::rangeChanged, this, refresh);
  connect(&document_, &Document::frameChanged, this, [this] {
    // While playing, ten times a second, as the slider.
    const qint64 now = QDateTime::currentMSecsSinceEpoch();
    if (playback_.playing() && now - lastUpdate_ < 100) return;
    lastUpdate_ = now;
    update();
  });
}

double TimelineStrip::margin() const {
  // Half the slider's handle: its centre is at the slider's ends for the first and last frame.
  return 0.5 * slider_.style()->pixelMetric(QStyle::PM_SliderLength, nullptr, &slider_);
}

double TimelineStrip::xOf(double frame) const {
  const int last = std::max(1, document_.frameCount() - 1);
  return margin() + (width() - 2 * margin()) * frame / static_cast<double>(last);
}

int TimelineStrip::frameAt(double x) const {
  const int last = std::max(0, document_.frameCount() - 1);
  const double span = std::max(1.0, width() - 2 * margin());
  return std::clamp(static_cast<int>(std::lround((x - margin()) / span * last)), 0, last);
}

void TimelineStrip::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), palette().base());
  if (document_.frameCount() == 0) return;
  // Segments: bands with their labels cut short to fit.
  const auto& segments = document_.session().segments();
  for (std::size_t i = 0; i < segments.size(); ++i) {
    // A frame covers half a frame either side of where the slider puts it.
    const double a = xOf(segments[i].first - 0.5), b = xOf(segments[i].last + 0.5);
    const QRectF band(a, 0, std::max(1.0, b - a), height());
    painter.fillRect(band, kShades[i % 2]);
    const QString label = fontMetrics().elidedText(QString::fromStdString(segments[i].label),
                                                   Qt::ElideRight, static_cast<int>(b - a) - 4);
    painter.setPen(palette().text().color());
    painter.drawText(band, Qt::AlignCenter, label);
  }
  // A label file's cuts.
  painter.setPen(QPen(qColor(vis::kLabelCut), 2));
  for (const int cut : document_.labelCuts()) {
    const double x = xOf(cut + 0.5);
    painter.drawLine(QPointF(x, 0), QPointF(x, height()));
  }
  // Outside the playback range, shaded.
  if (playback_.hasRange()) {
    const QColor shade(0, 0, 0, 70);
    painter.fillRect(QRectF(0, 0, xOf(playback_.rangeFirst() - 0.5), height()), shade);
    const double end = xOf(playback_.rangeLast() + 0.5);
    painter.fillRect(QRectF(end, 0, width() - end, height()), shade);
  }
  // The current frame.
  painter.setPen(QPen(palette().text().color(), 2));
  const double x = xOf(document_.frame());
  painter.drawLine(QPointF(x, 0), QPointF(x, height()));
}

void TimelineStrip::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) document_.setFrame(frameAt(event->position().x()));
}

void TimelineStrip::mouseMoveEvent(QMouseEvent* event) {
  if (event->buttons() & Qt::LeftButton) document_.setFrame(frameAt(event->position().x()));
}

}  // namespace trajex::gui
