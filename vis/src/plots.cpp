#include "trajex/vis/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include "trajex/core/error.h"

namespace trajex::vis {

namespace {

std::vector<double> times(int frames, double dt) {
  std::vector<double> t(frames);
  for (int f = 0; f < frames; ++f) t[f] = f * dt;
  return t;
}

std::vector<double> column(const Eigen::MatrixXd& m, Eigen::Index c, double scale = 1) {
  std::vector<double> v(m.rows());
  for (Eigen::Index r = 0; r < m.rows(); ++r) v[r] = scale * m(r, c);
  return v;
}

std::string jointName(const PlotContext& c, int j) {
  return j >= 0 && j < static_cast<int>(c.jointNames.size()) ? c.jointNames[j]
                                                             : "joint " + std::to_string(j);
}

void checkJoints(const std::vector<int>& joints, int count) {
  if (joints.empty()) throw core::InputError("choose at least one joint to plot");
  for (int j : joints)
    if (j < 0 || j >= count) throw core::InputError("joint index out of range");
}

}  // namespace

std::string lengthUnitLabel(double metresPerUnit) {
  if (std::abs(metresPerUnit - 1) < 1e-12) return "m";
  if (std::abs(metresPerUnit - 0.01) < 1e-12) return "cm";
  if (std::abs(metresPerUnit - 0.0254) < 1e-12) return "in";
  // Short enough to fit along the y axis of a plot in a dock: "×5.644 cm" (CMU's ASF units).
  char text[64];
  if (metresPerUnit < 1)
    std::snprintf(text, sizeof text, "\u00d7%.4g cm", 100 * metresPerUnit);
  else
    std::snprintf(text, sizeof text, "\u00d7%.4g m", metresPerUnit);
  return text;
}

void plotTrajectories(ChartView& view, const PlotContext& c, const core::Trajectories& original,
                      const std::optional<core::Trajectories>& filtered,
                      const std::vector<int>& joints) {
  checkJoints(joints, original.jointCount());
  const std::vector<double> t = times(original.frameCount(), c.frameTime);
  static const char* axes[] = {"x", "y", "z"};
  int series = 0;
  for (int j : joints)
    for (int a = 0; a < 3; ++a, ++series) {
      const Rgb color = seriesColor(series);
      const std::string name = jointName(c, j) + " " + axes[a];
      view.addLine(filtered ? name + " original" : name, t,
                   column(original.data(), 3 * j + a, c.lengthScale), color, filtered ? 1.5 : 2.0,
                   filtered.has_value());
      if (filtered)
        view.addLine(name + " " + c.modifiedLabel, t,
                     column(filtered->data(), 3 * j + a, c.lengthScale), color, 2.5);
    }
  view.setTitle(c.title.empty() ? "Joint trajectories" : c.title);
  view.setAxisTitles("time (s)", "position (" + c.unit + ")");
  view.finish();
}

void plotResponses(ChartView& view, const PlotContext& c, const core::Trajectories& response,
                   const std::vector<int>& joints) {
  checkJoints(joints, response.jointCount());
  const Eigen::MatrixXd magnitude = c.lengthScale * core::responseMagnitude(response);
  const std::vector<double> t = times(response.frameCount(), c.frameTime);
  int series = 0;
  for (int j : joints)
    view.addLine(jointName(c, j), t, column(magnitude, j), seriesColor(series++), 1.8);
  const Eigen::VectorXd sum = magnitude.rowwise().sum();
  view.addLine("sum over all joints", t, std::vector<double>(sum.data(), sum.data() + sum.size()),
               {0.1, 0.1, 0.1}, 2.5);
  view.setTitle(c.title.empty() ? "LoG response" : c.title);
  view.setAxisTitles("time (s)", "response magnitude (" + c.unit + "/s²)");
  view.finish();
}

void plotBoneLengths(ChartView& view, const PlotContext& c, const core::BoneLengthSignals& before,
                     const std::optional<core::BoneLengthSignals>& after, std::vector<int> bones) {
  const Eigen::Index count = static_cast<Eigen::Index>(before.bones.size());
  std::vector<Eigen::Index> columns;
  if (bones.empty()) {
    std::vector<Eigen::Index> order(count);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
      return before.relative.col(a).cwiseAbs().maxCoeff() >
             before.relative.col(b).cwiseAbs().maxCoeff();
    });
    order.resize(std::min<Eigen::Index>(5, count));
    columns = order;
  } else {
    for (int child : bones) {
      const auto it = std::find(before.bones.begin(), before.bones.end(), child);
      if (it == before.bones.end())
        throw core::InputError("joint '" + jointName(c, child) + "' ends no bone");
      columns.push_back(it - before.bones.begin());
    }
  }
  if (columns.empty()) throw core::InputError("the skeleton has no bones to plot");
  const std::vector<double> t = times(static_cast<int>(before.relative.rows()), c.frameTime);
  int series = 0;
  for (Eigen::Index b : columns) {
    const Rgb color = seriesColor(series++);
    const std::string name = jointName(c, before.bones[b]);
    view.addLine(name + (after ? " before IK" : ""), t, column(before.relative, b, 100), color,
                 2.0);
    if (after)
      view.addLine(name + " after IK", t, column(after->relative, b, 100), color, 2.0, true);
  }
  view.setTitle(c.title.empty() ? "Bone-length change (bone named by its child joint)" : c.title);
  view.setAxisTitles("time (s)", "length change (%)");
  view.finish();
}

void plotSegments(ChartView& view, const PlotContext& c, const segmentation::Cue& cue,
                  const std::vector<segmentation::Segment>& segments,
                  std::span<const int> truthCuts) {
  const std::vector<double> t = times(static_cast<int>(cue.values.size()), c.frameTime);
  view.addLine("cue (" + cue.name + ")", t, cue.values, {0.1, 0.1, 0.1}, 2.0);
  static constexpr Rgb shades[] = {{0.55, 0.75, 0.95}, {0.95, 0.80, 0.45}};
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const auto& s = segments[i];
    const std::string label = s.label.empty() ? std::to_string(i) : s.label;
    view.addBand(s.first * c.frameTime, (s.last + 1) * c.frameTime, shades[i % 2], label);
    if (i + 1 < segments.size())
      view.addVerticalLine((s.last + 0.5) * c.frameTime, {0.80, 0.15, 0.15}, true);
  }
  for (const int cut : truthCuts) view.addVerticalLine((cut + 0.5) * c.frameTime, kLabelCut, false);
  view.setLegendVisible(false);  // one line, named by the title; the legend would hide a label
  view.setTitle(c.title.empty() ? "Segmentation cue and segments" : c.title);
  view.setAxisTitles("time (s)", "cue");
  view.finish();
}

}  // namespace trajex::vis
