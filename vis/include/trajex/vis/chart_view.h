#pragma once

// A 2D chart (vtkChartXY) of time series: lines, shaded and labelled bands, vertical marker
// lines and a time cursor, with axis titles, a legend and fonts that scale (1 = 100 %, 2 =
// 200 %). Like SceneView it owns only a vtkRenderer (holding the chart in a vtkContextActor) so
// an offscreen window or a Qt widget can show it.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "trajex/vis/palette.h"

class vtkChartXY;
class vtkRenderer;

namespace trajex::vis {

class ChartView {
 public:
  explicit ChartView(double scale = 1.0);
  ~ChartView();
  ChartView(const ChartView&) = delete;
  ChartView& operator=(const ChartView&) = delete;

  vtkRenderer* renderer() const;
  vtkChartXY* chart() const;
  double scale() const;

  void setTitle(const std::string& title);
  void setAxisTitles(const std::string& x, const std::string& y);
  void setLegendVisible(bool shown);
  // For a chart `pixels` wide on screen (0: off, the default): a line added afterwards with
  // more than two samples per pixel keeps only the lowest and highest sample of every three
  // pixels' worth, in their order, and its first and last. A line a few pixels wide looks the
  // same, and is drawn several times faster: a chart's render costs about its points (CMU
  // 86_01's 4,579 frames took a trajectory chart 35-75 ms to draw with Mesa's llvmpipe).
  void setLineDecimation(int pixels);
  void addLine(const std::string& label, std::span<const double> x, std::span<const double> y,
               const Rgb& color, double width = 2.0, bool dashed = false);
  // Drawn over the whole height of the data once finish() knows it, its label at the top (cut
  // short to the band's width on screen); not in the legend.
  void addBand(double x0, double x1, const Rgb& color, const std::string& label);
  void addVerticalLine(double x, const Rgb& color, bool dashed = true);
  // Fixes the axis ranges to the data with a margin and adds the bands and vertical lines.
  void finish();
  // A vertical line at x that can be moved (the GUI's playhead); NaN hides it.
  void setCursor(double x);

  // The lines by their labels, in the order added, to show or hide (a channel list).
  std::vector<std::string> seriesNames() const;
  void setSeriesVisible(const std::string& name, bool shown);
  bool seriesVisible(const std::string& name) const;

  // The part of the data the axes show: after finish(), everything; zoomed or panned with
  // setVisibleRange (the bands and marker lines stay full height, the labels on their bands).
  struct Range {
    double x0, x1, y0, y1;
  };
  Range visibleRange() const;
  void setVisibleRange(const Range& range);
  void resetVisibleRange();

  // The data range finish() fixed, and where a data point lands on screen after a render.
  double xMin() const;
  double xMax() const;
  double yMin() const;
  double yMax() const;
  std::pair<double, double> toScreen(double x, double y) const;
  // The data point under a screen pixel (NaN before the first render).
  std::pair<double, double> fromScreen(double px, double py) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Colours for series in a chart (Okabe–Ito, then darker shades), cycling.
Rgb seriesColor(int index);

}  // namespace trajex::vis
