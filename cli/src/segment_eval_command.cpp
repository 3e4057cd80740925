#include <fmt/core.h>

#include "commands.h"
#include "common.h"
#include "segment_options.h"
#include "trajex/core/error.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/ops/options.h"
#include "trajex/ops/report_json.h"
#include "trajex/ops/segment.h"
#include "trajex/ops/segment_benchmark.h"

namespace trajex::cli {

namespace {
struct EvalArgs {
  // One trial against a label file.
  ops::EvaluateRequest request;
  std::string predicted;
  std::string tolerance = "1s";
  // A whole benchmark folder, segmented here.
  std::string benchmark;
  std::string half = "all";
  SegmentMethodArgs method;
  std::string json;
};

void printLabelled(const ops::EvaluateReport& r) {
  const segmentation::Evaluation& e = r.evaluation;
  fmt::print("trial {}: {} true cuts, {} predicted, tolerance {} s\n", r.trial, r.truth.size(),
             e.tp + e.fp, r.toleranceS);
  fmt::print("precision {:.3f}  recall {:.3f}  F1 {:.3f}  (tp {}, fp {}, fn {})\n", e.precision,
             e.recall, e.f1, e.tp, e.fp, e.fn);
  for (const auto& [t, p] : e.matched)
    fmt::print("  matched: true {} ~ predicted {} ({:+} frames)\n", t, p, p - t);
  for (int t : e.missed) fmt::print("  missed:  true {}\n", t);
  for (int p : e.spurious) fmt::print("  spurious: predicted {}\n", p);
}

std::string score(const ops::CutScore& s) {
  return fmt::format("P {:.3f}  R {:.3f}  F1 {:.3f}  (tp {}, fp {}, fn {})", s.precision, s.recall,
                     s.f1, s.tp, s.fp, s.fn);
}

void printBenchmark(const ops::BenchmarkReport& r) {
  fmt::print("benchmark {} (half {}): {} joined, {} steady takes, segmented in {:.1f} s\n\n",
             r.folder, r.half, r.joinedTakes, r.steadyTakes, r.seconds);
  fmt::print("{:<12} {:<11} {:<6} {:<7} {:>5} {:>5} {:>4} {:>4} {:>4}\n", "take", "family", "half",
             "kind", "true", "pred", "tp", "fp", "fn");
  for (const ops::BenchmarkTakeResult& t : r.takes) {
    if (t.kind == "joined")
      fmt::print("{:<12} {:<11} {:<6} {:<7} {:>5} {:>5} {:>4} {:>4} {:>4}\n", t.name, t.family,
                 t.half, t.kind, t.truth.size(), t.predicted.size(), t.within1.tp, t.within1.fp,
                 t.within1.fn);
    else
      fmt::print("{:<12} {:<11} {:<6} {:<7} {:>5} {:>5} {:>4} {:>4} {:>4}\n", t.name, t.family,
                 t.half, t.kind, 0, t.predicted.size(), "-", t.predicted.size(), "-");
  }
  fmt::print("(tp, fp, fn at ±1 s)\n\njoined takes ({}):\n", r.joinedTakes);
  fmt::print("  ±0.5 s  {}\n  ±1 s    {}\n", score(r.within05), score(r.within1));
  for (const auto& [name, f] : r.families)
    if (f.joinedTakes > 0)
      fmt::print("  {:<11} ({} takes)  ±0.5 s F1 {:.3f}  ±1 s {}\n", name, f.joinedTakes,
                 f.within05.f1, score(f.within1));
  fmt::print("steady takes ({}, {:.2f} min): {} cuts, {:.2f} false cuts per minute\n",
             r.steadyTakes, r.steadyMinutes, r.steadyCuts, r.steadyCutsPerMinute);
  for (const auto& [name, f] : r.families)
    if (f.steadyTakes > 0)
      fmt::print("  {:<11} ({} takes, {:.2f} min)  {} cuts, {:.2f} per minute\n", name,
                 f.steadyTakes, f.steadyMinutes, f.steadyCuts, f.steadyCutsPerMinute);
}
}  // namespace

Action addSegmentEvalCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "segment-eval",
      "Boundary precision, recall and F1 of segments against labels, or of a whole benchmark "
      "folder segmented here");
  auto a = std::make_shared<EvalArgs>();
  auto* truth = cmd->add_option("--truth", a->request.labels,
                                "Label CSV like cmu86_segments.csv (1-based frames)");
  auto* trial = cmd->add_option("--trial", a->request.trial, "Trial in the label file, e.g. 86_01");
  auto* pred = cmd->add_option("--pred", a->predicted,
                               "Segments CSV written by trajex segment (0-based frames)");
  auto* tolerance =
      cmd->add_option("--tolerance", a->tolerance, "How far a cut may be from a true one, e.g. 1s")
          ->capture_default_str();
  auto* fps = cmd->add_option("--fps", a->request.fps, "Frame rate of the labelled take")
                  ->check(numberFrom(ops::kFrameRateBounds))
                  ->capture_default_str();
  auto* benchmark = cmd->add_option(
      "--benchmark", a->benchmark,
      "A folder made by trajex segment-benchmark: segments every take (with the method options) "
      "and scores them at ±0.5 s and ±1 s");
  auto* half = cmd->add_option("--half", a->half, "With --benchmark: tune, test or all")
                   ->check(CLI::IsMember({"tune", "test", "all"}))
                   ->capture_default_str();
  addSegmentMethodOptions(*cmd, a->method);
  // A flag (print JSON) or an option with a file: both modes have always printed JSON with a
  // bare --json.
  auto* json =
      cmd->add_option("--json", a->json, "Print the result as JSON, or with FILE write it there")
          ->expected(0, 1);
  // The method options belong to --benchmark; they are the ones addSegmentMethodOptions added.
  std::vector<CLI::Option*> methodOptions;
  for (CLI::Option* o : cmd->get_options())
    if (o != truth && o != trial && o != pred && o != tolerance && o != fps && o != benchmark &&
        o != half && o != json && o->get_name() != "--help")
      methodOptions.push_back(o);
  return [=] {
    const bool jsonGiven = json->count() > 0;
    if (benchmark->count() == 0) {
      for (CLI::Option* o : {half})
        if (o->count() > 0) throw core::InputError(o->get_name(), 0, "needs --benchmark");
      for (CLI::Option* o : methodOptions)
        if (o->count() > 0)
          throw core::InputError(o->get_name(), 0,
                                 "chooses how --benchmark takes are segmented; with --pred "
                                 "the segments are already made");
      for (CLI::Option* o : {truth, trial, pred})
        if (o->count() == 0)
          throw core::InputError(o->get_name(), 0,
                                 "required (or score a whole folder with --benchmark)");
      ops::EvaluateRequest request = a->request;
      request.toleranceS = ops::parseSeconds(a->tolerance, "--tolerance");
      const ops::EvaluateReport r = ops::evaluateFile(request, a->predicted);
      if (!a->json.empty()) {
        core::io::writeFileAtomically(a->json, ops::dump(ops::toJson(r)));
        printLabelled(r);
      } else if (jsonGiven) {
        fmt::print("{}", ops::dump(ops::toJson(r)));
      } else {
        printLabelled(r);
      }
      return 0;
    }
    for (CLI::Option* o : {truth, trial, pred, tolerance, fps})
      if (o->count() > 0)
        throw core::InputError(o->get_name(), 0,
                               "scores one trial against a label file; it cannot be combined "
                               "with --benchmark, which scores at ±0.5 s and ±1 s");
    const segmentation::SegmentRequest request = segmentRequest(a->method);
    if (!a->json.empty())
      ops::checkOutputs({output(a->json, core::io::OutputKind::Report, "--json")}, {});
    const ops::BenchmarkReport r = ops::evaluateBenchmark(a->benchmark, a->half, request);
    if (!a->json.empty()) {
      core::io::writeFileAtomically(a->json, ops::dump(ops::toJson(r)));
      printBenchmark(r);
    } else if (jsonGiven) {
      fmt::print("{}", ops::dump(ops::toJson(r)));
    } else {
      printBenchmark(r);
    }
    return 0;
  };
}

}  // namespace trajex::cli
