#include "plots.h"

#include <QDateTime>
#include <QEvent>
#include <QTimer>
#include <cmath>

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
      const auto [x, y0] = charts_[p]->toScreen(t, charts_[p]->yMin());
      const double y1 = charts_[p]->toScreen(t, charts_[p]->yMax()).second;
      return VtkBridge::Playhead{x, y0, y1};
    });
    connect(&views_[p]->vtk(), &VtkBridge::clicked, this, [this, p](double x, double y) {
      // Clicking a plot seeks the timeline to the time under the mouse.
      if (!charts_[p]) return;
      const auto [t, value] = charts_[p]->fromScreen(x, y);
      (void)value;
      const double dt = document_.frameTime();
      if (std::isfinite(t) && dt > 0) document_.setFrame(static_cast<int>(std::lround(t / dt)));
    });
  }
  connect(&document_.session(), &Session::built, this, [this] {
    invalidate(1u << Trajectory | 1u << Response | 1u << BoneLength | 1u << Segments);
  });
  connect(&document_, &Document::started, this, [this] {
    // What a worker filters for the last document is dropped.
    response_.reset();
    responseTake_.clear();
    responseRequested_ = false;
  });
  connect(&document_, &Document::selectedJointChanged, this,
          [this] { invalidate(1u << Trajectory | 1u << Response); });
  connect(&document_, &Document::responseSigmaChanged, this,
          [this] { invalidate(1u << Response); });
  connect(&document_.session(), &Session::segmentsChanged, this,
          [this] { invalidate(1u << Segments); });
  connect(&document_, &Document::labelsChanged, this, [this] { invalidate(1u << Segments); });
  connect(&document_, &Document::unitsChanged, this,
          [this] { invalidate(1u << Trajectory | 1u << Response); });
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
      if (watched == views_[p] && charts_[p] &&
          views_[p]->width() * views_[p]->devicePixelRatioF() > decimatedFor_[p] + 0.5)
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
  views_[plot]->setRenderer(chart->renderer());
  charts_[plot] = std::move(chart);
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
    decimatedFor_[plot] = static_cast<int>(std::lround(views_[plot]->width() * scale));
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
