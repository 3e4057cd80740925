#include "trajex/ops/segment_benchmark.h"

#include <fmt/core.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <map>
#include <random>
#include <span>
#include <sstream>
#include <stdexcept>

#include "trajex/core/error.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/io/text_file.h"
#include "trajex/core/motion_join.h"
#include "trajex/ops/load.h"
#include "trajex/ops/report_json.h"
#include "trajex/ops/segment.h"

namespace trajex::ops {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Numbers from the engine's raw 32-bit output, so a seed gives the same takes everywhere.
class Draw {
 public:
  explicit Draw(std::uint32_t seed) : engine_(seed) {}
  // Uniform on [lo, hi] by rejection: values past the last whole multiple of the range are
  // drawn again, so no value is more likely than another.
  int between(int lo, int hi) {
    const std::uint64_t range = static_cast<std::uint64_t>(hi - lo) + 1;
    const std::uint64_t span = std::uint64_t{1} << 32;
    const std::uint64_t limit = span - span % range;
    std::uint64_t x = 0;
    do {
      x = static_cast<std::uint64_t>(engine_()) & 0xffffffffu;
    } while (x >= limit);
    return lo + static_cast<int>(x % range);
  }

 private:
  std::mt19937 engine_;
};

// A take read from the data folder, on the BVH layout every benchmark file is written in.
struct Source {
  std::string file;  // relative to the data folder, as benchmark.json names it
  std::string trial;
  core::io::Take take;
};

// What a piece may be cut from: a fixed frame range of a source, or a random window of it.
struct Candidate {
  int source = 0;
  std::string label;
  int first = 0, last = 0;                // 0-based, inclusive
  double windowMinS = 0, windowMaxS = 0;  // 0: the whole range
};

struct Family {
  std::string name;
  std::vector<Source> sources;
  std::vector<Candidate> candidates;
  int joinedTakes = 0;
};

struct Piece {
  int source = 0;
  std::string label;
  int first = 0, last = 0;
};

struct LabelRow {
  std::string trial, label;
  int start = 0, end = 0;  // 1-based, inclusive
};

std::vector<LabelRow> readLabelRows(const std::string& path) {
  const std::string text = core::io::readTextFile(path, core::io::kMaxSidecarBytes, "a label file");
  std::vector<LabelRow> rows;
  std::istringstream in(text);
  std::string line;
  long number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1 || line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) f.push_back(cell);
    if (f.size() < 5)
      throw core::InputError(path, number, "expected trial,segment,label,start,end");
    try {
      rows.push_back({f[0], f[2], std::stoi(f[3]), std::stoi(f[4])});
    } catch (const std::exception&) {
      throw core::InputError(path, number, "expected whole frame numbers");
    }
  }
  return rows;
}

Source loadSource(const std::string& dataDir, const std::string& file, const std::string& asf,
                  const std::string& trial) {
  LoadRequest r;
  r.file = (fs::path(dataDir) / file).string();
  if (!asf.empty()) r.skeleton = (fs::path(dataDir) / asf).string();
  return {file, trial, core::io::toBvh(load(r))};
}

// Pieces of one family are joined on one skeleton: the same joints, channels and, where no
// channel moves them, the same offsets (otherwise a piece would change its bone lengths).
void checkSameSkeleton(const Family& family) {
  const core::Skeleton& a = family.sources.front().take.skeleton;
  for (const Source& s : family.sources) {
    const core::Skeleton& b = s.take.skeleton;
    bool same = a.jointCount() == b.jointCount() && a.channelCount() == b.channelCount();
    for (int j = 0; same && j < a.jointCount(); ++j)
      same = a.name(j) == b.name(j) && a.parent(j) == b.parent(j) &&
             a.joint(j).channels == b.joint(j).channels &&
             (a.hasAnimatedTranslation(j) || (a.joint(j).offset - b.joint(j).offset).norm() <=
                                                 1e-9 * (1 + a.joint(j).offset.norm()));
    if (!same)
      throw core::InputError(s.take.motionPath, 0,
                             "is not on the skeleton of " + family.sources.front().file +
                                 ": pieces of different skeletons cannot be joined");
  }
}

