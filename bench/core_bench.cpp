// Reader and kinematics throughput: BVH and AMC parsing in MB/s, forward kinematics in
// joint-frames/s, the memory a loaded clip costs relative to its decoded channel values, and
// the positions writers (CSV against the NumPy array) on CMU 86_01.
//
// Goals (one core): BVH parse >= 300 MB/s, AMC parse >= 200 MB/s, FK >= 20 M joint-frames/s,
// a clip <= ~2x its decoded size; glTF export of CMU 86_01 (4,579 frames, 31 joints) well
// under 0.2 s (scripts/bench also times the whole `trajex convert 86_01.amc -o x.glb`); the
// NumPy array made at least 5x faster than the CSV (the whole `trajex positions` process is
// timed against each other in scripts/bench).

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "trajex/core/io/asf_amc.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/io/gltf.h"
#include "trajex/core/io/positions_csv.h"
#include "trajex/core/io/positions_npy.h"
#include "trajex/core/kinematics.h"

namespace fs = std::filesystem;
using namespace trajex::core;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string dataDir() {
  if (const char* env = std::getenv("TRAJEX_DATA_DIR")) return env;
  return TRAJEX_DEFAULT_DATA_DIR;
}

// A long BVH made from the bundled walk: its hierarchy, then `frames` frame lines that cycle
// through the walk's frames.
const std::string& syntheticBvh(int frames) {
  static std::map<int, std::string> cache;
  auto it = cache.find(frames);
  if (it != cache.end()) return it->second;
  const io::Take walk = io::readBvh(TRAJEX_DEMO_CLIP);
  const std::string full = io::formatBvh(walk.skeleton, walk.motion);
  std::string text = full.substr(0, full.find("MOTION"));
  text += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.0083333\n";
  const std::string body = full.substr(full.find('\n', full.find("Frame Time:")) + 1);
  std::vector<std::string> lines;
  std::istringstream in(body);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  for (int f = 0; f < frames; ++f) (text += lines[f % lines.size()]) += '\n';
  return cache[frames] = std::move(text);
}

// Memory of a loaded clip relative to its channel values as doubles, and relative to its
// decoded form (a quaternion per joint-frame plus the animated translations).
void reportMemory(benchmark::State& state, const Skeleton& s, const Motion& m) {
  const double channels = static_cast<double>(m.frameCount()) * s.channelCount() * sizeof(double);
  int translated = 0;
  for (int j = 0; j < s.jointCount(); ++j) translated += m.hasAnimatedTranslation(j);
  const double decoded = static_cast<double>(m.frameCount()) *
                         (4.0 * s.jointCount() + 3.0 * translated) * sizeof(double);
  state.counters["memory_x_channels"] = static_cast<double>(m.memoryBytes()) / channels;
  state.counters["memory_x_decoded"] = static_cast<double>(m.memoryBytes()) / decoded;
}

void BM_BvhParseSynthetic(benchmark::State& state) {
  const std::string& text = syntheticBvh(static_cast<int>(state.range(0)));
  io::Take take;
  for (auto _ : state) {
    take = io::parseBvh(text, "synthetic.bvh");
    benchmark::DoNotOptimize(take.motion.channels().data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
  reportMemory(state, take.skeleton, take.motion);
}
BENCHMARK(BM_BvhParseSynthetic)->Arg(100000)->Unit(benchmark::kMillisecond);

// The decoding half of reading: raw channels to quaternions (three sine/cosine pairs per
// joint-frame), per joint-frame of the long synthetic clip.
void BM_DecodeChannels(benchmark::State& state) {
  const io::Take take = io::parseBvh(syntheticBvh(100000), "synthetic.bvh");
  for (auto _ : state) {
    Motion m = Motion::fromChannels(take.skeleton, take.motion.frameTime(), take.motion.channels());
    benchmark::DoNotOptimize(m.localRotations(0).data());
  }
  state.counters["joint_frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * take.skeleton.jointCount() *
                             take.motion.frameCount(),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DecodeChannels)->Unit(benchmark::kMillisecond);

void BM_BvhParseRealFiles(benchmark::State& state) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const char* sub : {"bvh/cmu-cgspeed", "bvh/cmu-other", "bvh/bandai-namco"}) {
    const fs::path dir = fs::path(dataDir()) / sub;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".bvh") files.emplace_back(e.path().string(), slurp(e.path()));
  }
  if (files.empty()) {
    state.SkipWithError("real BVH files not found (set TRAJEX_DATA_DIR)");
    return;
  }
  std::size_t bytes = 0;
  for (auto& f : files) bytes += f.second.size();
  for (auto _ : state)
    for (auto& [name, text] : files)
      benchmark::DoNotOptimize(io::parseBvh(text, name).motion.frameCount());
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
  state.counters["files"] = static_cast<double>(files.size());
}
BENCHMARK(BM_BvhParseRealFiles)->Unit(benchmark::kMillisecond);

