#include <fmt/core.h>

#include <filesystem>

#include "commands.h"
#include "common.h"
#include "segment_options.h"
#include "trajex/core/error.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/bvh.h"
#include "trajex/ops/options.h"
#include "trajex/ops/report_json.h"
#include "trajex/ops/segment.h"
#include "trajex/segmentation/segments_io.h"

namespace trajex::cli {

namespace {
struct SegmentArgs {
  ops::LoadRequest take;
  SegmentMethodArgs method;
  std::string output;
  std::string json;
  std::string cue;
  std::string clips;
  std::string units = "file";
};
}  // namespace

Action addSegmentCommand(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("segment", "Cut a take into clips where the way the body moves changes");
  auto a = std::make_shared<SegmentArgs>();
  addTakeOptions(*cmd, a->take);
  addSegmentMethodOptions(*cmd, a->method);
  cmd->add_option("-o,--output", a->output,
                  "Segments CSV (segment,start_frame,end_frame,start_s,end_s,score,label)")
      ->required();
  cmd->add_option("--json", a->json, "Segments as JSON");
  cmd->add_option("--cue", a->cue, "The cue as CSV (frame,time,cue)");
  auto* clips = cmd->add_option("--export-clips", a->clips, "Folder for one BVH per segment");
  addUnitsOption(*cmd, a->units, "the exported clips")->needs(clips);
  return [a] {
    const core::OutputUnits units = parseUnits(a->units);
    const segmentation::SegmentRequest request = segmentRequest(a->method);
    const core::io::Take take = ops::load(a->take);
    using core::io::OutputKind;
    ops::checkOutputs(
        {output(a->output, OutputKind::Table, "--output"),
         output(a->json, OutputKind::Report, "--json"), output(a->cue, OutputKind::Table, "--cue")},
        ops::inputsOf(take));
    const ops::SegmentResult result = ops::segment(take, ops::positions(take), request);
    const double dt = take.motion.frameTime();
    core::io::writeFileAtomically(a->output, segmentation::formatSegmentsCsv(result.segments, dt));
    if (!a->json.empty()) {
      // Segments hold no lengths; the units say what the take and the clips are in.
      nlohmann::json extra = {{"metres_per_unit", take.skeleton.lengthUnit().metresPerUnit}};
      if (!a->clips.empty())
        extra["clips"] = ops::lengthOutputJson(a->clips, units, take.skeleton.lengthUnit());
      core::io::writeFileAtomically(
          a->json, segmentation::formatSegmentsJson(result.segments, dt, take.motionPath, extra));
    }
    if (!a->cue.empty()) {
      std::string csv = "frame,time,cue\n";
      for (std::size_t f = 0; f < result.cue.values.size(); ++f)
        csv += fmt::format("{},{:.10g},{:.10g}\n", f, static_cast<double>(f) * dt,
                           result.cue.values[f]);
      core::io::writeFileAtomically(a->cue, csv);
    }
    if (!a->clips.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(a->clips, ec);
      if (ec) throw core::InputError(a->clips, 0, "cannot create the folder: " + ec.message());
      const double scale = unitsScale(units, take.skeleton);
      const core::io::Take bvh = core::io::toBvh(take);
      const std::string stem = std::filesystem::path(take.motionPath).stem().string();
      for (std::size_t i = 0; i < result.segments.size(); ++i) {
        const auto& s = result.segments[i];
        const std::string path =
            (std::filesystem::path(a->clips) / fmt::format("{}_segment{:02}.bvh", stem, i))
                .string();
        core::io::writeBvh(path, bvh.skeleton, bvh.motion.slice(s.first, s.last - s.first + 1),
                           {.lengthScale = scale});
      }
    }
    fmt::print("wrote {} ({} segments, {} cuts)\n", a->output, result.segments.size(),
               result.cuts.size());
    return 0;
  };
}

}  // namespace trajex::cli
