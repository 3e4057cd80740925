#include "trajex/vis/chart_view.h"

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContext2D.h>
#include <vtkContextActor.h>
#include <vtkContextItem.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotArea.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkWeakPointer.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "trajex/core/error.h"

namespace trajex::vis {

Rgb seriesColor(int index) {
  static constexpr Rgb colors[] = {{0.00, 0.45, 0.70}, {0.84, 0.37, 0.00}, {0.00, 0.62, 0.45},
                                   {0.80, 0.47, 0.65}, {0.90, 0.62, 0.00}, {0.34, 0.71, 0.91},
                                   {0.35, 0.35, 0.35}, {0.55, 0.25, 0.10}, {0.10, 0.30, 0.55}};
  constexpr int n = static_cast<int>(sizeof(colors) / sizeof(colors[0]));
  return colors[((index % n) + n) % n];
}

namespace {

unsigned char byte(double c) {
  return static_cast<unsigned char>(std::lround(255 * c));
}

vtkSmartPointer<vtkTable> table(std::span<const double> x, std::span<const double> y) {
  auto t = vtkSmartPointer<vtkTable>::New();
  vtkNew<vtkDoubleArray> xs, ys;
  xs->SetName("x");
  ys->SetName("y");
  xs->SetNumberOfValues(static_cast<vtkIdType>(x.size()));
  ys->SetNumberOfValues(static_cast<vtkIdType>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    xs->SetValue(static_cast<vtkIdType>(i), x[i]);
    ys->SetValue(static_cast<vtkIdType>(i), y[i]);
  }
  t->AddColumn(xs);
  t->AddColumn(ys);
  return t;
}

// Indices of the samples min/max decimation keeps: first and last, and the lowest and highest
// of each of `buckets` runs of samples, in index order.
std::vector<std::size_t> keptSamples(std::span<const double> y, std::size_t buckets) {
  std::vector<std::size_t> kept{0};
  const std::size_t n = y.size();
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t i0 = std::max<std::size_t>(1, b * n / buckets);
    const std::size_t i1 = std::min(n - 1, (b + 1) * n / buckets);
    if (i0 >= i1) continue;
    std::size_t lo = i0, hi = i0;
    for (std::size_t i = i0; i < i1; ++i) {
      if (y[i] < y[lo]) lo = i;
      if (y[i] > y[hi]) hi = i;
    }
    kept.push_back(std::min(lo, hi));
    if (hi != lo) kept.push_back(std::max(lo, hi));
  }
  if (n > 1) kept.push_back(n - 1);
  return kept;
}

struct Band {
  double x0, x1;
  Rgb color;
  std::string label;
};

// Where the plot area lies on screen and which data range it shows (after a render).
struct PlotFrame {
  double sx0, sx1, sy0, sy1;  // screen
  double x0, x1, y0, y1;      // data
};
PlotFrame plotFrame(vtkChartXY* chart) {
  vtkAxis* bottom = chart->GetAxis(vtkAxis::BOTTOM);
  vtkAxis* left = chart->GetAxis(vtkAxis::LEFT);
  return {bottom->GetPoint1()[0], bottom->GetPoint2()[0], left->GetPoint1()[1],
          left->GetPoint2()[1],   bottom->GetMinimum(),   bottom->GetMaximum(),
          left->GetMinimum(),     left->GetMaximum()};
}

// The bands' labels, painted in the chart's scene after the chart, in the same render: each
// sits at the top of its band's visible part whatever the chart's size or the axes' range,
// cut short with "…" when wider than that part, or left out when not even that fits.
class BandLabels : public vtkContextItem {
 public:
  static BandLabels* New();
  vtkTypeMacro(BandLabels, vtkContextItem)

      // Both kept by the item: the renderer (and the scene with this item) may outlive the
      // ChartView, a Qt view still holding it.
      vtkWeakPointer<vtkChartXY> chart;
  std::vector<Band> bands;
  double scale = 1;
  vtkNew<vtkTextProperty> text;

