// The segmentation benchmark built from the real takes: what it holds, that its joins have no
// root jump, that its pieces are the captured motion moved rigidly, and that a seed makes the
// same bytes.

#include "trajex/ops/segment_benchmark.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "test_data.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/motion_join.h"
#include "trajex/ops/load.h"
#include "trajex/segmentation/segments_io.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace trajex;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path tempFolder(const std::string& name) {
  return fs::temp_directory_path() /
         ("trajex-benchmark-" + name + "-" + std::to_string(::getpid()));
}

ops::BenchmarkBuildRequest request(const std::string& data, const fs::path& folder) {
  ops::BenchmarkBuildRequest r;
  r.dataDir = data;
  r.demoWalk = test::projectDataDir() + "/demo/walk.bvh";
  r.folder = folder.string();
  return r;
}

// A source take as the benchmark reads it: on the BVH layout, world positions unchanged.
const core::io::Take& source(const std::string& data, const std::string& file) {
  static std::map<std::string, core::io::Take> cache;
  auto it = cache.find(file);
  if (it == cache.end()) {
    ops::LoadRequest r;
    r.file = (fs::path(data) / file).string();
    if (file.ends_with(".amc"))
      r.skeleton = (fs::path(r.file).parent_path() /
                    (fs::path(file).parent_path().filename().string() + ".asf"))
                       .string();
    it = cache.emplace(file, core::io::toBvh(ops::load(r))).first;
  }
  return it->second;
}

double horizontalStep(const core::Trajectories& p, int joint, int f) {
  const Eigen::Vector3d d = p.position(joint, f + 1) - p.position(joint, f);
  return std::hypot(d.x(), d.z());
}

class SegmentBenchmark : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string data = test::realDataDir();
    if (data.empty()) return;
    folder = tempFolder("a");
    fs::remove_all(folder);
    ops::buildSegmentBenchmark(request(data, folder));
    doc = json::parse(slurp(folder / "benchmark.json"));
  }
  static void TearDownTestSuite() {
    if (!folder.empty()) fs::remove_all(folder);
  }
  static fs::path folder;
  static json doc;
};
fs::path SegmentBenchmark::folder;
json SegmentBenchmark::doc;

TEST_F(SegmentBenchmark, HoldsEveryFamilyInBothHalvesWithLabelledJoins) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const std::string labels = (folder / "labels.csv").string();
  std::map<std::string, std::set<std::string>> joinedHalves, steadyHalves;
  std::map<std::string, int> steadyTakes;
  int joined = 0;
  for (const json& t : doc["takes"]) {
    const std::string name = t["name"], family = t["family"], half = t["half"];
    const int frames = t["frames"];
    const double fps = t["fps"];
    const std::vector<int> joins = t["join_frames"];
    ASSERT_TRUE(fs::exists(folder / t["file"].get<std::string>())) << name;
    // labels.csv reads as the label files of segment-eval do, with the same cuts.
    int labelledFrames = 0;
    EXPECT_EQ(segmentation::readTruthCuts(labels, name, &labelledFrames), joins) << name;
    EXPECT_EQ(labelledFrames, frames) << name;
    if (t["kind"] == "steady") {
      steadyHalves[family].insert(half);
      ++steadyTakes[family];
      EXPECT_TRUE(joins.empty()) << name;
      EXPECT_EQ(t["pieces"].size(), 1u) << name;
      continue;
    }
    ++joined;
    joinedHalves[family].insert(half);
    const json& pieces = t["pieces"];
    ASSERT_GE(pieces.size(), 3u) << name;
    ASSERT_LE(pieces.size(), 6u) << name;
    ASSERT_EQ(joins.size() + 1, pieces.size()) << name;
    for (std::size_t k = 0; k + 1 < pieces.size(); ++k) {
      EXPECT_NE(pieces[k]["label"], pieces[k + 1]["label"]) << name << " piece " << k;
      const json& fade = t["crossfades"][k];
      const int n = fade["frames"];
      EXPECT_GE(n / fps, 0.1 - 1e-9) << name;
      EXPECT_LE(n / fps, 0.5 + 1e-9) << name;
      EXPECT_DOUBLE_EQ(fade["seconds"].get<double>(), n / fps);
      // The cut is the fade's middle frame, inside the take.
      EXPECT_EQ(joins[k], fade["first_frame"].get<int>() + (n - 1) / 2) << name;
      EXPECT_EQ(fade["last_frame"].get<int>() - fade["first_frame"].get<int>() + 1, n);
      EXPECT_EQ(fade["first_frame"], pieces[k + 1]["first_frame"]) << name;
      EXPECT_EQ(fade["last_frame"], pieces[k]["last_frame"]) << name;
      EXPECT_GT(joins[k], 0);
      EXPECT_LT(joins[k], frames - 1);
    }
    EXPECT_EQ(pieces.back()["last_frame"].get<int>(), frames - 1) << name;
  }
  EXPECT_GE(joined, 20);
  const std::set<std::string> families = {"cmu86", "cmu02", "cgspeed131", "bandai"};
  for (const std::string& f : families) {
    EXPECT_EQ(joinedHalves[f], (std::set<std::string>{"tune", "test"})) << f;
  }
  EXPECT_EQ(joinedHalves.size(), families.size());
  for (const auto& [family, count] : steadyTakes)
    if (count >= 2) {
      EXPECT_EQ(steadyHalves[family], (std::set<std::string>{"tune", "test"})) << family;
    }
  EXPECT_GE(steadyTakes["cmu86"], 10);
  EXPECT_EQ(steadyTakes["demo"], 1);
}

