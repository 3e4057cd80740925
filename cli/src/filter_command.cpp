#include <fmt/core.h>

#include "commands.h"
#include "common.h"
#include "fit_options.h"
#include "trajex/core/error.h"
#include "trajex/core/io/trajectories_file.h"
#include "trajex/ops/filter.h"
#include "trajex/ops/request_args.h"

namespace trajex::cli {

namespace {
struct FilterCommandArgs {
  ops::LoadRequest take;
  FilterArgs filter;
  std::string output;
  std::string response;
  std::string bones;
  std::string frames;
};
}  // namespace

Action addFilterCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "filter", "Filter every joint trajectory with an inverted LoG (seed) or the cartoon filter");
  auto a = std::make_shared<FilterCommandArgs>();
  addTakeOptions(*cmd, a->take);
  addFilterOptions(*cmd, a->filter, "The filter:");
  cmd->get_option("--mode")->required();
  cmd->get_option("--sigma")->required();
  cmd->add_option("-o,--output", a->output,
                  "Trajectory CSV (frame,time,joint,x,y,z) or .npy (frames x joints x 3; with "
                  "--frames a:b its row 0 is frame a)")
      ->required();
  cmd->add_option("--response", a->response,
                  "LoG response CSV (frame,time,joint,rx,ry,rz,magnitude)");
  cmd->add_option(
      "--bone-lengths", a->bones,
      "Bone length CSV of the filtered trajectories (frame,time,bone,length,relative_change)");
  cmd->add_option("--frames", a->frames,
                  "Only frames a:b (0-based, inclusive), filtered as a clip of their own; the "
                  "seed filter starts where each joint is at a");
  return [a] {
    ops::FilterRequest request = filterRequest(a->filter);
    if (!a->frames.empty()) request.range = ops::parseFrameRange(a->frames, "--frames");
    const core::io::Take take = ops::load(a->take);
    using core::io::OutputKind;
    std::vector<ops::Output> outputs = ops::trajectoriesOutputs(a->output, "--output");
    outputs.push_back(output(a->response, OutputKind::Table, "--response"));
    outputs.push_back(output(a->bones, OutputKind::Table, "--bone-lengths"));
    ops::checkOutputs(outputs, ops::inputsOf(take));
    request.response = !a->response.empty();
    request.boneLengths = !a->bones.empty();
    const ops::FilterResult r = ops::filter(take, ops::positions(take), request);
    core::io::writeTrajectories(a->output, ops::jointNames(take.skeleton), r.filtered,
                                take.motion.frameTime(), {.firstFrame = r.firstFrame});
    if (r.response) writeResponseCsv(a->response, take, *r.response, r.firstFrame);
    if (r.bones) {
      writeBoneLengthCsv(a->bones, take, *r.bones, r.firstFrame);
      fmt::print("largest bone-length change: {:.2f} %\n", 100 * r.bones->maxRelative());
    }
    fmt::print("wrote {} ({} mode, sigma {} = {:.4g} frames, boundary {})\n", a->output,
               core::choiceName(r.report.mode), r.report.sigma.toString(), r.report.sigmaFrames,
               core::choiceName(r.report.boundary));
    return 0;
  };
}

}  // namespace trajex::cli