Piece makePiece(const Family& family, const Candidate& c, Draw& draw) {
  Piece p{c.source, c.label, c.first, c.last};
  if (c.windowMaxS > 0) {
    const double fps = family.sources[c.source].take.motion.fps();
    const int available = c.last - c.first + 1;
    const int lo = std::min(available, static_cast<int>(std::lround(c.windowMinS * fps)));
    const int hi = std::min(available, static_cast<int>(std::lround(c.windowMaxS * fps)));
    const int length = draw.between(lo, hi);
    p.first = draw.between(c.first, c.last - length + 1);
    p.last = p.first + length - 1;
  }
  return p;
}

// 3–6 pieces, never two of one label side by side; a candidate is used once in a take while
// others of another label are left.
std::vector<Piece> choosePieces(const Family& family, Draw& draw) {
  const int count = draw.between(3, 6);
  std::vector<Piece> pieces;
  std::vector<char> used(family.candidates.size(), 0);
  std::string previous;
  for (int i = 0; i < count; ++i) {
    std::vector<std::size_t> fresh, any;
    for (std::size_t c = 0; c < family.candidates.size(); ++c) {
      if (family.candidates[c].label == previous) continue;
      any.push_back(c);
      if (!used[c]) fresh.push_back(c);
    }
    const std::vector<std::size_t>& from = fresh.empty() ? any : fresh;
    const std::size_t c =
        from[static_cast<std::size_t>(draw.between(0, static_cast<int>(from.size()) - 1))];
    used[c] = 1;
    previous = family.candidates[c].label;
    pieces.push_back(makePiece(family, family.candidates[c], draw));
  }
  return pieces;
}

std::string sourceNote(const Source& s, const Piece& p) {
  return fmt::format("{} frames {}-{}", s.trial, p.first + 1, p.last + 1);
}

struct TakeOut {
  json entry;
  std::string labels;  // its rows of labels.csv
};

std::string labelRow(const std::string& trial, int segment, const std::string& label, int start,
                     int end, int lo, int mid, int hi, const std::string& notes) {
  return fmt::format("{},{},{},{},{},{},{},{},{},{}\n", trial, segment, label, start, end,
                     end - start + 1, lo, mid, hi, notes);
}

const char* halfName(int half) {
  return half == 0 ? "tune" : "test";
}

void countTake(BenchmarkBuildReport& report, const std::string& family, bool joined, int half,
               double seconds) {
  BenchmarkFamilyCount& c = report.families[family];
  if (joined) {
    ++c.joined[half];
    c.joinedS += seconds;
    ++report.joined;
    report.joinedS += seconds;
  } else {
    ++c.steady[half];
    c.steadyS += seconds;
    ++report.steady;
    report.steadyS += seconds;
  }
}

// The longest step of the root (in 3D) within frames [from, to] of a motion.
double longestRootStep(const core::Motion& m, int root, int from, int to) {
  double longest = 0;
  for (int f = std::max(from, 0); f < std::min(to, m.frameCount() - 1); ++f)
    longest =
        std::max(longest, (m.localTranslation(root, f + 1) - m.localTranslation(root, f)).norm());
  return longest;
}

// A fade closes the height difference of its two pieces (each keeps the height it was captured
// at) within its length; a short fade between pieces at different heights would move the root
// faster than either piece does. Such a draw is drawn again.
bool rootIsContinuous(const core::JoinedMotion& joined, std::span<const core::Motion> pieces,
                      std::span<const int> fades, int root) {
  constexpr double kLongestStepRatio = 1.4;  // the tests allow 1.5
  for (std::size_t k = 0; k < fades.size(); ++k) {
    const double own =
        std::max(longestRootStep(pieces[k], root, 0, pieces[k].frameCount() - 1),
                 longestRootStep(pieces[k + 1], root, 0, pieces[k + 1].frameCount() - 1));
    const int first = joined.pieceFirst[k + 1];
    if (longestRootStep(joined.motion, root, first - 1, first + fades[k]) > kLongestStepRatio * own)
      return false;
  }
  return true;
}