// Y is up in every source: the head is the highest joint, far above the root.
TEST_F(SegmentBenchmark, SourcesHaveYUp) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  std::set<std::string> files;
  for (const json& t : doc["takes"])
    if (t["kind"] == "joined")
      for (const json& p : t["pieces"]) files.insert(p["source"].get<std::string>());
  EXPECT_GE(files.size(), 10u);
  for (const std::string& file : files) {
    const core::io::Take& take = source(data, file);
    const core::Trajectories p = core::jointPositions(take.skeleton, take.motion);
    int highest = 0;
    for (int j = 1; j < take.skeleton.jointCount(); ++j)
      if (p.position(j, 0).y() > p.position(highest, 0).y()) highest = j;
    std::string name = take.skeleton.name(highest);
    std::transform(name.begin(), name.end(), name.begin(), ::tolower);
    EXPECT_NE(name.find("head"), std::string::npos) << file << ": " << name;
    EXPECT_GT(p.position(highest, 0).y() - p.position(0, 0).y(), 0.2 * take.skeleton.restHeight())
        << file;
  }
}

// No root jump: across each fade the root moves no faster horizontally than the pieces
// themselves do, and no step is much longer than the pieces' own; away from the fades every
// frame is the source frame turned about Y and moved.
TEST_F(SegmentBenchmark, JoinsHaveNoRootJumpAndPiecesAreTheCapturedMotion) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  int joinsChecked = 0;
  for (const json& t : doc["takes"]) {
    if (t["kind"] != "joined") continue;
    const std::string name = t["name"];
    const core::io::Take joined =
        core::io::readBvh((folder / t["file"].get<std::string>()).string());
    const core::Trajectories jp = core::jointPositions(joined.skeleton, joined.motion);
    const int joints = joined.skeleton.jointCount();
    const json& pieces = t["pieces"];
    std::vector<double> fastest, slowest, longest;
    std::vector<char> inFade(static_cast<std::size_t>(joined.motion.frameCount()), 0);
    for (const json& fade : t["crossfades"])
      for (int f = fade["first_frame"]; f <= fade["last_frame"].get<int>(); ++f) inFade[f] = 1;
    for (const json& piece : pieces) {
      const core::io::Take& src = source(data, piece["source"]);
      ASSERT_EQ(src.skeleton.jointCount(), joints) << name;
      const core::Trajectories sp = core::jointPositions(src.skeleton, src.motion);
      const int first = piece["source_first_frame"], last = piece["source_last_frame"];
      const int at = piece["first_frame"];
      double fast = 0, slow = 1e300, step = 0;
      for (int f = first; f < last; ++f) {
        fast = std::max(fast, horizontalStep(sp, 0, f));
        slow = std::min(slow, horizontalStep(sp, 0, f));
        step = std::max(step, (sp.position(0, f + 1) - sp.position(0, f)).norm());
      }
      fastest.push_back(fast);
      slowest.push_back(slow);
      longest.push_back(step);
      const Eigen::Quaterniond turn = core::rotationAboutY(piece["yaw_rad"].get<double>());
      const Eigen::Vector3d move(piece["translation"][0].get<double>(),
                                 piece["translation"][1].get<double>(),
                                 piece["translation"][2].get<double>());
      EXPECT_EQ(move.y(), 0.0) << name;
      double worst = 0, worstRoot = 0;
      for (int f = first; f <= last; ++f) {
        const int g = at + (f - first);
        if (inFade[g]) continue;
        worstRoot =
            std::max(worstRoot, (jp.position(0, g) - (turn * sp.position(0, f) + move)).norm());
        for (int j = 1; j < joints; ++j) {
          const Eigen::Vector3d want = turn * (sp.position(j, f) - sp.position(0, f));
          worst = std::max(worst, (jp.position(j, g) - jp.position(0, g) - want).norm());
        }
      }
      EXPECT_LE(worst, 1e-6) << name << " from " << piece["source"];
      EXPECT_LE(worstRoot, 1e-6) << name << " from " << piece["source"];
    }
    for (std::size_t k = 0; k + 1 < pieces.size(); ++k) {
      const json& fade = t["crossfades"][k];
      const int a = fade["first_frame"], b = fade["last_frame"];
      const double top = std::max(fastest[k], fastest[k + 1]);
      const double step = std::max(longest[k], longest[k + 1]);
      double fadeFast = 0, fadeStep = 0;
      for (int f = a - 1; f <= b; ++f) {
        fadeFast = std::max(fadeFast, horizontalStep(jp, 0, f));
        fadeStep = std::max(fadeStep, (jp.position(0, f + 1) - jp.position(0, f)).norm());
      }
      EXPECT_LE(fadeFast, top * (1 + 1e-9)) << name << " join " << k;
      EXPECT_LE(fadeStep, 1.5 * step) << name << " join " << k;
      ++joinsChecked;
    }
  }
  EXPECT_GE(joinsChecked, 50);
}

