// Tests on the real takes in ../shared/data/mocap (see its README.txt for sources and counts).

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "test_data.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"

namespace trajex::core::io {
namespace {

struct Expected {
  const char* path;  // relative to the data folder
  int joints;
  int frames;
  double fps;
  int endSites;
  int channels;  // 0 = not stated by the data README
};

// Joint, frame and channel counts as the data README states them.
constexpr Expected kTakes[] = {
    {"asf-amc/02/02_01.amc", 31, 343, 120, 7, 0},
    {"asf-amc/02/02_03.amc", 31, 173, 120, 7, 0},
    {"asf-amc/02/02_04.amc", 31, 483, 120, 7, 0},
    {"asf-amc/02/02_05.amc", 31, 1854, 120, 7, 0},
    {"asf-amc/86/86_01.amc", 31, 4579, 120, 7, 0},
    {"asf-amc/86/86_09.amc", 31, 4794, 120, 7, 0},
    {"bvh/cmu-cgspeed/131_01.bvh", 31, 994, 120, 7, 96},
    {"bvh/cmu-cgspeed/131_03.bvh", 31, 1102, 120, 7, 96},
    {"bvh/cmu-other/02_01.bvh", 31, 343, 120, 7, 96},
    {"bvh/cmu-other/05_06.bvh", 31, 885, 120, 7, 96},
    {"bvh/bandai-namco/dataset-1_walk_normal_001.bvh", 22, 195, 30, 5, 132},
    {"bvh/bandai-namco/dataset-1_walk_childish_001.bvh", 22, 235, 30, 5, 132},
    {"bvh/bandai-namco/dataset-1_punch_normal_001.bvh", 22, 224, 30, 5, 132},
};

double maxDifference(const Trajectories& a, const Trajectories& b) {
  return (a.data() - b.data()).cwiseAbs().maxCoeff();
}

TEST(RealData, EveryTakeLoadsWithTheDocumentedCounts) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  for (const Expected& e : kTakes) {
    SCOPED_TRACE(e.path);
    const Take t = readTake(dir + "/" + e.path);
    EXPECT_EQ(t.skeleton.jointCount(), e.joints);
    EXPECT_EQ(t.motion.frameCount(), e.frames);
    EXPECT_NEAR(t.motion.fps(), e.fps, 0.01);
    EXPECT_EQ(t.skeleton.endSiteCount(), e.endSites);
    if (e.channels) {
      EXPECT_EQ(t.skeleton.channelCount(), e.channels);
    }
    const Trajectories p = jointPositions(t.skeleton, t.motion);
    EXPECT_TRUE(p.data().allFinite());
  }
}

TEST(RealData, BvhRoundTripReproducesPositions) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  for (const Expected& e : kTakes) {
    if (std::string(e.path).rfind("bvh/", 0) != 0) continue;
    SCOPED_TRACE(e.path);
    const Take t = readTake(dir + "/" + e.path);
    const Take back = parseBvh(formatBvh(t.skeleton, t.motion), "roundtrip.bvh");
    EXPECT_EQ(back.motion.frameCount(), t.motion.frameCount());
    EXPECT_DOUBLE_EQ(back.motion.frameTime(), t.motion.frameTime());
    const WorldMotion a = forwardKinematics(t.skeleton, t.motion, {.rotations = true});
    const WorldMotion b = forwardKinematics(back.skeleton, back.motion, {.rotations = true});
    EXPECT_LT(maxDifference(a.positions, b.positions), 1e-6);
    EXPECT_LT(maxDifference(endSitePositions(t.skeleton, t.motion, a),
                            endSitePositions(back.skeleton, back.motion, b)),
              1e-6);
  }
}

TEST(RealData, AmcToBvhAndBackReproducesPositions) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  for (const Expected& e : kTakes) {
    if (std::string(e.path).rfind("asf-amc/", 0) != 0) continue;
    SCOPED_TRACE(e.path);
    const Take t = readTake(dir + "/" + e.path);
    const Take bvh = toBvh(t);
    EXPECT_EQ(bvh.skeleton.channelCount(), 96);  // the CMU BVH layout
    const Take back = parseBvh(formatBvh(bvh.skeleton, bvh.motion), "converted.bvh");
    const WorldMotion a = forwardKinematics(t.skeleton, t.motion, {.rotations = true});
    const WorldMotion b = forwardKinematics(back.skeleton, back.motion, {.rotations = true});
    EXPECT_LT(maxDifference(a.positions, b.positions), 1e-6);
    EXPECT_LT(maxDifference(endSitePositions(t.skeleton, t.motion, a),
                            endSitePositions(back.skeleton, back.motion, b)),
              1e-6);
  }
}

// Bone lengths of an ASF file read straight from its text: name -> length in file units.
std::map<std::string, double> asfLengths(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::map<std::string, double> out;
  const std::regex bone(R"(name\s+(\S+)\s+direction[^\n]*\n\s*length\s+(\S+))");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), bone); it != std::sregex_iterator();
       ++it)
    out[(*it)[1]] = std::stod((*it)[2]);
  return out;
}

