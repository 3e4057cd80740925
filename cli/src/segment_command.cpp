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
};
}  // namespace

Action addSegmentCommand(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("segment", "Cut a take into clips where the filter response changes");
  auto a = std::make_shared<SegmentArgs>();
  addTakeOptions(*cmd, a->take);
  addSegmentMethodOptions(*cmd, a->method);
  cmd->add_option("-o,--output", a->output,
                  "Segments CSV (segment,start_frame,end_frame,start_s,end_s,score)")
      ->required();
  cmd->add_option("--json", a->json, "Segments as JSON");
  cmd->add_option("--cue", a->cue, "The cue as CSV (frame,time,cue)");
  cmd->add_option("--export-clips", a->clips, "Folder for one BVH per segment");
  return [a] {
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
    if (!a->json.empty())
      core::io::writeFileAtomically(
          a->json, segmentation::formatSegmentsJson(result.segments, dt, take.motionPath));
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
      const core::io::Take bvh = core::io::toBvh(take);
      const std::string stem = std::filesystem::path(take.motionPath).stem().string();
      for (std::size_t i = 0; i < result.segments.size(); ++i) {
        const auto& s = result.segments[i];
        const std::string path =
            (std::filesystem::path(a->clips) / fmt::format("{}_segment{:02}.bvh", stem, i))
                .string();
        core::io::writeBvh(path, bvh.skeleton, bvh.motion.slice(s.first, s.last - s.first + 1));
      }
    }
    fmt::print("wrote {} ({} segments, {} cuts)\n", a->output, result.segments.size(),
               result.cuts.size());
    return 0;
  };
}

namespace {
struct EvalArgs {
  ops::EvaluateRequest request;
  std::string predicted;
  std::string tolerance = "1s";
  bool json = false;
};
}  // namespace

Action addSegmentEvalCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("segment-eval",
                                 "Boundary precision, recall and F1 of segments against labels");
  auto a = std::make_shared<EvalArgs>();
  cmd->add_option("--truth", a->request.labels,
                  "Label CSV like cmu86_segments.csv (1-based frames)")
      ->required();
  cmd->add_option("--trial", a->request.trial, "Trial in the label file, e.g. 86_01")->required();
  cmd->add_option("--pred", a->predicted, "Segments CSV written by trajex segment (0-based frames)")
      ->required();
  cmd->add_option("--tolerance", a->tolerance, "How far a cut may be from a true one, e.g. 1s")
      ->capture_default_str();
  cmd->add_option("--fps", a->request.fps, "Frame rate of the labelled take")
      ->check(numberFrom(1e-3, 1e5))
      ->capture_default_str();
  cmd->add_flag("--json", a->json,
                "Print JSON (precision, recall, f1, tp, fp, fn, matched, missed, spurious)");
  return [a] {
    ops::EvaluateRequest request = a->request;
    request.toleranceS = ops::parseSeconds(a->tolerance, "--tolerance");
    const ops::EvaluateReport r = ops::evaluateFile(request, a->predicted);
    if (a->json) {
      fmt::print("{}", ops::dump(ops::toJson(r)));
      return 0;
    }
    const segmentation::Evaluation& e = r.evaluation;
    fmt::print("trial {}: {} true cuts, {} predicted, tolerance {} s\n", r.trial, r.truth.size(),
               e.tp + e.fp, r.toleranceS);
    fmt::print("precision {:.3f}  recall {:.3f}  F1 {:.3f}  (tp {}, fp {}, fn {})\n", e.precision,
               e.recall, e.f1, e.tp, e.fp, e.fn);
    for (const auto& [t, p] : e.matched)
      fmt::print("  matched: true {} ~ predicted {} ({:+} frames)\n", t, p, p - t);
    for (int t : e.missed) fmt::print("  missed:  true {}\n", t);
    for (int p : e.spurious) fmt::print("  spurious: predicted {}\n", p);
    return 0;
  };
}

}  // namespace trajex::cli
