// The prominence test, multi-scale voting and the PCA / PPCA baselines of Barbič et al. 2004.

#include <gtest/gtest.h>

#include <map>

#include "test_data.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/segmentation/barbic.h"
#include "trajex/segmentation/segment_take.h"
#include "trajex/segmentation/segmentation.h"
#include "trajex/segmentation/segments_io.h"

namespace trajex::segmentation {
namespace {

TEST(Prominence, HeightAboveTheKeyCol) {
  //              0  1  2  3  4  5  6  7  8
  const std::vector<double> v{0, 5, 2, 3, 1, 9, 4, 6, 0};
  const std::vector<double> p = peakProminence(v);
  EXPECT_DOUBLE_EQ(p[5], 9);      // the highest: above the lowest point
  EXPECT_DOUBLE_EQ(p[1], 5 - 1);  // the col towards the higher peak at 5 is frame 4
  EXPECT_DOUBLE_EQ(p[3], 3 - 2);  // the col towards 5 (higher, right) is 1, to 1 (higher, left) 2
  EXPECT_DOUBLE_EQ(p[7], 6 - 4);
  EXPECT_EQ(p[2], 0);  // not a peak
}

TEST(Prominence, FlankBumpsAreNotCuts) {
  Cue cue{"test", std::vector<double>(1000, 0.0)};
  for (int f = 0; f < 1000; ++f) cue.values[f] = std::exp(-std::pow((f - 300) / 120.0, 2));
  // A small bump on the flank: high (above the threshold) but hardly prominent.
  for (int f = 440; f <= 460; ++f) cue.values[f] += 0.1 * (1 - std::abs(f - 450) / 11.0);
  CutOptions options;
  options.minSegmentS = 1.0;
  options.threshold = 0.1;
  options.prominence = 0;
  EXPECT_EQ(findCuts(cue, 100, options), (std::vector<int>{300, 450}));
  options.prominence = 0.1;
  EXPECT_EQ(findCuts(cue, 100, options), (std::vector<int>{300}));
}

TEST(Voting, AMajorityOfScalesMustAgree) {
  auto cueWithPeaks = [](std::vector<int> at) {
    Cue cue{"s", std::vector<double>(2000, 0.0)};
    for (int c : at)
      for (int f = c - 30; f <= c + 30; ++f) cue.values[f] += 1 - std::abs(f - c) / 31.0;
    return cue;
  };
  // Frame rate 100: tolerance 0.5 s = 50 frames.
  const std::vector<Cue> cues{cueWithPeaks({500, 1000, 1500}), cueWithPeaks({520, 1500}),
                              cueWithPeaks({490, 1200, 1530})};
  CutOptions options;
  options.minSegmentS = 1.0;
  options.threshold = 0.5;
  EXPECT_EQ(voteCuts(cues, 100, options), (std::vector<int>{500, 1500}));  // medians of votes
  EXPECT_EQ(voteCuts(cues, 100, options, {3, 0.5}), (std::vector<int>{500, 1500}));
  EXPECT_EQ(voteCuts(cues, 100, options, {1, 0.5}), (std::vector<int>{500, 1000, 1200, 1500}));
  const Cue mean = meanCue(cues);
  EXPECT_NEAR(mean.values[1500], (2 + 1 / 31.0) / 3, 1e-12);  // the third peaks at 1530
  EXPECT_NEAR(mean.values[1000], 1.0 / 3, 1e-12);
}

class LabelledBaselines : public ::testing::Test {
 protected:
  void SetUp() override {
    TRAJEX_REQUIRE_REAL_DATA(found);
    dir = found;
  }
  std::string dir;
};

TEST_F(LabelledBaselines, RotationFeaturesAreContinuousQuaternions) {
  const core::io::Take take = core::io::readTake(dir + "/asf-amc/86/86_01.amc");
  const Eigen::MatrixXd x = jointQuaternions(take.skeleton, take.motion);
  EXPECT_EQ(x.rows(), 4579);
  EXPECT_EQ(x.cols() % 4, 0);
  EXPECT_GE(x.cols(), 4 * 20);  // most of CMU's 30 joints rotate
  // q and −q are the same rotation; neighbouring frames keep the nearer sign.
  const Eigen::Index quaternions = x.cols() / 4;
  for (int f = 1; f < x.rows(); ++f)
    for (Eigen::Index q = 0; q < quaternions; ++q)
      ASSERT_GT(x.row(f).segment<4>(4 * q).dot(x.row(f - 1).segment<4>(4 * q)), 0) << f;
  const Eigen::MatrixXd features = rotationFeatures(take.skeleton, take.motion);
  EXPECT_LT(features.cols(), x.cols());  // CMU's one- and two-dof joints keep zeros
  EXPECT_GT((features.colwise().maxCoeff() - features.colwise().minCoeff()).minCoeff(), 1e-9);
}

TEST_F(LabelledBaselines, CutBetweenConcatenatedRealMotions) {
  // Walk, the first 6 s of punching, walk again (CMU 02_01, 02_05, 02_01): joins at the last
  // frame of each part. Rotations need no alignment at the joins, unlike positions.
  std::vector<Eigen::MatrixXd> parts;
  for (const char* name : {"02_01", "02_05", "02_01"}) {
    const core::io::Take t = core::io::readTake(dir + "/asf-amc/02/" + name + ".amc");
    parts.push_back(jointQuaternions(t.skeleton, t.motion));
  }
  parts[1] = parts[1].topRows(720).eval();
  Eigen::MatrixXd all(parts[0].rows() + parts[1].rows() + parts[2].rows(), parts[0].cols());
  all << parts[0], parts[1], parts[2];
  std::vector<Eigen::Index> moving;
  for (Eigen::Index c = 0; c < all.cols(); ++c)
    if (all.col(c).maxCoeff() - all.col(c).minCoeff() > 1e-9) moving.push_back(c);
  Eigen::MatrixXd x(all.rows(), static_cast<Eigen::Index>(moving.size()));
  for (std::size_t c = 0; c < moving.size(); ++c) x.col(c) = all.col(moving[c]);
  const int first = static_cast<int>(parts[0].rows()) - 1;
  const std::vector<int> joins{first, first + 720};
  for (const BaselineResult& r : {segmentPca(x, 120), segmentPpca(x, 120)}) {
    SCOPED_TRACE(r.cue.name);
    ASSERT_EQ(r.cuts.size(), 2u) << ::testing::PrintToString(r.cuts);
    for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(r.cuts[i], joins[i], 30);  // ±0.25 s
    EXPECT_EQ(r.cue.values.size(), static_cast<std::size_t>(x.rows()));
  }
}

TEST_F(LabelledBaselines, FilterResponseBeatsThePpcaBaseline) {
  // The measured table of the README at ±1 s: body (the default) 1.00 / 1.00, ppca 0.71 /
  // 0.80, pca 0.83 / 0.46 (86_01 / 86_09). Each bound sits just below the measured value.
  const std::map<std::string, std::array<double, 3>> lowest{{"86_01", {0.99, 0.7, 0.8}},
                                                            {"86_09", {0.99, 0.75, 0.45}}};
  int logWins = 0;
  for (const auto& [trial, bounds] : lowest) {
    SCOPED_TRACE(trial);
    const core::io::Take take = core::io::readTake(dir + "/asf-amc/86/" + trial + ".amc");
    const std::vector<int> truth = readTruthCuts(dir + "/segmentation/cmu86_segments.csv", trial);
    const double fps = take.motion.fps();
    const core::Trajectories p = core::jointPositions(take.skeleton, take.motion);
    const double log =
        evaluateCuts(truth, segmentTake(take.skeleton, take.motion, p, {}).cuts, 120).f1;
    const Eigen::MatrixXd x = rotationFeatures(take.skeleton, take.motion);
    const double ppca = evaluateCuts(truth, segmentPpca(x, fps).cuts, 120).f1;
    const double pca = evaluateCuts(truth, segmentPca(x, fps).cuts, 120).f1;
    EXPECT_GE(log, bounds[0]);
    EXPECT_GE(ppca, bounds[1]);
    EXPECT_GE(pca, bounds[2]);
    logWins += log > ppca;
  }
  EXPECT_GE(logWins, 1);
}

}  // namespace
}  // namespace trajex::segmentation