  bool Paint(vtkContext2D* painter) override {
    if (!chart || bands.empty()) return true;
    const PlotFrame f = plotFrame(chart);
    if (!(f.sx1 > f.sx0) || !(f.x1 > f.x0)) return true;
    painter->ApplyTextProp(text);
    auto screenX = [&](double x) { return f.sx0 + (x - f.x0) / (f.x1 - f.x0) * (f.sx1 - f.sx0); };
    const double gap = 4 * scale;
    for (const Band& b : bands) {
      const double a = screenX(std::max(b.x0, f.x0)), c = screenX(std::min(b.x1, f.x1));
      const double room = c - a - gap;
      if (room <= 0) continue;
      std::string label = b.label;
      if (width(painter, label) > room) {
        // Characters off the end (whole UTF-8 sequences) until it fits with the ellipsis.
        while (!label.empty() && width(painter, label + "…") > room) {
          // One character off the end: its continuation bytes, then its first.
          while (!label.empty()) {
            const auto byte = static_cast<unsigned char>(label.back());
            label.pop_back();
            if ((byte & 0xC0) != 0x80) break;
          }
        }
        if (label.empty()) continue;
        label += "…";
      }
      painter->DrawString(static_cast<float>(0.5 * (a + c)), static_cast<float>(f.sy1 - gap),
                          label);
    }
    return true;
  }

 private:
  static double width(vtkContext2D* painter, const std::string& s) {
    float bounds[4] = {0, 0, 0, 0};
    painter->ComputeStringBounds(s, bounds);
    return bounds[2];
  }
};
vtkStandardNewMacro(BandLabels)

}  // namespace

struct ChartView::Impl {
  double scale = 1;
  int decimationPixels = 0;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkContextActor> actor;
  vtkNew<vtkChartXY> chart;
  std::vector<vtkSmartPointer<vtkTable>> tables;  // plots keep pointers into these
  std::vector<Band> bands;
  std::vector<std::pair<double, std::pair<Rgb, bool>>> verticals;
  vtkNew<BandLabels> labels;
  vtkSmartPointer<vtkTable> cursor;
  vtkPlot* cursorPlot = nullptr;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  bool finished = false;
  std::vector<std::pair<std::string, vtkPlot*>> series;  // the named lines, in order

  // Bands and vertical lines reach far beyond the data's range (the chart clips them), so they
  // stay full height when the view is panned or zoomed.
  double reachLow() const { return y0 - 1000 * (y1 - y0); }
  double reachHigh() const { return y1 + 1000 * (y1 - y0); }

  void font(vtkTextProperty* p, double size, bool bold = false) const {
    p->SetFontSize(static_cast<int>(std::lround(size * scale)));
    p->SetFontFamilyToArial();
    p->SetBold(bold);
    p->SetColor(0.1, 0.1, 0.1);
  }
  vtkPlot* line(vtkSmartPointer<vtkTable> t, const Rgb& color, double width, bool dashed) {
    tables.push_back(t);
    vtkPlot* plot = chart->AddPlot(vtkChart::LINE);
    plot->SetInputData(t, 0, 1);
    plot->SetColor(byte(color[0]), byte(color[1]), byte(color[2]), 255);
    plot->SetWidth(static_cast<float>(width * scale));
    if (dashed) plot->GetPen()->SetLineType(vtkPen::DASH_LINE);
    return plot;
  }
};

ChartView::ChartView(double scale) : impl_(std::make_unique<Impl>()) {
  if (!(scale > 0)) throw core::InputError("the chart scale must be positive");
  impl_->scale = scale;
  impl_->renderer->SetBackground(1, 1, 1);
  impl_->actor->GetScene()->AddItem(impl_->chart);
  impl_->actor->GetScene()->AddItem(impl_->labels);  // after the chart: painted over it
  impl_->labels->chart = impl_->chart;
  impl_->labels->scale = scale;
  impl_->font(impl_->labels->text, 12, true);
  impl_->labels->text->SetJustificationToCentered();
  impl_->labels->text->SetVerticalJustificationToTop();
  impl_->renderer->AddActor(impl_->actor);
  vtkChartXY* c = impl_->chart;
  impl_->font(c->GetTitleProperties(), 16, true);
  for (int a : {vtkAxis::LEFT, vtkAxis::BOTTOM}) {
    impl_->font(c->GetAxis(a)->GetTitleProperties(), 14);
    impl_->font(c->GetAxis(a)->GetLabelProperties(), 12);
    c->GetAxis(a)->GetPen()->SetWidth(static_cast<float>(scale));
    c->GetAxis(a)->GetGridPen()->SetColor(225, 225, 225);
  }
  c->SetShowLegend(true);
  c->GetLegend()->SetLabelSize(static_cast<int>(std::lround(12 * scale)));
  c->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  c->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  c->GetLegend()->GetBrush()->SetColor(255, 255, 255, 220);
  c->SetHiddenAxisBorder(static_cast<int>(std::lround(20 * scale)));
}

ChartView::~ChartView() = default;