TakeOut joinedTake(const Family& family, const std::string& name, int half, Draw& draw,
                   const std::string& folder) {
  const core::io::Take& base = family.sources.front().take;
  const int root = base.skeleton.roots().front();
  const double fps = base.motion.fps();
  // Cross-fades of 0.1–0.5 s, in whole frames within that range.
  const int fadeLo = static_cast<int>(std::ceil(0.1 * fps - 1e-9));
  const int fadeHi = static_cast<int>(std::floor(0.5 * fps + 1e-9));
  constexpr int kAttempts = 1000;
  std::vector<Piece> chosen;
  std::vector<int> fades;
  core::JoinedMotion joined;
  for (int attempt = 0;; ++attempt) {
    if (attempt == kAttempts)
      throw std::logic_error("no draw of " + family.name + " pieces joins without a root jump");
    chosen = choosePieces(family, draw);
    std::vector<core::Motion> motions;
    fades.clear();
    for (std::size_t k = 0; k < chosen.size(); ++k) {
      const Piece& p = chosen[k];
      motions.push_back(family.sources[p.source].take.motion.slice(p.first, p.last - p.first + 1));
      if (k > 0) fades.push_back(draw.between(fadeLo, fadeHi));
    }
    joined = core::joinMotions(base.skeleton, motions, fades);
    if (rootIsContinuous(joined, motions, fades, root)) break;
  }
  const std::string file = name + ".bvh";
  core::io::writeBvh((fs::path(folder) / file).string(), base.skeleton, joined.motion);

  const int frames = joined.motion.frameCount();
  json pieces = json::array(), crossfades = json::array();
  std::string rows;
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    const Piece& p = chosen[k];
    const Source& s = family.sources[p.source];
    const int first = joined.pieceFirst[k];
    const core::JoinAlignment& a = joined.alignments[k];
    pieces.push_back({{"source", s.file},
                      {"source_first_frame", p.first},
                      {"source_last_frame", p.last},
                      {"label", p.label},
                      {"first_frame", first},
                      {"last_frame", first + (p.last - p.first)},
                      {"yaw_rad", a.yaw},
                      {"translation", {a.translation.x(), a.translation.y(), a.translation.z()}}});
    const int start = k == 0 ? 1 : joined.joinFrames[k - 1] + 2;
    if (k + 1 < chosen.size()) {
      const int n = fades[k];
      const int fadeFirst = joined.pieceFirst[k + 1];
      const int cut = joined.joinFrames[k];
      crossfades.push_back({{"frames", n},
                            {"seconds", n / fps},
                            {"first_frame", fadeFirst},
                            {"last_frame", fadeFirst + n - 1},
                            {"join_frame", cut}});
      // The window a cut may fall in is the fade (1-based, like the label file's).
      rows += labelRow(name, static_cast<int>(k) + 1, p.label, start, cut + 1, fadeFirst + 1,
                       cut + 1, fadeFirst + n, sourceNote(s, p));
    } else {
      rows += labelRow(name, static_cast<int>(k) + 1, p.label, start, frames, frames, frames,
                       frames, sourceNote(s, p));
    }
  }
  json entry = {{"name", name},
                {"file", file},
                {"kind", "joined"},
                {"family", family.name},
                {"half", halfName(half)},
                {"fps", fps},
                {"frames", frames},
                {"duration_s", frames / fps},
                {"pieces", pieces},
                {"crossfades", crossfades},
                {"join_frames", joined.joinFrames}};
  return {std::move(entry), std::move(rows)};
}

TakeOut steadyTake(const std::string& familyName, const Source& s, const std::string& label,
                   int first, int last, const std::string& name, int half,
                   const std::string& folder) {
  const core::io::Take& t = s.take;
  const std::string file = name + ".bvh";
  core::io::writeBvh((fs::path(folder) / file).string(), t.skeleton,
                     t.motion.slice(first, last - first + 1));
  const int frames = last - first + 1;
  const double fps = t.motion.fps();
  json pieces = json::array();
  pieces.push_back({{"source", s.file},
                    {"source_first_frame", first},
                    {"source_last_frame", last},
                    {"label", label},
                    {"first_frame", 0},
                    {"last_frame", frames - 1},
                    {"yaw_rad", 0.0},
                    {"translation", {0.0, 0.0, 0.0}}});
  json entry = {{"name", name},
                {"file", file},
                {"kind", "steady"},
                {"family", familyName},
                {"half", halfName(half)},
                {"fps", fps},
                {"frames", frames},
                {"duration_s", frames / fps},
                {"pieces", pieces},
                {"crossfades", json::array()},
                {"join_frames", json::array()}};
  return {std::move(entry), labelRow(name, 1, label, 1, frames, frames, frames, frames,
                                     sourceNote(s, {0, label, first, last}))};
}

