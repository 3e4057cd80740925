#include "plots.h"

#include <vtkRenderer.h>

#include <QDateTime>
#include <QEvent>
#include <QMenu>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <tuple>

#include "document.h"
#include "playback.h"
#include "trajex/vis/chart_view.h"
#include "trajex/vis/plots.h"
#include "ui_steps.h"

namespace trajex::gui {

Plots::Plots(Document& document, Playback& playback, VtkSurface surface, QWidget* parent)
    : QObject(parent), document_(document), playback_(playback) {
  for (int p = 0; p < Count; ++p) {
    views_[p] = new VtkViewWidget(false, surface, parent);
    views_[p]->setMinimumHeight(180);
    views_[p]->installEventFilter(this);
    views_[p]->vtk().setPlayhead([this, p]() -> std::optional<VtkBridge::Playhead> {
      if (!charts_[p] || document_.frameCount() == 0) return std::nullopt;
      const double t = document_.frame() * document_.frameTime();
      const vis::ChartView::Range shown = charts_[p]->visibleRange();
      if (t < shown.x0 || t > shown.x1) return std::nullopt;
      const auto [x, y0] = charts_[p]->toScreen(t, shown.y0);
      const double y1 = charts_[p]->toScreen(t, shown.y1).second;
      return VtkBridge::Playhead{x, y0, y1};
    });
    // Clicking or dragging a plot seeks the timeline to the time under the mouse.
    auto seek = [this, p](double x, double y) {
      if (!charts_[p]) return;
      const double t = charts_[p]->fromScreen(x, y).first;
      const double dt = document_.frameTime();
      if (std::isfinite(t) && dt > 0) document_.setFrame(static_cast<int>(std::lround(t / dt)));
    };
    VtkBridge& vtk = views_[p]->vtk();
    connect(&vtk, &VtkBridge::painted, this, [this, p] {
      if (!warmedUp_[p]) document_.steps().post(UiStepPlotWarmUp + p, [this, p] { warmUp(p); });
    });
    connect(&vtk, &VtkBridge::clicked, this, seek);
    connect(&vtk, &VtkBridge::scrubbed, this, seek);
    connect(&vtk, &VtkBridge::wheeled, this,
            [this, p](double x, double y, double steps, Qt::KeyboardModifiers keys) {
              // The wheel zooms time about the mouse, Ctrl+wheel the values, Shift+wheel pans
              // time (a tenth of the view per step).
              if (!charts_[p]) return;
              if (keys & Qt::ShiftModifier) {
                const vis::ChartView::Range r = charts_[p]->visibleRange();
                pan(p, -0.1 * steps * (r.x1 - r.x0), 0);
              } else {
                zoom(p, x, y, std::pow(0.8, steps), keys & Qt::ControlModifier);
              }
            });
    connect(&vtk, &VtkBridge::panned, this, [this, p](double dx, double dy) {
      if (!charts_[p]) return;
      const auto [x0, y0] = charts_[p]->fromScreen(0, 0);
      const auto [x1, y1] = charts_[p]->fromScreen(dx, dy);
      pan(p, x0 - x1, y0 - y1);
    });
    connect(&vtk, &VtkBridge::doubleClicked, this, [this, p] { resetView(p); });
    connect(&vtk, &VtkBridge::menuRequested, this, [this, p](QPoint at) { showMenu(p, at); });
  }
  connect(&document_.session(), &Session::built, this, [this] {
    // A preview changes the 3D view only; the plots wait for the whole take.
    if (document_.build() && document_.build()->preview) return;
    invalidate(1u << Trajectory | 1u << Response | 1u << BoneLength | 1u << Segments);
  });
  connect(&document_, &Document::started, this, [this] {
    // What a worker filters for the last document is dropped, and so are the zooms and hidden
    // channels of its plots.
    response_.reset();
    responseTake_.clear();
    responseRequested_ = false;
    for (int p = 0; p < Count; ++p) {
      times_[p].reset();
      values_[p].reset();
      hidden_[p].clear();
    }
  });
  connect(&document_, &Document::selectedJointChanged, this, [this] {
    values_[Trajectory].reset();
    values_[Response].reset();
    invalidate(1u << Trajectory | 1u << Response);
  });
  connect(&document_, &Document::responseSigmaChanged, this, [this] {
    values_[Response].reset();
    invalidate(1u << Response);
  });
  connect(&document_.session(), &Session::segmentsChanged, this,
          [this] { invalidate(1u << Segments); });
  connect(&document_, &Document::labelsChanged, this, [this] { invalidate(1u << Segments); });
  connect(&document_, &Document::unitsChanged, this, [this] {
    values_[Trajectory].reset();
    values_[Response].reset();
    invalidate(1u << Trajectory | 1u << Response);
  });
  connect(&document_, &Document::frameChanged, this, [this] {
    // Moving a playhead shows the chart's last frame again with the line over it (no render of
    // the chart), but even that is a pass over the plot's pixels with a software rasterizer:
    // 30 times a second while playing. Hidden plot docks do not paint at all.
    const qint64 now = QDateTime::currentMSecsSinceEpoch();
    if (playback_.playing() && now - lastPlayheadUpdate_ < 33) return;
    lastPlayheadUpdate_ = now;
    for (int p = 0; p < Count; ++p)
      if (charts_[p] && views_[p]->isVisible()) views_[p]->vtk().requestPlayhead();
  });
}

Plots::~Plots() = default;

bool Plots::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() == QEvent::Resize)
    for (int p = 0; p < Count; ++p)
      if (watched == views_[p] && charts_[p] && pixelsFor(p) > decimatedFor_[p] + 0.5)
        invalidate(1u << p);
  return QObject::eventFilter(watched, event);
}

