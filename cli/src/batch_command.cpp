#include <fmt/core.h>

#include <filesystem>
#include <thread>

#include "commands.h"
#include "common.h"
#include "trajex/batch/batch.h"
#include "trajex/core/error.h"
#include "trajex/core/io/formats.h"
#include "trajex/ops/options.h"
#ifdef TRAJEX_HAS_MPI
#include "trajex/batch/mpi_runner.h"
#endif

namespace trajex::cli {

namespace {
struct BatchArgs {
  std::string input;
  std::string manifest;
  std::string op;
  std::string output;
  int jobs = 0;
  bool resume = false;
  batch::OpOptions options;
  std::string sigma = "0.1s";
  std::string method = "sync";
  std::string segmentMethod{core::choiceRow(segmentation::SegmentRequest{}.method).name};
  std::string units = "file";
  bool noKeepFeet = false;
  std::string takeFormat = "bvh";
};

// The names of the formats a take is written as (bvh, glb, gltf), from the writer table.
std::vector<std::string> takeFormatNames() {
  std::vector<std::string> names;
  for (const core::io::WriterRow& w : core::io::kWriters)
    if (w.kind == core::io::OutputKind::Take) names.emplace_back(w.name);
  return names;
}
}  // namespace

Action addBatchCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "batch", "Run one operation over a folder tree or a manifest of takes, in parallel");
  auto a = std::make_shared<BatchArgs>();
  auto* input =
      cmd->add_option("--input", a->input, "Folder of takes (.bvh, .amc), searched recursively");
  auto* manifest = cmd->add_option("--manifest", a->manifest,
                                   "Manifest: one `TAKE [SKELETON.asf]` per line, relative to it");
  input->excludes(manifest);
  addChoiceOption<batch::Op>(*cmd, "--op", a->op, "The operation:")->required();
  cmd->add_option("-o,--output", a->output, "Output folder; outputs mirror the input tree")
      ->required();
  cmd->add_option("--jobs", a->jobs,
                  "Takes processed at once (default: one per core); under MPI, threads per rank")
      ->check(nonNegativeNumber());
  cmd->add_flag("--resume", a->resume,
                "Skip takes whose outputs exist and were made from the same input and options");
  cmd->add_option("--fps", a->options.fps, "Frame rate of AMC takes")
      ->check(positiveNumber())
      ->capture_default_str();
  addUnitsOption(*cmd, a->units, "the CSV or BVH written (positions, exaggerate, retarget)");
  cmd->add_option("--sigma", a->sigma, "exaggerate: cartoon filter width")->capture_default_str();
  cmd->add_option("--amount", a->options.amount,
                  "exaggerate: cartoon amplitude A in s² (default σ²)")
      ->check(finiteNumber());
  cmd->add_flag("--no-keep-feet", a->noKeepFeet, "exaggerate: let the IK move planted feet");
  cmd->add_option("--take-format", a->takeFormat,
                  "exaggerate, retarget: write each take as " +
                      core::joinChoices(takeFormatNames()) + " (glb, gltf: glTF 2.0 in metres)")
      ->check(CLI::IsMember(takeFormatNames()))
      ->capture_default_str();
  cmd->add_option("--age", a->options.age, "retarget: the child's age in years")
      ->check(finiteNumber())
      ->capture_default_str();
  cmd->add_option("--height", a->options.height, "retarget: the child's height in metres instead")
      ->check(finiteNumber());
  addChoiceOption<core::RetargetMethod>(*cmd, "--method", a->method, "retarget:")
      ->capture_default_str();
  addChoiceOption<segmentation::SegmentMethod>(*cmd, "--segment-method", a->segmentMethod,
                                               "segment:")
      ->capture_default_str();
  cmd->add_option("--labels", a->options.labels,
                  "segment: label CSV (cmu86_segments.csv); F1 for takes named like its trials")
      ->check(CLI::ExistingFile);
  cmd->add_option("--tolerance", a->options.toleranceS, "segment: F1 tolerance in seconds")
      ->check(positiveNumber())
      ->capture_default_str();
  cmd->add_option("--frame", a->options.frame, "render: frame (default: the middle one)");
  cmd->add_option("--size", a->options.size, "render: image size")->capture_default_str();
  return [a] {
    if (a->input.empty() == a->manifest.empty())
      throw core::InputError("batch", 0, "give the takes with --input DIR or --manifest FILE");
    a->options.op = core::parseChoice<batch::Op>(a->op, "--op");
    a->options.sigma = ops::parseSigma(a->sigma, "--sigma");
    a->options.method = core::parseChoice<core::RetargetMethod>(a->method, "--method");
    a->options.segmentMethod =
        core::parseChoice<segmentation::SegmentMethod>(a->segmentMethod, "--segment-method");
    a->options.keepFeet = !a->noKeepFeet;
    a->options.takeExtension =
        std::string(core::findChoice<core::io::WriterFormat>(a->takeFormat)->extension);
    a->options.units = parseUnits(a->units);
    batch::validateOptions(a->options);
    std::vector<batch::Job> jobs =
        a->input.empty() ? batch::readManifest(a->manifest) : batch::discoverJobs(a->input);
    if (jobs.empty()) throw core::InputError(a->input, 0, "no .bvh or .amc takes in the folder");
    batch::checkJobs(jobs, a->options, a->output, a->input);
    const int threads =
        a->jobs > 0 ? a->jobs : static_cast<int>(std::thread::hardware_concurrency());
    std::vector<batch::TakeResult> results;
    int ranks = 1;
#ifdef TRAJEX_HAS_MPI
    if (batch::launchedWithSeveralRanks()) {
      a->options.ikThreads = a->jobs > 0 ? a->jobs : 1;
      batch::MpiOutcome outcome = batch::runMpi(jobs, a->options, a->output, a->resume);
      if (!outcome.root) return 0;
      results = std::move(outcome.results);
      ranks = outcome.ranks;
    } else
#endif
    {
      // Takes in parallel; each take's IK runs on the thread that holds it.
      a->options.ikThreads = 1;
      results = batch::runLocal(jobs, a->options, a->output, a->resume, threads);
    }
    batch::writeSummary(a->output, a->options, results);
    int failed = 0, reused = 0;
    for (const auto& r : results) {
      failed += !r.ok;
      reused += r.reused;
      if (!r.ok) fmt::print(stderr, "failed: {}: {}\n", r.take, r.error);
    }
    fmt::print("{} takes ({} failed, {} kept from an earlier run) with {}; summary in {}\n",
               results.size(), failed, reused,
               ranks > 1 ? fmt::format("{} MPI ranks", ranks) : fmt::format("{} threads", threads),
               (std::filesystem::path(a->output) / "summary.csv").string());
    return failed > 0 ? 1 : 0;
  };
}

}  // namespace trajex::cli