void BM_AmcParse(benchmark::State& state) {
  const fs::path asf = fs::path(dataDir()) / "asf-amc/86/86.asf";
  const fs::path amc = fs::path(dataDir()) / "asf-amc/86/86_01.amc";
  if (!fs::exists(asf) || !fs::exists(amc)) {
    state.SkipWithError("CMU 86_01 not found (set TRAJEX_DATA_DIR)");
    return;
  }
  const Skeleton skeleton = io::readAsf(asf.string());
  const std::string text = slurp(amc);
  Motion motion;
  for (auto _ : state) {
    motion = io::parseAmc(text, amc.string(), skeleton);
    benchmark::DoNotOptimize(motion.channels().data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
  reportMemory(state, skeleton, motion);
}
BENCHMARK(BM_AmcParse)->Unit(benchmark::kMillisecond);

void BM_ForwardKinematics(benchmark::State& state) {
  const io::Take take =
      io::parseBvh(syntheticBvh(static_cast<int>(state.range(0))), "synthetic.bvh");
  for (auto _ : state) {
    const Trajectories p = jointPositions(take.skeleton, take.motion);
    benchmark::DoNotOptimize(p.data().data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * take.skeleton.jointCount() *
                          take.motion.frameCount());
  state.counters["joint_frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * take.skeleton.jointCount() *
                             take.motion.frameCount(),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ForwardKinematics)->Arg(100000)->Unit(benchmark::kMillisecond);

// The glTF file of CMU 86_01 made in memory (the model, tinygltf's JSON and container), .glb and
// .gltf (base64 data URI); what `trajex convert` adds is loading the take and writing the file.
void BM_GltfExport86_01(benchmark::State& state) {
  const fs::path asf = fs::path(dataDir()) / "asf-amc/86/86.asf";
  const fs::path amc = fs::path(dataDir()) / "asf-amc/86/86_01.amc";
  if (!fs::exists(asf) || !fs::exists(amc)) {
    state.SkipWithError("CMU 86_01 not found (set TRAJEX_DATA_DIR)");
    return;
  }
  const io::Take take = io::readAsfAmc(asf.string(), amc.string());
  const io::GltfCharacter character{"86_01", &take.skeleton, &take.motion};
  const auto container = state.range(0) ? io::GltfContainer::Json : io::GltfContainer::Binary;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string file = io::formatGltf({{&character, 1}, "86_01"}, container);
    bytes = file.size();
    benchmark::DoNotOptimize(file.data());
  }
  state.SetLabel(state.range(0) ? ".gltf" : ".glb");
  state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_GltfExport86_01)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The positions of CMU 86_01 (4,579 frames x 31 joints), made once.
const Trajectories* positions86(benchmark::State& state, std::vector<std::string>& names) {
  static const Trajectories* cached = nullptr;
  static std::vector<std::string> cachedNames;
  const fs::path asf = fs::path(dataDir()) / "asf-amc/86/86.asf";
  const fs::path amc = fs::path(dataDir()) / "asf-amc/86/86_01.amc";
  if (!fs::exists(asf) || !fs::exists(amc)) {
    state.SkipWithError("CMU 86_01 not found (set TRAJEX_DATA_DIR)");
    return nullptr;
  }
  if (!cached) {
    const Skeleton skeleton = io::readAsf(asf.string());
    const Motion motion = io::parseAmc(slurp(amc), amc.string(), skeleton);
    cached = new Trajectories(jointPositions(skeleton, motion));
    for (int j = 0; j < skeleton.jointCount(); ++j) cachedNames.push_back(skeleton.name(j));
  }
  names = cachedNames;
  return cached;
}

// The text or bytes of the file, in memory (the write itself is one call either way).
void BM_PositionsCsv86_01(benchmark::State& state) {
  std::vector<std::string> names;
  const Trajectories* p = positions86(state, names);
  if (!p) return;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = io::formatPositionsCsv(names, *p, 1.0 / 120);
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
}
BENCHMARK(BM_PositionsCsv86_01)->Unit(benchmark::kMillisecond);

void BM_PositionsNpy86_01(benchmark::State& state) {
  std::vector<std::string> names;
  const Trajectories* p = positions86(state, names);
  if (!p) return;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string file = io::formatPositionsNpy(*p);
    bytes = file.size();
    benchmark::DoNotOptimize(file.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
}
BENCHMARK(BM_PositionsNpy86_01)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