void Plots::invalidate(unsigned plots) {
  dirty_ |= plots;
  if (plots & (1u << Response)) requestResponse();
  const unsigned ready = dirty_ & ~(responseRequested_ ? 1u << Response : 0u);
  if (ready) document_.steps().post(UiStepPlots, [this] { rebuildNext(); });
}

void Plots::rebuildNext() {
  // One chart per step, in the order a user looks at them; the response once it is filtered.
  for (int p : {Trajectory, BoneLength, Segments, Response}) {
    if (!(dirty_ & (1u << p))) continue;
    if (p == Response && responseRequested_) continue;
    dirty_ &= ~(1u << p);
    rebuild(p);
    document_.steps().awaitPaint(*views_[p]);
    break;
  }
  invalidate(0);  // the rest in the next steps
}

void Plots::warmUp(int plot) {
  // A chart's first paint with lines, bands and text compiles the GL programs they are drawn
  // with (Mesa's software rasterizer): on CMU 86_01 the first trajectory chart of an opened take
  // took 50 ms to paint, later ones 20-40 ms. They are compiled here, in a paint of the empty
  // view before any take is opened, and erased in the same paint.
  if (warmedUp_[plot]) return;
  warmedUp_[plot] = true;
  // Not while a take is on its way (one opened at launch): its own first chart compiles them,
  // and drawing another first would only hold its build up.
  if (document_.session().busy() || document_.build()) return;
  auto chart = std::make_unique<vis::ChartView>(views_[plot]->devicePixelRatioF());
  const std::vector<double> x = {0, 1, 2}, y = {0, 1, 0};
  chart->addLine("solid", x, y, {0.2, 0.4, 0.8}, 2.5);
  chart->addLine("dashed", x, y, {0.8, 0.4, 0.2}, 1.5, true);
  chart->addBand(0.5, 1, {0.9, 0.9, 0.5}, "band");
  chart->addVerticalLine(1.5, {0, 0, 0});
  chart->setTitle("trajex");
  chart->setAxisTitles("time (s)", "position (cm)");
  chart->finish();
  views_[plot]->vtk().warmUp(chart->renderer(), true);
  warmCharts_[plot] = std::move(chart);
  document_.steps().awaitPaint(*views_[plot]);
}

