#include <fmt/core.h>

#include "commands.h"
#include "common.h"
#include "fit_options.h"
#include "image_output.h"
#include "render_input.h"
#include "trajex/core/error.h"
#include "trajex/ops/options.h"
#include "trajex/ops/show.h"
#include "trajex/vis/chart_view.h"
#include "trajex/vis/display.h"
#include "trajex/vis/offscreen.h"
#include "trajex/vis/plots.h"

namespace trajex::cli {

namespace {
struct PlotArgs {
  ops::LoadRequest take;
  std::string kind;
  std::string joints;
  FilterArgs filter;
  bool noIk = false;
  std::string segments;
  std::string size = "1280x720";
  double scale = 1;
  std::string output;
  CompareOptions compare;
};
}  // namespace

Action addPlotCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("plot", kPlotDescription);
  auto a = std::make_shared<PlotArgs>();
  addTakeOptions(*cmd, a->take);
  addChoiceOption<ops::PlotKind>(*cmd, "--kind", a->kind, "What to plot:")->required();
  cmd->add_option("--joints", a->joints,
                  "Joints to plot, comma-separated (default: hands and feet; bone-length: the "
                  "five bones that change most)");
  addFilterOptions(*cmd, a->filter,
                   "Filter (trajectory: default none; bone-length: default cartoon):");
  cmd->add_flag("--no-ik", a->noIk, "bone-length: leave out the after-IK curves");
  cmd->add_option("--segments", a->segments,
                  "segments: a segments CSV from trajex segment (default: segment now)");
  cmd->add_option("--size", a->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--scale", a->scale, "Font and line scale: 1 for 100 %, 2 for 200 %")
      ->check(numberFrom(0.5, 4.0))
      ->capture_default_str();
  addImageOutputOptions(*cmd, a->output, a->compare, "PNG to write");
  return [a] {
    const auto [width, height] = parseSizeOption(a->size);
    ops::PlotRequest request;
    request.kind = core::parseChoice<ops::PlotKind>(a->kind, "--kind");
    request.joints = ops::splitList(a->joints);
    // The trajectory plot compares with a filter only when one is named; the others always
    // read the filter's width (and, for bone lengths, its mode).
    if (request.kind != ops::PlotKind::Trajectory || !a->filter.mode.empty())
      request.filter = filterRequest(a->filter);
    request.ik = !a->noIk;
    request.segmentsFile = a->segments;
    const core::io::Take take = ops::load(a->take);
    std::vector<std::string> inputs = ops::inputsOf(take);
    inputs.push_back(a->segments);
    ops::checkOutputs({output(a->output, core::io::OutputKind::Image, "--output")}, inputs);
    const ops::PlotData d = ops::plotData(take, request);
    vis::PlotContext context;
    context.jointNames = d.jointNames;
    context.frameTime = d.frameTime;
    context.unit = vis::lengthUnitLabel(d.metresPerUnit);
    context.title = d.title;
    try {
      vis::OffscreenWindow window(width, height);
      vis::ChartView view(a->scale);
      switch (d.kind) {
        case ops::PlotKind::Trajectory:
          vis::plotTrajectories(view, context, d.positions, d.filtered, d.joints);
          break;
        case ops::PlotKind::Response:
          vis::plotResponses(view, context, d.response, d.joints);
          break;
        case ops::PlotKind::BoneLength:
          vis::plotBoneLengths(view, context, *d.bonesBefore, d.bonesAfter, d.joints);
          break;
        case ops::PlotKind::Segments:
          vis::plotSegments(view, context, d.cue, d.segments);
          break;
      }
      window.show(view.renderer());
      return writeImageOutput(a->output, a->compare, window.capture(),
                              {take.motionPath, take.skeletonPath},
                              fmt::format("{}x{}, {}", width, height, a->kind));
    } catch (const vis::NoDisplayError& e) {
      throw core::InputError("plot", 0, e.what());
    }
  };
}

}  // namespace trajex::cli
