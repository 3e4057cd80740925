#pragma once

// The charts trajex draws, filled from the signals of the core and segmentation modules: joint
// trajectories over time (original against filtered), LoG responses per joint and summed,
// bone-length change per bone before and after IK, and a segmentation cue with its cuts and
// labelled segment bands. Each takes a ChartView to fill, so the GUI's docks and the offscreen
// `trajex plot` draw the same thing.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "trajex/core/trajectories.h"
#include "trajex/core/trajectory_filter.h"
#include "trajex/segmentation/segmentation.h"
#include "trajex/vis/chart_view.h"

namespace trajex::vis {

// "m", "cm", "in", or a multiple such as "×5.644 cm" (one unit is 5.644 cm): an axis title's
// length unit.
std::string lengthUnitLabel(double metresPerUnit);

struct PlotContext {
  std::vector<std::string> jointNames;
  double frameTime = 1.0 / 120;
  std::string unit = "units";  // the unit lengths are shown in, for axis titles
  double lengthScale = 1;      // one length unit of the data in `unit`
  std::string title;
  std::string modifiedLabel = "filtered";  // what the legend calls the changed trajectories
};

// x, y and z of each joint over time; with `filtered`, the original dashed and the filtered (or
// otherwise modified: context.modifiedLabel) solid in the same colour.
void plotTrajectories(ChartView& view, const PlotContext& context,
                      const core::Trajectories& original,
                      const std::optional<core::Trajectories>& filtered,
                      const std::vector<int>& joints);
// |LoG response| of each joint and their sum over all joints (thick, black).
void plotResponses(ChartView& view, const PlotContext& context, const core::Trajectories& response,
                   const std::vector<int>& joints);
// Relative bone-length change in percent per bone (named by its child joint): the filtered
// trajectories solid, after IK dashed. `bones` picks bones by child joint; empty = the five
// that change most before IK.
void plotBoneLengths(ChartView& view, const PlotContext& context,
                     const core::BoneLengthSignals& beforeIk,
                     const std::optional<core::BoneLengthSignals>& afterIk, std::vector<int> bones);
// The cue, a dashed red line at every cut, and the segments as alternating shaded bands
// labelled with their labels (their numbers from 0 where they have none); `truthCuts` (frames
// after which a label file cuts) as solid green lines.
void plotSegments(ChartView& view, const PlotContext& context, const segmentation::Cue& cue,
                  const std::vector<segmentation::Segment>& segments,
                  std::span<const int> truthCuts = {});

}  // namespace trajex::vis