vtkRenderer* ChartView::renderer() const {
  return impl_->renderer;
}
vtkChartXY* ChartView::chart() const {
  return impl_->chart;
}
double ChartView::scale() const {
  return impl_->scale;
}

void ChartView::setTitle(const std::string& title) {
  impl_->chart->SetTitle(title);
}

void ChartView::setAxisTitles(const std::string& x, const std::string& y) {
  impl_->chart->GetAxis(vtkAxis::BOTTOM)->SetTitle(x);
  impl_->chart->GetAxis(vtkAxis::LEFT)->SetTitle(y);
}

void ChartView::setLegendVisible(bool shown) {
  impl_->chart->SetShowLegend(shown);
}

void ChartView::setLineDecimation(int pixels) {
  impl_->decimationPixels = std::max(0, pixels);
}

void ChartView::addLine(const std::string& label, std::span<const double> x,
                        std::span<const double> y, const Rgb& color, double width, bool dashed) {
  if (x.size() != y.size()) throw core::InputError("a line needs as many x as y values");
  const auto pixels = static_cast<std::size_t>(impl_->decimationPixels);
  if (pixels > 0 && x.size() > 2 * pixels) {
    std::vector<double> xs, ys;
    for (std::size_t i : keptSamples(y, std::max<std::size_t>(1, pixels / 3))) {
      xs.push_back(x[i]);
      ys.push_back(y[i]);
    }
    // The range is the full line's: min/max decimation keeps every extreme anyway.
    addLine(label, xs, ys, color, width, dashed);
    return;
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    impl_->x0 = std::min(impl_->x0, x[i]);
    impl_->x1 = std::max(impl_->x1, x[i]);
    impl_->y0 = std::min(impl_->y0, y[i]);
    impl_->y1 = std::max(impl_->y1, y[i]);
  }
  vtkPlot* plot = impl_->line(table(x, y), color, width, dashed);
  plot->SetLabel(label);
  impl_->series.emplace_back(label, plot);
}

std::vector<std::string> ChartView::seriesNames() const {
  std::vector<std::string> names;
  for (const auto& [name, plot] : impl_->series) names.push_back(name);
  return names;
}

void ChartView::setSeriesVisible(const std::string& name, bool shown) {
  for (auto& [n, plot] : impl_->series)
    if (n == name) plot->SetVisible(shown);
  impl_->chart->Modified();
}

bool ChartView::seriesVisible(const std::string& name) const {
  for (const auto& [n, plot] : impl_->series)
    if (n == name) return plot->GetVisible();
  return false;
}

ChartView::Range ChartView::visibleRange() const {
  vtkAxis* bottom = impl_->chart->GetAxis(vtkAxis::BOTTOM);
  vtkAxis* left = impl_->chart->GetAxis(vtkAxis::LEFT);
  return {bottom->GetMinimum(), bottom->GetMaximum(), left->GetMinimum(), left->GetMaximum()};
}

void ChartView::setVisibleRange(const Range& r) {
  if (!(r.x1 > r.x0) || !(r.y1 > r.y0) || !std::isfinite(r.x0 + r.x1 + r.y0 + r.y1)) return;
  impl_->chart->GetAxis(vtkAxis::BOTTOM)->SetRange(r.x0, r.x1);
  impl_->chart->GetAxis(vtkAxis::LEFT)->SetRange(r.y0, r.y1);
  impl_->chart->Modified();
}

void ChartView::resetVisibleRange() {
  setVisibleRange({impl_->x0, impl_->x1, impl_->y0, impl_->y1});
}

void ChartView::addBand(double x0, double x1, const Rgb& color, const std::string& label) {
  impl_->bands.push_back({x0, x1, color, label});
  impl_->x0 = std::min(impl_->x0, x0);
  impl_->x1 = std::max(impl_->x1, x1);
}

void ChartView::addVerticalLine(double x, const Rgb& color, bool dashed) {
  impl_->verticals.push_back({x, {color, dashed}});
}