void Plots::requestResponse() {
  auto build = document_.session().sharedBuild();
  if (!build || document_.scene().characters.empty()) return;
  const auto& first = document_.scene().characters[0];
  const std::string take = first.file + "\n" + first.skeleton + "\n" + std::to_string(first.fps);
  const double sigma = document_.responseSigmaS();
  if (take == responseTake_ && sigma == responseSigma_ && (response_ || responseRequested_)) return;
  responseRequested_ = true;
  response_.reset();
  responseTake_ = take;
  responseSigma_ = sigma;
  document_.session().run<std::shared_ptr<const core::Trajectories>>(
      [build, sigma] {
        return std::make_shared<const core::Trajectories>(
            core::logResponse(build->primaryPositions, {sigma, core::SigmaUnit::Seconds},
                              build->primary.motion.fps()));
      },
      [this, take, sigma](std::shared_ptr<const core::Trajectories> response) {
        if (take != responseTake_ || sigma != responseSigma_) return;  // a newer one is coming
        response_ = std::move(response);
        responseRequested_ = false;
        invalidate(1u << Response);
      });
}

void Plots::install(int plot, std::unique_ptr<vis::ChartView> chart) {
  // A remade chart keeps the user's zoom and hidden channels.
  for (const std::string& name : hidden_[plot]) chart->setSeriesVisible(name, false);
  if (times_[plot] || values_[plot]) {
    vis::ChartView::Range r = chart->visibleRange();
    if (times_[plot]) std::tie(r.x0, r.x1) = *times_[plot];
    if (values_[plot]) std::tie(r.y0, r.y1) = *values_[plot];
    chart->setVisibleRange(r);
  }
  views_[plot]->setRenderer(chart->renderer());
  charts_[plot] = std::move(chart);
  // A chart of a take compiles what the warm-up would have (a take opened at launch).
  warmedUp_[plot] = true;
  warmCharts_[plot].reset();
}

void Plots::showRange(int plot, vis::ChartView::Range range) {
  // Time within the data, at least ten frames wide; values at least a millionth of the data's.
  vis::ChartView& chart = *charts_[plot];
  const double dataX = chart.xMax() - chart.xMin(), dataY = chart.yMax() - chart.yMin();
  const double minX = std::min(dataX, 10 * document_.frameTime()), minY = 1e-6 * dataY;
  auto fit = [](double& a, double& b, double lo, double hi, double least) {
    double span = std::clamp(b - a, least, hi - lo);
    const double middle = 0.5 * (a + b);
    a = std::clamp(middle - 0.5 * span, lo, hi - span);
    b = a + span;
  };
  fit(range.x0, range.x1, chart.xMin(), chart.xMax(), minX);
  fit(range.y0, range.y1, chart.yMin() - 10 * dataY, chart.yMax() + 10 * dataY, minY);
  const vis::ChartView::Range before = chart.visibleRange();
  chart.setVisibleRange(range);
  if (range.x0 != before.x0 || range.x1 != before.x1) times_[plot] = {range.x0, range.x1};
  if (range.y0 != before.y0 || range.y1 != before.y1) values_[plot] = {range.y0, range.y1};
  views_[plot]->vtk().requestRender();
  // Zoomed in further than the lines were thinned for: remade with more of their samples.
  if (pixelsFor(plot) > decimatedFor_[plot] + 0.5) invalidate(1u << plot);
}

double Plots::pixelsFor(int plot) const {
  const double pixels = views_[plot]->width() * views_[plot]->devicePixelRatioF();
  const double take = document_.frameCount() * document_.frameTime();
  if (!times_[plot] || !(take > 0)) return pixels;
  const double shown = times_[plot]->second - times_[plot]->first;
  return pixels * std::clamp(take / std::max(shown, 1e-9), 1.0, 1e4);
}

void Plots::zoom(int plot, double x, double y, double factor, bool values) {
  if (!charts_[plot]) return;
  const auto [tx, ty] = charts_[plot]->fromScreen(x, y);
  if (!std::isfinite(tx) || !std::isfinite(ty)) return;
  vis::ChartView::Range r = charts_[plot]->visibleRange();
  // The point under the mouse stays under it.
  if (values) {
    r.y0 = ty + (r.y0 - ty) * factor;
    r.y1 = ty + (r.y1 - ty) * factor;
  } else {
    r.x0 = tx + (r.x0 - tx) * factor;
    r.x1 = tx + (r.x1 - tx) * factor;
  }
  showRange(plot, r);
}

void Plots::pan(int plot, double dx, double dy) {
  if (!charts_[plot]) return;
  vis::ChartView::Range r = charts_[plot]->visibleRange();
  r.x0 += dx;
  r.x1 += dx;
  r.y0 += dy;
  r.y1 += dy;
  showRange(plot, r);
}