void prepareFolder(const std::string& folder) {
  std::error_code ec;
  if (fs::exists(folder, ec)) {
    if (!fs::is_directory(folder, ec))
      throw core::InputError(folder, 0, "exists and is not a folder");
    if (!fs::is_empty(folder, ec))
      throw core::InputError(folder, 0,
                             "exists and is not empty; the benchmark is written to a new or "
                             "empty folder");
    return;
  }
  fs::create_directories(folder, ec);
  if (ec) throw core::InputError(folder, 0, "cannot create the folder: " + ec.message());
}

}  // namespace

BenchmarkBuildReport buildSegmentBenchmark(const BenchmarkBuildRequest& request) {
  const std::string& data = request.dataDir;
  if (data.empty() || !fs::is_directory(data))
    throw core::InputError(data.empty() ? "--data" : data, 0,
                           "expected the folder of real takes (asf-amc/, bvh/, segmentation/)");
  prepareFolder(request.folder);

  // Subject 86: the two takes cut at their labels. A piece is one activity, but the labels fold
  // 86_09's sitting down into look_around and its standing up into stand_and_clap: the root
  // drops 2.9 u over frames 1064–1232 and rises again over 2838–2962 (0-based; 15.8 u seated,
  // 18.6 u standing). Those two pieces begin once the body has settled.
  struct Settled {
    const char* trial;
    const char* label;
    int first;  // 0-based
  };
  static constexpr Settled kSettled[] = {{"86_09", "look_around", 1233},
                                         {"86_09", "stand_and_clap", 2963}};
  Family cmu86{"cmu86", {}, {}, 10};
  const std::string labelsPath = (fs::path(data) / "segmentation/cmu86_segments.csv").string();
  const std::vector<LabelRow> labels = readLabelRows(labelsPath);
  for (const char* trial : {"86_01", "86_09"}) {
    const int source = static_cast<int>(cmu86.sources.size());
    cmu86.sources.push_back(
        loadSource(data, fmt::format("asf-amc/86/{}.amc", trial), "asf-amc/86/86.asf", trial));
    const int frames = cmu86.sources.back().take.motion.frameCount();
    for (const LabelRow& r : labels) {
      if (r.trial != trial) continue;
      if (r.start < 1 || r.end > frames || r.start > r.end)
        throw core::InputError(labelsPath, 0,
                               fmt::format("{} segment {}-{} is outside its {} frames", trial,
                                           r.start, r.end, frames));
      int first = r.start - 1;
      for (const Settled& s : kSettled)
        if (r.trial == s.trial && r.label == s.label) first = std::max(first, s.first);
      cmu86.candidates.push_back({source, r.label, first, r.end - 1, 0, 0});
    }
  }
  if (cmu86.candidates.size() < 2)
    throw core::InputError(labelsPath, 0, "expected the labels of 86_01 and 86_09");

  // Subject 02: walk and run whole, the jump of "jump, balance", and 3–6 s of the 15 s punch.
  // 02_04 lands at frame 180, crouches and is back at its standing height (17.9 u) by 288; from
  // there it stands and shifts its feet (the balance): its jump is frames 0–287. The punch take
  // ends standing up from the guard (the root rises from 14.8 to 17.7 u after frame 1600): its
  // punches are frames 0–1599.
  Family cmu02{"cmu02", {}, {}, 6};
  struct Take02 {
    const char* trial;
    const char* label;
    int end;  // one past the activity's last frame (0: the take's end)
    double windowMinS, windowMaxS;
  };
  for (const Take02& t :
       {Take02{"02_01", "walk", 0, 0, 0}, Take02{"02_03", "run", 0, 0, 0},
        Take02{"02_04", "jump", 288, 0, 0}, Take02{"02_05", "punch", 1600, 3, 6}}) {
    const int source = static_cast<int>(cmu02.sources.size());
    cmu02.sources.push_back(
        loadSource(data, fmt::format("asf-amc/02/{}.amc", t.trial), "asf-amc/02/02.asf", t.trial));
    const int frames = cmu02.sources.back().take.motion.frameCount();
    const int last = (t.end > 0 ? std::min(frames, t.end) : frames) - 1;
    cmu02.candidates.push_back({source, t.label, 0, last, t.windowMinS, t.windowMaxS});
  }

  // cgspeed subject 131 and Bandai Namco: windows of 2–4 s, so a take can come back to an
  // activity (walk, hop, walk) with other frames of it. "Start Walk Stop" begins and ends
  // standing, and between its first steps and its walk the body drops into a deep lunge (the
  // root falls from 14.9 to 8.8 u over frames 330–380 and is back at 15.5 u by 460): the lunge
  // is a piece of its own, frames 330–460 whole, and the walk's windows come from frames 460–800,
  // where the root travels faster than 5 u/s (0.28 m/s, over a quarter second). "Start Hop Stop"
  // is steps around one hop (the only flight, both toes off the floor, is frames 799–823, 9.8 u
  // = 55 cm up): its piece is that hop with its take-off and landing, frames 720–900, whole.
  Family cgspeed{"cgspeed131", {}, {}, 4};
  struct Activity {
    const char* trial;
    const char* label;
    int first, last;                // 0-based
    double windowMinS, windowMaxS;  // 0: the range whole
  };
  std::map<std::string, int> cgspeedSource;
  for (const Activity& a :
       {Activity{"131_01", "walk", 460, 800, 2.0, 4.0}, Activity{"131_01", "lunge", 330, 460, 0, 0},
        Activity{"131_03", "hop", 720, 900, 0, 0}}) {
    if (!cgspeedSource.count(a.trial)) {
      cgspeedSource[a.trial] = static_cast<int>(cgspeed.sources.size());
      cgspeed.sources.push_back(
          loadSource(data, fmt::format("bvh/cmu-cgspeed/{}.bvh", a.trial), "", a.trial));
    }
    const int source = cgspeedSource[a.trial];
    const int frames = cgspeed.sources[static_cast<std::size_t>(source)].take.motion.frameCount();
    const int last = std::min(a.last, frames - 1);
    cgspeed.candidates.push_back(
        {source, a.label, std::min(a.first, last), last, a.windowMinS, a.windowMaxS});
  }
  // Bandai's walks differ in style, not activity: both are `walk`, so they are never joined to
  // each other and a take alternates walking and punching.
  Family bandai{"bandai", {}, {}, 4};
  for (const auto& [trial, label] : {std::pair<const char*, const char*>{"walk_normal", "walk"},
                                     {"walk_childish", "walk"},
                                     {"punch_normal", "punch"}}) {
    const int source = static_cast<int>(bandai.sources.size());
    bandai.sources.push_back(
        loadSource(data, fmt::format("bvh/bandai-namco/dataset-1_{}_001.bvh", trial), "", trial));
    bandai.candidates.push_back(
        {source, label, 0, bandai.sources.back().take.motion.frameCount() - 1, 2.0, 4.0});
  }

  std::vector<const Family*> families = {&cmu86, &cmu02, &cgspeed, &bandai};
  for (const Family* f : families) checkSameSkeleton(*f);

  Draw draw(request.seed);
  BenchmarkBuildReport report;
  report.folder = request.folder;
  json takes = json::array();
  std::string labelsCsv =
      "trial,segment,label,start_frame,end_frame,length_frames,cut_window_lo,cut_window_mid,"
      "cut_window_hi,notes\n";
  auto add = [&](TakeOut out) {
    labelsCsv += out.labels;
    takes.push_back(std::move(out.entry));
  };
  int index = 0;
  for (const Family* f : families)
    for (int i = 0; i < f->joinedTakes; ++i) {
      const int half = i % 2;
      TakeOut out =
          joinedTake(*f, fmt::format("joined_{:02}", index++), half, draw, request.folder);
      countTake(report, f->name, true, half, out.entry["duration_s"].get<double>());
      add(std::move(out));
    }

  // Steady takes: one activity each, cut nowhere.
  index = 0;
  int steadyInFamily = 0;
  std::string currentFamily;
  auto steady = [&](const std::string& family, const Source& s, const std::string& label, int first,
                    int last) {
    if (family != currentFamily) {
      currentFamily = family;
      steadyInFamily = 0;
    }
    const int half = steadyInFamily++ % 2;
    TakeOut out = steadyTake(family, s, label, first, last, fmt::format("steady_{:02}", index++),
                             half, request.folder);
    countTake(report, family, false, half, out.entry["duration_s"].get<double>());
    add(std::move(out));
  };
  Source demo{"", "demo_walk", core::io::toBvh(load(LoadRequest{request.demoWalk, "", 120}))};
  demo.file = fs::path(request.demoWalk).filename().string();
  steady("demo", demo, "walk", 0, demo.take.motion.frameCount() - 1);
  for (int s : {0, 1}) {
    const Source& src = bandai.sources[static_cast<std::size_t>(s)];
    steady("bandai", src, "walk", 0, src.take.motion.frameCount() - 1);
  }
  for (int s : {0, 1, 3}) {
    const Candidate& c = cmu02.candidates[static_cast<std::size_t>(s)];
    steady("cmu02", cmu02.sources[static_cast<std::size_t>(s)], c.label, c.first, c.last);
  }
  for (const Candidate& c : cmu86.candidates) {
    const Source& src = cmu86.sources[static_cast<std::size_t>(c.source)];
    if (c.last - c.first + 1 >= std::lround(4.0 * src.take.motion.fps()))
      steady("cmu86", src, c.label, c.first, c.last);
  }

  const json doc = {{"benchmark", "trajex segmentation benchmark"},
                    {"version", 1},
                    {"seed", request.seed},
                    {"labels", "labels.csv"},
                    {"frames_are_zero_based", true},
                    {"takes", takes}};
  core::io::writeFileAtomically((fs::path(request.folder) / "labels.csv").string(), labelsCsv);
  core::io::writeFileAtomically((fs::path(request.folder) / "benchmark.json").string(), dump(doc));
  return report;
}

