#include "trajex/segmentation/segmentation.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "test_data.h"
#include "trajex/core/error.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/segmentation/segment_take.h"
#include "trajex/segmentation/segments_io.h"

namespace trajex::segmentation {
namespace {

TEST(Evaluation, CountsMatchesOnHandMadeCases) {
  // Truth 100, 200, 300; predictions 105 (hit), 190 and 210 (one hit, one spare), 500 (miss).
  Evaluation e = evaluateCuts({100, 200, 300}, {105, 190, 210, 500}, 10);
  EXPECT_EQ(e.tp, 2);
  EXPECT_EQ(e.fp, 2);
  EXPECT_EQ(e.fn, 1);
  EXPECT_DOUBLE_EQ(e.precision, 0.5);
  EXPECT_DOUBLE_EQ(e.recall, 2.0 / 3);
  EXPECT_NEAR(e.f1, 2 * 0.5 * (2.0 / 3) / (0.5 + 2.0 / 3), 1e-15);
  EXPECT_EQ(e.missed, std::vector<int>{300});
  // Each true cut matches once: two predictions near one truth give one hit.
  e = evaluateCuts({100}, {98, 102}, 5);
  EXPECT_EQ(e.tp, 1);
  EXPECT_EQ(e.fp, 1);
  // The nearest pairs are matched first.
  e = evaluateCuts({100, 110}, {108}, 10);
  ASSERT_EQ(e.matched.size(), 1u);
  EXPECT_EQ(e.matched[0].first, 110);
  // Empty predictions: recall 0, F1 0, no division by zero.
  e = evaluateCuts({100}, {}, 10);
  EXPECT_EQ(e.f1, 0);
  EXPECT_EQ(e.fn, 1);
  // A cut listed twice is one cut, on either side.
  e = evaluateCuts({100, 100, 200}, {101, 101, 101}, 5);
  EXPECT_EQ(e.tp, 1);
  EXPECT_EQ(e.fp, 0);
  EXPECT_EQ(e.fn, 1);
}

// A million predicted cuts against a million true ones, every pair far apart but one: the
// matching looks only within the tolerance, so this is quick, and a tolerance wider than any
// take does not overflow.
TEST(Evaluation, ManyCutsAreMatchedWithinTheirWindowOnly) {
  std::vector<int> truth, predicted;
  for (int i = 0; i < 1'000'000; ++i) {
    truth.push_back(1000 * i);
    predicted.push_back(1000 * i + 500);
  }
  predicted[7] = truth[7];
  const Evaluation e = evaluateCuts(truth, predicted, 10);
  EXPECT_EQ(e.tp, 1);
  EXPECT_EQ(e.fn, 999'999);
  EXPECT_EQ(evaluateCuts({5}, {2'000'000'000}, std::numeric_limits<int>::max()).tp, 1);
}

TEST(Cuts, PeaksAboveTheThresholdAndApart) {
  Cue cue{"test", std::vector<double>(1000, 0.0)};
  auto bump = [&](int at, double height) {
    for (int f = at - 20; f <= at + 20; ++f)
      cue.values[f] += height * (1 - std::abs(f - at) / 21.0);
  };
  bump(300, 1.0);
  bump(340, 0.9);  // too close to 300
  bump(600, 0.5);
  bump(800, 0.2);  // below the threshold
  CutOptions options;
  options.minSegmentS = 1.0;
  options.threshold = 0.4;
  EXPECT_EQ(findCuts(cue, 100, options), (std::vector<int>{300, 600}));
  const auto segments = segmentsFromCuts({300, 600}, 1000, cue);
  ASSERT_EQ(segments.size(), 3u);
  EXPECT_EQ(segments[1].first, 301);
  EXPECT_EQ(segments[1].last, 600);
  EXPECT_EQ(segments[2].last, 999);
}

TEST(SegmentFiles, CsvReadsBackAsCuts) {
  Cue cue{"test", std::vector<double>(500, 1.0)};
  const std::string csv = formatSegmentsCsv(segmentsFromCuts({99, 299}, 500, cue), 0.01);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "segment,start_frame,end_frame,start_s,end_s,score,label");
  const std::string path = std::filesystem::temp_directory_path() / "trajex-segments-test.csv";
  std::ofstream(path) << csv;
  int frames = 0;
  EXPECT_EQ(readPredictedCuts(path, &frames), (std::vector<int>{99, 299}));
  EXPECT_EQ(frames, 500);
  std::filesystem::remove(path);
  EXPECT_THROW(readTruthCuts("/nonexistent.csv", "86_01"), core::InputError);
  // File names are JSON-escaped.
  const std::string json =
      formatSegmentsJson(segmentsFromCuts({99}, 500, cue), 0.01, "a\"b\\c.bvh");
  EXPECT_NE(json.find(R"("file": "a\"b\\c.bvh")"), std::string::npos) << json;
}

std::string messageOf(void (*read)()) {
  try {
    read();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SegmentFiles, EndFramesOutsideWhatTrajexCountsAreRefused) {
  // Negative frames would index the cue before its first value; INT_MAX as the last end frame
  // would overflow the frame count (and INT_MIN the cut before a label).
  EXPECT_EQ(
      messageOf([] { parsePredictedCuts("segment,start_frame,end_frame\n0,0,-1\n", "s.csv"); }),
      "s.csv:2: expected a whole end_frame from 0 to 2147483646, found '-1'");
  EXPECT_EQ(messageOf([] {
              parsePredictedCuts("segment,start_frame,end_frame\n0,0,2147483647\n", "s.csv");
            }),
            "s.csv:2: expected a whole end_frame from 0 to 2147483646, found '2147483647'");
  EXPECT_EQ(messageOf([] {
              parseTruthCuts("trial,segment,label,start_frame,end_frame\nt,1,walk,1,0\n", "l.csv",
                             "t");
            }),
            "l.csv:2: expected a whole end_frame from 1 to 2147483646, found '0'");
  int frames = 0;
  EXPECT_EQ(parsePredictedCuts("segment,start_frame,end_frame\n0,0,9\n1,10,2147483646\n", "s.csv",
                               &frames),
            std::vector<int>{9});
  EXPECT_EQ(frames, 2147483647);
  // Every field of a row is checked, not only the end frames.
  EXPECT_EQ(messageOf([] {
              parseTruthCuts("trial,segment,label,start_frame,end_frame\nt,1,walk,nan,9\n", "l.csv",
                             "t");
            }),
            "l.csv:2: expected a whole start_frame from 1 to 2147483646, found 'nan'");
  EXPECT_EQ(
      messageOf([] { parsePredictedCuts("segment,start_frame,end_frame\n0,9,3\n", "s.csv"); }),
      "s.csv:2: the segment ends (frame 3) before it starts (frame 9)");
  EXPECT_EQ(messageOf([] {
              parsePredictedCuts(
                  "segment,start_frame,end_frame,start_s,end_s,score\n0,0,9,0,0.1,1e999\n",
                  "s.csv");
            }),
            "s.csv:2: expected a finite score, found '1e999'");
}

class LabelledTakes : public ::testing::Test {
 protected:
  void SetUp() override {
    TRAJEX_REQUIRE_REAL_DATA(found);
    dir = found;
  }
  std::string dir;
};

TEST_F(LabelledTakes, ReadsTheCmu86Labels) {
  int frames = 0;
  const std::vector<int> cuts =
      readTruthCuts(dir + "/segmentation/cmu86_segments.csv", "86_01", &frames);
  EXPECT_EQ(frames, 4579);
  EXPECT_EQ(cuts, (std::vector<int>{549, 1149, 1979, 2499, 3199, 4064}));
  EXPECT_THROW(readTruthCuts(dir + "/segmentation/cmu86_segments.csv", "99_99"), core::InputError);
}

TEST_F(LabelledTakes, FilterResponseCutsMatchTheLabels) {
  for (const char* trial : {"86_01", "86_09"}) {
    SCOPED_TRACE(trial);
    const core::io::Take take = core::io::readTake(dir + "/asf-amc/86/" + trial + ".amc");
    const core::Trajectories p = core::jointPositions(take.skeleton, take.motion);
    const std::vector<int> truth = readTruthCuts(dir + "/segmentation/cmu86_segments.csv", trial);
    const std::vector<int> cuts = segmentTake(take.skeleton, take.motion, p, {}).cuts;
    // ±1 s; measured 1.00 on both: every labelled cut is found and no other (86_09's sitting
    // down and standing up join the activities they lead into, transitions.h).
    EXPECT_GE(evaluateCuts(truth, cuts, 120).f1, 0.99);
  }
}

TEST_F(LabelledTakes, CutsDoNotDependOnUnitsOrWhereTheTakeIs) {
  const core::io::Take take = core::io::readTake(dir + "/asf-amc/86/86_09.amc");
  const core::Trajectories p = core::jointPositions(take.skeleton, take.motion);
  const double fps = take.motion.fps();
  // The body cue: the response's features are divided by their medians, the pose's by the
  // body's height and turned to face one way.
  CueOptions options;
  options.kind = CueKind::Body;
  const std::vector<int> reference = findCuts(computeCue(take.skeleton, p, fps, options), fps);
  ASSERT_FALSE(reference.empty());
  core::Trajectories inches = p;
  inches.data() *= 39.37;
  EXPECT_EQ(findCuts(computeCue(take.skeleton, inches, fps, options), fps), reference);
  // A rigid motion of the whole take: turned 70° about y and moved.
  core::Trajectories moved = p;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (int j = 0; j < p.jointCount(); ++j)
    for (int f = 0; f < p.frameCount(); ++f)
      moved.setPosition(j, f, r * p.position(j, f) + Eigen::Vector3d(50, 3, -20));
  EXPECT_EQ(findCuts(computeCue(take.skeleton, moved, fps, options), fps), reference);
}

TEST_F(LabelledTakes, CutsBetweenConcatenatedRealMotions) {
  // A walk, punches and the walk again from subject 02, one after the other (each moved to start
  // where the previous one ends, so the joins do not jump): cuts at the known joins. (02_04,
  // "jump, balance", is left out: it holds a change of behaviour of its own.)
  std::vector<core::io::Take> takes;
  for (const char* name : {"02_01", "02_05", "02_01"})
    takes.push_back(core::io::readTake(dir + "/asf-amc/02/" + name + ".amc"));
  std::vector<core::Trajectories> parts;
  for (const auto& t : takes) parts.push_back(core::jointPositions(t.skeleton, t.motion));
  parts[1] = [&] {  // the first 6 s of the long punch take
    core::Trajectories part(parts[1].jointCount(), 720);
    part.data() = parts[1].data().topRows(720);
    return part;
  }();
  int frames = 0;
  for (const auto& p : parts) frames += p.frameCount();
  core::Trajectories all(parts[0].jointCount(), frames);
  std::vector<int> joins;
  int at = 0;
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) {
      const Eigen::Vector3d end = all.position(0, at - 1);
      shift = end - parts[i].position(0, 0);
      shift.y() = 0;
      joins.push_back(at - 1);
    }
    for (int f = 0; f < parts[i].frameCount(); ++f)
      for (int j = 0; j < all.jointCount(); ++j)
        all.setPosition(j, at + f, parts[i].position(j, f) + shift);
    at += parts[i].frameCount();
  }
  const double fps = 120;
  CutOptions options;
  options.minSegmentS = 2.0;  // the walk is only 2.9 s long
  const std::vector<int> cuts = findCuts(computeCue(takes[0].skeleton, all, fps), fps, options);
  const Evaluation e = evaluateCuts(joins, cuts, 60);  // ±0.5 s
  EXPECT_EQ(e.tp, 2) << "cuts found: " << ::testing::PrintToString(cuts) << " joins "
                     << ::testing::PrintToString(joins);
}

}  // namespace
}  // namespace trajex::segmentation