void Plots::resetView(int plot) {
  times_[plot].reset();
  values_[plot].reset();
  if (!charts_[plot]) return;
  charts_[plot]->resetVisibleRange();
  views_[plot]->vtk().requestRender();
}

void Plots::setChannelVisible(int plot, const std::string& name, bool shown) {
  if (shown)
    hidden_[plot].erase(name);
  else
    hidden_[plot].insert(name);
  if (!charts_[plot]) return;
  charts_[plot]->setSeriesVisible(name, shown);
  views_[plot]->vtk().requestRender();
}

QMenu* Plots::menu(int plot) {
  // Built when asked for: the channels are the chart's lines now.
  auto* m = new QMenu(views_[plot]);
  m->setAttribute(Qt::WA_DeleteOnClose);
  m->addAction("Reset the view (double-click)", this, [this, plot] { resetView(plot); });
  if (charts_[plot] && charts_[plot]->seriesNames().size() > 1) {
    m->addSection("Channels");
    m->addAction("Show all", this, [this, plot] {
      for (const std::string& name : std::set<std::string>(hidden_[plot]))
        setChannelVisible(plot, name, true);
    });
    for (const std::string& name : charts_[plot]->seriesNames()) {
      QAction* a = m->addAction(QString::fromStdString(name));
      a->setCheckable(true);
      a->setChecked(!hidden_[plot].count(name));
      connect(a, &QAction::toggled, this,
              [this, plot, name](bool on) { setChannelVisible(plot, name, on); });
    }
  }
  return m;
}

void Plots::showMenu(int plot, QPoint at) {
  menu(plot)->popup(at);
}

void Plots::rebuild(int plot) {
  const Build* b = document_.build();
  if (!b) return;
  const double scale = views_[plot]->devicePixelRatioF();
  vis::PlotContext context;
  context.frameTime = b->primary.motion.frameTime();
  try {
    auto chart = std::make_unique<vis::ChartView>(scale);
    // No more points than the plot has pixels for (remade when it grows: eventFilter).
    decimatedFor_[plot] = static_cast<int>(std::lround(pixelsFor(plot)));
    chart->setLineDecimation(decimatedFor_[plot]);
    if (plot == Segments) {
      const auto& cue = document_.session().cue();
      if (!cue.values.empty()) {
        context.title = "Segmentation cue and segments";
        plotSegments(*chart, context, cue, edits::asSegments(document_.session().segments()),
                     document_.labelCuts());
      } else {
        chart->setTitle("Segmentation cue (run a segmentation)");
        chart->finish();
      }
      install(plot, std::move(chart));
      return;
    }
    for (int j = 0; j < b->primary.skeleton.jointCount(); ++j)
      context.jointNames.push_back(b->primary.skeleton.name(j));
    const DisplayUnits& units = document_.units();
    context.unit = units.lengthName();
    context.lengthScale = units.lengthScale(b->primary.skeleton.lengthUnit().metresPerUnit);
    if (const auto& e = document_.scene().characters[0].exaggerate; e && e->movesEndPoints())
      context.modifiedLabel = "end points moved";
    const auto joint = b->primary.skeleton.find(document_.selectedJoint().toStdString());
    const std::vector<int> joints = joint ? std::vector<int>{*joint} : std::vector<int>{0};
    if (plot == Trajectory) {
      plotTrajectories(*chart, context, b->primaryPositions, b->filterTargets, joints);
    } else if (plot == Response) {
      if (!response_) return;
      context.title = QString("LoG response, σ %1 %2")
                          .arg(units.sigmaShown(responseSigma_, context.frameTime), 0, 'g', 4)
                          .arg(units.sigmaName())
                          .toStdString();
      plotResponses(*chart, context, *response_, joints);
    } else {
      context.title = b->bonesBeforeIk ? "Bone-length change: filtered (solid), after IK (dashed)"
                                       : "Bone-length change (exaggerate to see it)";
      if (b->bonesBeforeIk)
        plotBoneLengths(*chart, context, *b->bonesBeforeIk, b->bonesAfterIk, {});
      else
        chart->finish();
    }
    install(plot, std::move(chart));
  } catch (const std::exception& e) {
    emit document_.failed("Cannot plot", QString::fromStdString(e.what()));
  }
}

}  // namespace trajex::gui