void CutScore::add(const segmentation::Evaluation& e) {
  tp += e.tp;
  fp += e.fp;
  fn += e.fn;
}

void CutScore::finish() {
  precision = tp + fp > 0 ? static_cast<double>(tp) / (tp + fp) : 0;
  recall = tp + fn > 0 ? static_cast<double>(tp) / (tp + fn) : 0;
  f1 = precision + recall > 0 ? 2 * precision * recall / (precision + recall) : 0;
}

namespace {

struct TakeEntry {
  BenchmarkTakeResult result;
  std::string path;
};

// A field of benchmark.json, or an InputError naming the file and the field's JSON pointer.
const json& field(const json& object, const std::string& key, const std::string& where,
                  const std::string& file) {
  if (!object.is_object() || !object.contains(key))
    throw core::InputError(file, 0, where + "/" + key + ": missing");
  return object.at(key);
}

std::vector<TakeEntry> readBenchmark(const std::string& folder, const std::string& half) {
  const std::string path = (fs::path(folder) / "benchmark.json").string();
  if (!fs::is_directory(folder)) throw core::InputError(folder, 0, "is not a folder");
  if (!fs::exists(path))
    throw core::InputError(path, 0,
                           "not found: a benchmark folder holds benchmark.json (made by trajex "
                           "segment-benchmark)");
  const std::string text =
      core::io::readTextFile(path, core::io::kMaxSidecarBytes, "benchmark.json");
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw core::InputError(path, 0, std::string("not JSON: ") + e.what());
  }
  const json& takes = field(doc, "takes", "", path);
  if (!takes.is_array()) throw core::InputError(path, 0, "/takes: expected an array");
  std::vector<TakeEntry> out;
  for (std::size_t i = 0; i < takes.size(); ++i) {
    const std::string at = fmt::format("/takes/{}", i);
    const json& t = takes[i];
    auto name = [&](const std::string& key) {
      const json& v = field(t, key, at, path);
      if (!v.is_string() || v.get<std::string>().empty())
        throw core::InputError(path, 0, at + "/" + key + ": expected a name");
      return v.get<std::string>();
    };
    TakeEntry e;
    BenchmarkTakeResult& r = e.result;
    r.name = name("name");
    r.file = name("file");
    r.kind = name("kind");
    r.family = name("family");
    r.half = name("half");
    if (r.kind != "joined" && r.kind != "steady")
      throw core::InputError(path, 0, at + "/kind: expected \"joined\" or \"steady\"");
    if (r.half != "tune" && r.half != "test")
      throw core::InputError(path, 0, at + "/half: expected \"tune\" or \"test\"");
    if (fs::path(r.file).is_absolute() || r.file.find("..") != std::string::npos)
      throw core::InputError(path, 0, at + "/file: expected a file inside the folder");
    const json& fps = field(t, "fps", at, path);
    if (!fps.is_number() || !(fps.get<double>() > 0) || !std::isfinite(fps.get<double>()))
      throw core::InputError(path, 0, at + "/fps: expected a positive frame rate");
    r.fps = fps.get<double>();
    const json& frames = field(t, "frames", at, path);
    if (!frames.is_number_integer() || frames.get<long long>() < 1 ||
        frames.get<long long>() > 1'000'000'000)
      throw core::InputError(path, 0, at + "/frames: expected a positive whole number");
    r.frames = frames.get<int>();
    const json& joins = field(t, "join_frames", at, path);
    if (!joins.is_array()) throw core::InputError(path, 0, at + "/join_frames: expected an array");
    for (std::size_t k = 0; k < joins.size(); ++k) {
      const json& j = joins[k];
      const std::string jat = fmt::format("{}/join_frames/{}", at, k);
      if (!j.is_number_integer() || j.get<long long>() < 0 || j.get<long long>() >= r.frames - 1)
        throw core::InputError(path, 0, jat + ": expected a frame of the take before its last");
      if (!r.truth.empty() && j.get<int>() <= r.truth.back())
        throw core::InputError(path, 0, jat + ": expected frames in increasing order");
      r.truth.push_back(j.get<int>());
    }
    if (r.kind == "steady" && !r.truth.empty())
      throw core::InputError(path, 0, at + "/join_frames: a steady take has no cut");
    e.path = (fs::path(folder) / r.file).string();
    if (half == "all" || half == r.half) out.push_back(std::move(e));
  }
  return out;
}

}  // namespace