class CmuWalk : public ::testing::Test {
 protected:
  void SetUp() override {
    TRAJEX_REQUIRE_REAL_DATA(dir);
    asfPath = dir + "/asf-amc/02/02.asf";
    take = readTake(dir + "/asf-amc/02/02_01.amc");
    positions = jointPositions(take.skeleton, take.motion);
    metres = take.skeleton.lengthUnit().metresPerUnit;
  }
  int joint(const char* name) const { return *take.skeleton.find(name); }
  std::string asfPath;
  Take take;
  Trajectories positions;
  double metres = 1;
};

TEST_F(CmuWalk, LengthUnitIsTheCmuOne) {
  EXPECT_TRUE(take.skeleton.lengthUnit().known);
  EXPECT_NEAR(metres, 0.0254 / 0.45, 1e-15);
}

TEST_F(CmuWalk, BothFeetReachTheGroundPeriodically) {
  const int frames = positions.frameCount();
  const double fps = take.motion.fps();
  // A foot's height: the lower of its ankle (foot joint) and toe joints, in metres.
  auto footHeight = [&](const char* foot, const char* toes, int f) {
    return metres *
           std::min(positions.position(joint(foot), f).y(), positions.position(joint(toes), f).y());
  };
  double lowest = 1e9;
  for (int f = 0; f < frames; ++f)
    lowest = std::min({lowest, footHeight("lfoot", "ltoes", f), footHeight("rfoot", "rtoes", f)});
  int leftOnly = 0;
  int rightOnly = 0;
  for (const auto& [foot, toes] : {std::pair{"lfoot", "ltoes"}, std::pair{"rfoot", "rtoes"}}) {
    SCOPED_TRACE(foot);
    int lastContact = -1;
    int longestGap = 0;
    int contacts = 0;
    for (int f = 0; f < frames; ++f) {
      if (footHeight(foot, toes, f) - lowest < 0.05) {
        longestGap = std::max(longestGap, lastContact < 0 ? f : f - lastContact);
        lastContact = f;
        ++contacts;
      }
    }
    longestGap = std::max(longestGap, frames - 1 - lastContact);
    EXPECT_GT(contacts, 0);
    // A walking stride takes about a second: no foot is off the ground for longer.
    EXPECT_LT(longestGap / fps, 1.0) << "longest time without ground contact";
  }
  for (int f = 0; f < frames; ++f) {
    const bool left = footHeight("lfoot", "ltoes", f) - lowest < 0.05;
    const bool right = footHeight("rfoot", "rtoes", f) - lowest < 0.05;
    leftOnly += left && !right;
    rightOnly += right && !left;
  }
  EXPECT_GT(leftOnly, 0.1 * fps) << "single support on the left foot";
  EXPECT_GT(rightOnly, 0.1 * fps) << "single support on the right foot";
}

TEST_F(CmuWalk, HeadIsAboveTheHipsOnEveryFrame) {
  for (int f = 0; f < positions.frameCount(); ++f)
    ASSERT_GT(positions.position(joint("head"), f).y() - positions.position(joint("root"), f).y(),
              0.3 / metres)
        << "frame " << f;
}

TEST_F(CmuWalk, BoneLengthsAreConstantAndMatchTheAsf) {
  const auto lengths = asfLengths(asfPath);
  ASSERT_EQ(lengths.size(), 30u);
  const Skeleton& s = take.skeleton;
  int checked = 0;
  for (int j = 0; j < s.jointCount(); ++j) {
    const int p = s.parent(j);
    if (p <= 0) continue;  // the root has no bone of its own
    // Joint j sits at the end of its parent's bone.
    const double expected = lengths.at(s.name(p)) / 0.45 * 0.0254;
    for (int f = 0; f < positions.frameCount(); ++f) {
      const double length = metres * (positions.position(j, f) - positions.position(p, f)).norm();
      ASSERT_NEAR(length, expected, 1e-9 * expected) << s.name(p) << " frame " << f;
    }
    ++checked;
  }
  EXPECT_EQ(checked,
            27);  // every joint but the root and its three children (hip joints, lowerback)
  // The seven leaf bones end in end sites.
  const WorldMotion w = forwardKinematics(s, take.motion, {.rotations = true});
  const Trajectories ends = endSitePositions(s, take.motion, w);
  int e = 0;
  for (int j = 0; j < s.jointCount(); ++j) {
    if (!s.joint(j).endSite) continue;
    const double expected = lengths.at(s.name(j)) / 0.45 * 0.0254;
    for (int f = 0; f < positions.frameCount(); ++f)
      ASSERT_NEAR(metres * (ends.position(e, f) - positions.position(j, f)).norm(), expected,
                  1e-9 * expected)
          << s.name(j) << " frame " << f;
    ++e;
  }
  EXPECT_EQ(e, 7);
}

}  // namespace
}  // namespace trajex::core::io
