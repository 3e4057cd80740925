// trajex batch over a generated library (200 takes of up to 2 s at 120 fps, from the real takes
// in ../shared): takes per second for the positions and exaggerate operations with 1 and 2
// threads and with 2 MPI worker ranks (mpirun -np 3: rank 0 only hands out work), the peak
// memory of a process, and from those a projection for the 2,605 takes of the CMU library.

#include <benchmark/benchmark.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "motion_library.h"
#include "trajex/core/io/reader.h"

namespace fs = std::filesystem;

namespace {

const std::string& dataDir() {
  static const std::string d =
      std::getenv("TRAJEX_DATA_DIR") ? std::getenv("TRAJEX_DATA_DIR") : TRAJEX_DEFAULT_DATA_DIR;
  return d;
}

const trajex::test::MotionLibrary* library() {
  static std::unique_ptr<trajex::test::MotionLibrary> lib = [] {
    std::unique_ptr<trajex::test::MotionLibrary> l;
    if (!fs::exists(dataDir() + "/asf-amc/02/02_01.amc")) return l;
    const fs::path root = fs::temp_directory_path() / "trajex_batch_bench";
    fs::remove_all(root);
    l = std::make_unique<trajex::test::MotionLibrary>(
        trajex::test::makeMotionLibrary(dataDir(), (root / "library").string(), 200, 0, 240));
    return l;
  }();
  return lib.get();
}

// Largest resident set of the processes whose /usr/bin/time reports are in `dir`, in MB.
double peakMegabytes(const fs::path& dir) {
  double peak = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::ifstream in(e.path());
    double kb = 0;
    if (in >> kb) peak = std::max(peak, kb / 1024);
  }
  return peak;
}

void runBatch(benchmark::State& state, const std::string& op, int threads, int ranks) {
  const auto* lib = library();
  if (!lib) {
    state.SkipWithError("real takes not found (set TRAJEX_DATA_DIR)");
    return;
  }
  const fs::path out = fs::temp_directory_path() / "trajex_batch_bench" / "out";
  const fs::path rss = fs::temp_directory_path() / "trajex_batch_bench" / "rss";
  for (auto _ : state) {
    fs::remove_all(out);
    fs::remove_all(rss);
    fs::create_directories(rss);
    std::string command = "/usr/bin/time -f %M -o " + (rss / "rank").string() + ".$$ " +
                          TRAJEX_CLI + " batch --manifest " + lib->manifest + " --op " + op +
                          " -o " + out.string() + " --jobs " + std::to_string(threads);
    if (ranks > 0)
      command = std::string(TRAJEX_MPIRUN) + " --allow-run-as-root --oversubscribe -np " +
                std::to_string(ranks + 1) + " sh -c 'exec " + command + "'";
    command += " >/dev/null 2>&1";
    const auto start = std::chrono::steady_clock::now();
    const int status = std::system(command.c_str());
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      state.SkipWithError(("batch failed: " + command).c_str());
      return;
    }
    state.SetIterationTime(seconds);
  }
  const double takes = static_cast<double>(lib->takes.size());
  state.counters["takes_per_s"] = benchmark::Counter(
      takes * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["peak_MB_per_process"] = peakMegabytes(rss);
}

// Named runBatch/Positions1Thread and so on in the output.
BENCHMARK_CAPTURE(runBatch, Positions1Thread, "positions", 1, 0)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(runBatch, Positions2Threads, "positions", 2, 0)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(runBatch, Exaggerate1Thread, "exaggerate", 1, 0)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(runBatch, Exaggerate2Threads, "exaggerate", 2, 0)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
#ifdef TRAJEX_MPIRUN
BENCHMARK_CAPTURE(runBatch, Positions2Ranks, "positions", 1, 2)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(runBatch, Exaggerate2Ranks, "exaggerate", 1, 2)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
#endif

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  // The projection's scale: the mean length of the CMU takes in ../shared against the library's.
  if (const auto* lib = library()) {
    double cmuFrames = 0;
    int n = 0;
    for (const char* t : {"02/02_01", "02/02_03", "02/02_04", "02/02_05", "86/86_01", "86/86_09"}) {
      const std::string amc = dataDir() + "/asf-amc/" + t + ".amc";
      if (!fs::exists(amc)) continue;
      cmuFrames += trajex::core::io::readTake(amc).motion.frameCount();
      ++n;
    }
    std::printf(
        "library: %zu takes of at most 240 frames; CMU takes in ../shared average %.0f "
        "frames (scale the takes/s above by 240 / that for a CMU-sized take)\n",
        lib->takes.size(), n ? cmuFrames / n : 0.0);
    fs::remove_all(fs::temp_directory_path() / "trajex_batch_bench");
  }
}