void BenchmarkScore::add(const BenchmarkTakeResult& r) {
  if (r.kind == "joined") {
    ++joinedTakes;
    within05.add(r.within05);
    within1.add(r.within1);
  } else {
    ++steadyTakes;
    steadyMinutes += r.frames / r.fps / 60.0;
    steadyCuts += static_cast<int>(r.predicted.size());
  }
}

void BenchmarkScore::finish() {
  within05.finish();
  within1.finish();
  steadyCutsPerMinute = steadyMinutes > 0 ? steadyCuts / steadyMinutes : 0;
}

BenchmarkReport evaluateBenchmark(const std::string& folder, const std::string& half,
                                  const segmentation::SegmentRequest& request) {
  if (half != "tune" && half != "test" && half != "all")
    throw core::InputError("--half", 0, "expected tune, test or all");
  std::vector<TakeEntry> entries = readBenchmark(folder, half);
  const auto start = std::chrono::steady_clock::now();
  // Each take on its own: segmentation holds no shared state. The first error in the takes'
  // order is the one reported, whichever thread met it first.
  std::vector<std::exception_ptr> errors(entries.size());
  tbb::parallel_for(std::size_t{0}, entries.size(), [&](std::size_t i) {
    try {
      BenchmarkTakeResult& r = entries[i].result;
      const core::io::Take take = load(LoadRequest{entries[i].path, "", r.fps});
      if (take.motion.frameCount() != r.frames)
        throw core::InputError(entries[i].path, 0,
                               fmt::format("has {} frames but benchmark.json says {}",
                                           take.motion.frameCount(), r.frames));
      if (std::abs(take.motion.fps() - r.fps) > 1e-6 * r.fps)
        throw core::InputError(entries[i].path, 0,
                               fmt::format("is at {:.6g} fps but benchmark.json says {:.6g}",
                                           take.motion.fps(), r.fps));
      r.predicted = segment(take, positions(take), request).cuts;
      auto within = [&](double seconds) {
        const int tolerance = static_cast<int>(std::lround(seconds * r.fps));
        return segmentation::evaluateCuts(r.truth, r.predicted, tolerance);
      };
      r.within05 = within(0.5);
      r.within1 = within(1.0);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);

  BenchmarkReport report;
  report.folder = folder;
  report.half = half;
  for (TakeEntry& e : entries) {
    report.add(e.result);
    report.families[e.result.family].add(e.result);
    report.takes.push_back(std::move(e.result));
  }
  report.finish();
  for (auto& [name, f] : report.families) f.finish();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace trajex::ops