void ChartView::finish() {
  if (impl_->finished) return;
  impl_->finished = true;
  if (!(impl_->x1 >= impl_->x0)) impl_->x0 = 0, impl_->x1 = 1;
  if (!(impl_->y1 >= impl_->y0)) impl_->y0 = 0, impl_->y1 = 1;
  if (impl_->y1 - impl_->y0 < 1e-12) impl_->y0 -= 0.5, impl_->y1 += 0.5;
  const double pad = 0.06 * (impl_->y1 - impl_->y0);
  impl_->y0 -= pad;
  impl_->y1 += (impl_->bands.empty() ? 1 : 3) * pad;  // room for the band labels at the top
  vtkChartXY* c = impl_->chart;
  c->GetAxis(vtkAxis::BOTTOM)->SetRange(impl_->x0, impl_->x1);
  c->GetAxis(vtkAxis::BOTTOM)->SetBehavior(vtkAxis::FIXED);
  c->GetAxis(vtkAxis::LEFT)->SetRange(impl_->y0, impl_->y1);
  c->GetAxis(vtkAxis::LEFT)->SetBehavior(vtkAxis::FIXED);
  // Bands under the lines: vtkChartXY paints plots in their stacking order, so each band is
  // lowered to the bottom.
  impl_->labels->bands = impl_->bands;
  for (const Band& b : impl_->bands) {
    auto t = vtkSmartPointer<vtkTable>::New();
    vtkNew<vtkDoubleArray> xs, lo, hi;
    xs->SetName("x");
    lo->SetName("lo");
    hi->SetName("hi");
    // Three samples: VTK 9.1's vtkPlotArea paints nothing from fewer.
    for (double x : {b.x0, 0.5 * (b.x0 + b.x1), b.x1}) {
      xs->InsertNextValue(x);
      lo->InsertNextValue(impl_->reachLow());
      hi->InsertNextValue(impl_->reachHigh());
    }
    t->AddColumn(xs);
    t->AddColumn(lo);
    t->AddColumn(hi);
    impl_->tables.push_back(t);
    vtkPlotArea* area = vtkPlotArea::SafeDownCast(c->AddPlot(vtkChart::AREA));
    area->SetInputData(t, "x", "lo");
    area->SetInputArray(2, "hi");
    area->GetBrush()->SetColorF(b.color[0], b.color[1], b.color[2], 0.35);
    area->GetPen()->SetLineType(vtkPen::NO_PEN);
    area->SetLegendVisibility(false);
    for (vtkIdType i = 0; i < c->GetNumberOfPlots(); ++i) c->LowerPlot(area);  // one step each
  }
  for (const auto& [x, style] : impl_->verticals) {
    const double xs[2] = {x, x}, ys[2] = {impl_->reachLow(), impl_->reachHigh()};
    vtkPlot* p = impl_->line(table(xs, ys), style.first, 1.5, style.second);
    p->SetLegendVisibility(false);
  }
}

void ChartView::setCursor(double x) {
  if (!impl_->cursor) {
    const double xs[2] = {0, 0}, ys[2] = {0, 1};
    impl_->cursor = table(xs, ys);
    impl_->cursorPlot = impl_->line(impl_->cursor, {0.1, 0.1, 0.1}, 1.5, false);
    impl_->cursorPlot->SetLegendVisibility(false);
  }
  const bool shown = std::isfinite(x);
  impl_->cursorPlot->SetVisible(shown);
  if (!shown) return;
  auto* xs = vtkDoubleArray::SafeDownCast(impl_->cursor->GetColumn(0));
  auto* ys = vtkDoubleArray::SafeDownCast(impl_->cursor->GetColumn(1));
  xs->SetValue(0, x);
  xs->SetValue(1, x);
  ys->SetValue(0, impl_->reachLow());
  ys->SetValue(1, impl_->reachHigh());
  impl_->cursor->Modified();
}

std::pair<double, double> ChartView::toScreen(double x, double y) const {
  const PlotFrame f = plotFrame(impl_->chart);
  const double u = (x - f.x0) / (f.x1 - f.x0), v = (y - f.y0) / (f.y1 - f.y0);
  return {f.sx0 + u * (f.sx1 - f.sx0), f.sy0 + v * (f.sy1 - f.sy0)};
}

std::pair<double, double> ChartView::fromScreen(double px, double py) const {
  const PlotFrame f = plotFrame(impl_->chart);
  if (!(std::abs(f.sx1 - f.sx0) > 0) || !(std::abs(f.sy1 - f.sy0) > 0))
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  const double u = (px - f.sx0) / (f.sx1 - f.sx0), v = (py - f.sy0) / (f.sy1 - f.sy0);
  return {f.x0 + u * (f.x1 - f.x0), f.y0 + v * (f.y1 - f.y0)};
}

double ChartView::xMin() const {
  return impl_->x0;
}
double ChartView::xMax() const {
  return impl_->x1;
}
double ChartView::yMin() const {
  return impl_->y0;
}
double ChartView::yMax() const {
  return impl_->y1;
}

}  // namespace trajex::vis