TEST_F(SegmentBenchmark, TheSameSeedWritesTheSameBytes) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const fs::path again = tempFolder("b");
  fs::remove_all(again);
  ops::buildSegmentBenchmark(request(data, again));
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(folder)) names.insert(e.path().filename().string());
  std::set<std::string> namesAgain;
  for (const auto& e : fs::directory_iterator(again))
    namesAgain.insert(e.path().filename().string());
  EXPECT_EQ(names, namesAgain);
  for (const std::string& n : names) EXPECT_TRUE(slurp(folder / n) == slurp(again / n)) << n;
  fs::remove_all(again);
  // Another seed draws other takes; an existing folder that is not empty is refused.
  ops::BenchmarkBuildRequest other = request(data, again);
  other.seed = 7;
  ops::buildSegmentBenchmark(other);
  EXPECT_NE(slurp(folder / "labels.csv"), slurp(again / "labels.csv"));
  EXPECT_THROW(ops::buildSegmentBenchmark(other), core::InputError);
  fs::remove_all(again);
}

// The default segmentation scored on both halves (the defaults were chosen on the tune half and
// 86_01, README). Measured at ±1 s: tune F1 0.946 and no cut in 1.10 steady minutes, test F1
// 0.903 (tp 28, fp 1, fn 5) and none in 0.82; each bound sits just below, so a change that
// loses a join or cuts steady motion fails here.
TEST_F(SegmentBenchmark, TheDefaultsScoreAsTheReadmeSays) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const segmentation::SegmentRequest defaults;
  const ops::BenchmarkReport tune = ops::evaluateBenchmark(folder.string(), "tune", defaults);
  const ops::BenchmarkReport test = ops::evaluateBenchmark(folder.string(), "test", defaults);
  EXPECT_GE(tune.within1.f1, 0.94);
  EXPECT_GE(test.within1.f1, 0.9);
  EXPECT_EQ(tune.steadyCuts, 0);
  EXPECT_EQ(test.steadyCuts, 0);
  // The cmu86 joins, the family closest to the labelled takes, are nearly all found.
  EXPECT_GE(test.families.at("cmu86").within1.recall, 0.9);
}

}  // namespace
