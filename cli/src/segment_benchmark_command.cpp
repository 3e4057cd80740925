#include <fmt/core.h>

#include <filesystem>
#include <system_error>

#include "commands.h"
#include "common.h"
#include "trajex/core/error.h"
#include "trajex/ops/segment_benchmark.h"

namespace trajex::cli {

namespace {
struct BenchmarkArgs {
  ops::BenchmarkBuildRequest request;
};

// The bundled walk: installed beside the program (PREFIX/share/trajex/demo/walk.bvh for
// PREFIX/bin/trajex), or in the source tree the program was built from.
std::string bundledWalk() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share/trajex/demo/walk.bvh";
    if (fs::is_regular_file(installed, ec)) return installed.string();
  }
  const fs::path source = fs::path(TRAJEX_SOURCE_DATA_DIR) / "demo/walk.bvh";
  if (fs::is_regular_file(source, ec)) return source.string();
  return "";
}
}  // namespace

Action addSegmentBenchmarkCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "segment-benchmark",
      "Make a labelled segmentation benchmark (joined and steady takes) from the real takes");
  auto a = std::make_shared<BenchmarkArgs>();
  cmd->add_option("--data", a->request.dataDir,
                  "The real takes: a folder with asf-amc/, bvh/ and segmentation/")
      ->required();
  cmd->add_option("-o,--output", a->request.folder, "The benchmark folder to create (new or empty)")
      ->required();
  cmd->add_option("--seed", a->request.seed, "Seed of the draws (same seed, same files)")
      ->capture_default_str();
  cmd->add_option("--demo-walk", a->request.demoWalk,
                  "The bundled walk, a steady take (default: the installed data/demo/walk.bvh)");
  return [a] {
    ops::BenchmarkBuildRequest request = a->request;
    if (request.demoWalk.empty()) request.demoWalk = bundledWalk();
    if (request.demoWalk.empty())
      throw core::InputError("--demo-walk", 0,
                             "the bundled walk (data/demo/walk.bvh) was not found; give its path");
    const ops::BenchmarkBuildReport r = ops::buildSegmentBenchmark(request);
    fmt::print("wrote {}: {} joined takes ({:.2f} min), {} steady takes ({:.2f} min), seed {}\n",
               r.folder, r.joined, r.joinedS / 60, r.steady, r.steadyS / 60, request.seed);
    fmt::print("{:<11} {:>11} {:>11} {:>11} {:>11}\n", "family", "joined tune", "joined test",
               "steady tune", "steady test");
    for (const auto& [name, c] : r.families)
      fmt::print("{:<11} {:>11} {:>11} {:>11} {:>11}\n", name, c.joined[0], c.joined[1],
                 c.steady[0], c.steady[1]);
    return 0;
  };
}

}  // namespace trajex::cli
