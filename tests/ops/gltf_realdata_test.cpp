// glTF export of the shared real takes, read back with the test's own reader
// (tests/support/gltf_reader.h: tinygltf's parser, then its own accessor decoding, sampling,
// node forward kinematics and skinning): every joint of every frame where `trajex positions
// --units m` puts it, the skinned bones on their joints, and the actors facing glTF's +Z.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "gltf_reader.h"
#include "js_tools.h"
#include "process.h"
#include "test_data.h"
#include "trajex/core/io/take_writer.h"
#include "trajex/core/joint_names.h"
#include "trajex/core/kinematics.h"
#include "trajex/ops/compose.h"
#include "trajex/ops/load.h"
#include "trajex/scene/scene.h"

namespace trajex::ops {
namespace {

namespace fs = std::filesystem;
using test::GltfFigure;
using test::GltfFile;

// The shared takes (README.txt of the data folder): CMU ASF/AMC, the CMU BVH conversions and
// the Bandai Namco BVH files, 16,204 frames in all.
const char* kTakes[] = {
    "asf-amc/02/02_01.amc",
    "asf-amc/02/02_03.amc",
    "asf-amc/02/02_04.amc",
    "asf-amc/02/02_05.amc",
    "asf-amc/86/86_01.amc",
    "asf-amc/86/86_09.amc",
    "bvh/cmu-cgspeed/131_01.bvh",
    "bvh/cmu-cgspeed/131_03.bvh",
    "bvh/cmu-other/02_01.bvh",
    "bvh/cmu-other/05_06.bvh",
    "bvh/bandai-namco/dataset-1_walk_normal_001.bvh",
    "bvh/bandai-namco/dataset-1_walk_childish_001.bvh",
    "bvh/bandai-namco/dataset-1_punch_normal_001.bvh",
};

constexpr double kToleranceMetres = 1e-5;

core::io::Take loadTake(const std::string& path) {
  LoadRequest request;
  request.file = path;
  return load(request);
}

class GltfRealData : public ::testing::Test {
 protected:
  void SetUp() override { folder = test::freshTestFolder("gltf-real"); }
  void TearDown() override { fs::remove_all(folder); }

  fs::path folder;
};

// Each joint's world position in the file at every key time against `expected` (file units ×
// `metres`): the largest distance in metres and where.
struct Worst {
  double error = 0;
  int frame = 0;
  std::string joint;
};
Worst compare(const GltfFile& file, const GltfFigure& figure, const core::Skeleton& skeleton,
              const core::Trajectories& expected) {
  const double metres = skeleton.lengthUnit().metresPerUnit;
  Worst worst;
  for (int f = 0; f < expected.frameCount(); ++f) {
    const std::vector<Eigen::Matrix4d> world = file.worldTransforms(figure.keyTimes.at(f));
    for (int j = 0; j < skeleton.jointCount(); ++j) {
      const Eigen::Vector3d g = world[figure.joints[j]].topRightCorner<3, 1>();
      const double e = (g - metres * expected.position(j, f)).norm();
      if (e > worst.error) worst = {e, f, skeleton.name(j)};
    }
  }
  return worst;
}

// The figure of the take: its joints are the skeleton's, in order, by name.
void expectSameJoints(const GltfFile& file, const GltfFigure& figure,
                      const core::Skeleton& skeleton) {
  ASSERT_EQ(static_cast<int>(figure.joints.size()), skeleton.jointCount());
  for (int j = 0; j < skeleton.jointCount(); ++j)
    ASSERT_EQ(file.model().nodes[figure.joints[j]].name, skeleton.name(j));
}

// Every key time is k × frame time rounded to float, once per frame.
void expectFrameTimes(const GltfFigure& figure, const core::Motion& motion) {
  ASSERT_EQ(static_cast<int>(figure.keyTimes.size()), motion.frameCount());
  for (int f = 0; f < motion.frameCount(); ++f)
    ASSERT_EQ(figure.keyTimes[f], static_cast<float>(f * motion.frameTime())) << "frame " << f;
}

TEST_F(GltfRealData, EveryJointOnEveryFrameIsWhereTrajexPositionsPutsIt) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  double worstOverall = 0;
  std::vector<std::string> written;
  for (const char* path : kTakes) {
    SCOPED_TRACE(path);
    const core::io::Take take = loadTake(dir + "/" + path);
    // .glb for every take, .gltf (the buffer as a data URI) for one of each source; named
    // after the take's path, since two sources hold a 02_01.
    const std::string stem =
        fs::path(path).parent_path().filename().string() + "_" + fs::path(path).stem().string();
    std::vector<std::string> outputs = {(folder / (stem + ".glb")).string()};
    for (const char* withJson :
         {"02_02_01", "cmu-cgspeed_131_01", "bandai-namco_dataset-1_punch_normal_001"})
      if (stem == withJson) outputs.push_back((folder / (stem + ".gltf")).string());
    const core::Trajectories expected = positions(take);
    for (const std::string& output : outputs) {
      core::io::writeTake(output, take.skeleton, take.motion);
      written.push_back(output);
      const GltfFile file(output);
      ASSERT_EQ(file.figures().size(), 1u);
      const GltfFigure& figure = file.figures()[0];
      expectSameJoints(file, figure, take.skeleton);
      expectFrameTimes(figure, take.motion);
      const Worst worst = compare(file, figure, take.skeleton, expected);
      EXPECT_LE(worst.error, kToleranceMetres)
          << output << ": " << worst.joint << " at frame " << worst.frame;
      worstOverall = std::max(worstOverall, worst.error);
      std::cout << fs::path(output).filename().string() << ": " << take.motion.frameCount()
                << " frames, worst " << worst.error * 1e6 << " µm (" << worst.joint << ", frame "
                << worst.frame << ")\n";
    }
  }
  RecordProperty("worst_error_m", std::to_string(worstOverall));
  // And every one of those files passes the Khronos glTF-Validator.
  TRAJEX_REQUIRE_JS_TOOLS();
  test::expectValidGltf(written);
}

// A rigid link: the child's translation from its parent stays within 1 µm of the first frame's
// (the writer's rule, restated here), and the bone is at least 1 mm long.
bool rigidBone(const core::io::Take& take, int j) {
  const double metres = take.skeleton.lengthUnit().metresPerUnit;
  const Eigen::Vector3d first = take.motion.localTranslation(j, 0);
  if (first.norm() * metres < 1e-3) return false;
  for (int f = 1; f < take.motion.frameCount(); ++f)
    if ((take.motion.localTranslation(j, f) - first).norm() * metres > 1e-6) return false;
  return true;
}

// The skinned bone meshes follow the skeleton: every vertex, skinned by the file's joints at
// the key time, keeps its distance to the joint it is skinned to, to that joint's children on
// rigid bones and to its end site (so its bone carries it rigidly), and every rigid bone and
// end site has a vertex at each end of it that lands on the joints trajex computes — so the
// midpoint between them stays on the bone's midpoint.
TEST_F(GltfRealData, SkinnedBonesFollowTheirJoints) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  for (const char* path : kTakes) {
    SCOPED_TRACE(path);
    const core::io::Take take = loadTake(dir + "/" + path);
    const core::Skeleton& s = take.skeleton;
    const double metres = s.lengthUnit().metresPerUnit;
    const std::string output = (folder / "take.glb").string();
    core::io::writeTake(output, s, take.motion);
    const GltfFile file(output);
    const GltfFigure& figure = file.figures().at(0);
    ASSERT_GE(figure.meshNode, 0);
    const core::WorldMotion world = core::forwardKinematics(s, take.motion, {.rotations = true});
    const core::Trajectories sites = core::endSitePositions(s, take.motion, world);
    std::vector<int> siteOf(s.jointCount(), -1);
    for (int j = 0, e = 0; j < s.jointCount(); ++j)
      if (s.joint(j).endSite) siteOf[j] = e++;
    // The points each joint's vertices keep their distance to, at frame f, in metres.
    auto anchors = [&](int j, int f) {
      std::vector<Eigen::Vector3d> points = {metres * world.positions.position(j, f)};
      for (int c : s.children(j))
        if (rigidBone(take, c)) points.push_back(metres * world.positions.position(c, f));
      if (siteOf[j] >= 0) points.push_back(metres * sites.position(siteOf[j], f));
      return points;
    };
    const int last = take.motion.frameCount() - 1;
    const std::vector<test::SkinnedVertex> bind =
        file.skinnedVertices(figure, file.worldTransforms(figure.keyTimes[0]));
    int bones = 0;
    for (int j = 0; j < s.jointCount(); ++j)
      bones += (s.parent(j) >= 0 && rigidBone(take, j)) +
               (s.joint(j).endSite && s.joint(j).endSite->norm() * metres >= 1e-3);
    EXPECT_EQ(static_cast<int>(bind.size()), 24 * bones);
    for (const int f : {0, last / 3, 2 * last / 3, last}) {
      SCOPED_TRACE(f);
      const std::vector<test::SkinnedVertex> v =
          file.skinnedVertices(figure, file.worldTransforms(figure.keyTimes[f]));
      double worst = 0;
      for (std::size_t i = 0; i < v.size(); ++i) {
        ASSERT_EQ(v[i].weight, 1.0);
        ASSERT_EQ(v[i].weightSum, 1.0);
        const std::vector<Eigen::Vector3d> now = anchors(v[i].joint, f);
        const std::vector<Eigen::Vector3d> then = anchors(v[i].joint, 0);
        for (std::size_t a = 0; a < now.size(); ++a)
          worst = std::max(worst,
                           std::abs((v[i].skinned - now[a]).norm() - (v[i].bind - then[a]).norm()));
      }
      EXPECT_LE(worst, kToleranceMetres);
      // Both tips of every bone: a vertex skinned to the parent sitting on each end at the bind
      // pose, and on each end now.
      auto tipsFollow = [&](int joint, const Eigen::Vector3d& start0, const Eigen::Vector3d& end0,
                            const Eigen::Vector3d& start, const Eigen::Vector3d& end) {
        bool startFound = false, endFound = false;
        for (std::size_t i = 0; i < v.size(); ++i) {
          if (v[i].joint != joint) continue;
          if ((v[i].bind - start0).norm() < 1e-5) {
            startFound = true;
            EXPECT_LE((v[i].skinned - start).norm(), kToleranceMetres);
          }
          if ((v[i].bind - end0).norm() < 1e-5) {
            endFound = true;
            EXPECT_LE((v[i].skinned - end).norm(), kToleranceMetres);
          }
        }
        EXPECT_TRUE(startFound && endFound) << s.name(joint);
      };
      for (int j = 0; j < s.jointCount(); ++j) {
        const int p = s.parent(j);
        if (p >= 0 && rigidBone(take, j))
          tipsFollow(
              p, metres * world.positions.position(p, 0), metres * world.positions.position(j, 0),
              metres * world.positions.position(p, f), metres * world.positions.position(j, f));
        if (siteOf[j] >= 0 && s.joint(j).endSite->norm() * metres >= 1e-3)
          tipsFollow(j, metres * world.positions.position(j, 0),
                     metres * sites.position(siteOf[j], 0), metres * world.positions.position(j, f),
                     metres * sites.position(siteOf[j], f));
      }
    }
  }
}

// glTF's axes: +Y up, +Z forward, right-handed (-X is the figure's right). The walks travel
// towards +Z with the left hip at +X of the right, and the head above the feet; written as
// they are, without a turn or a mirror.
TEST_F(GltfRealData, WalksFacePlusZWithTheLeftHipAtPlusX) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  for (const char* path : {"asf-amc/02/02_01.amc", "bvh/bandai-namco/dataset-1_walk_normal_001.bvh",
                           "bvh/cmu-other/02_01.bvh"}) {
    SCOPED_TRACE(path);
    const core::io::Take take = loadTake(dir + "/" + path);
    const std::string output = (folder / "walk.glb").string();
    core::io::writeTake(output, take.skeleton, take.motion);
    const GltfFile file(output);
    const GltfFigure& figure = file.figures().at(0);
    const int leftHip = core::landmarkJoint(take.skeleton, "left hip").value();
    const int rightHip = core::landmarkJoint(take.skeleton, "right hip").value();
    const int head = core::landmarkJoint(take.skeleton, "head").value();
    const int leftAnkle = core::landmarkJoint(take.skeleton, "left ankle").value();
    const int pelvis = core::landmarkJoint(take.skeleton, "pelvis").value();
    auto at = [&](int frame, int joint) -> Eigen::Vector3d {
      return file.worldTransforms(figure.keyTimes[frame])[figure.joints[joint]]
          .topRightCorner<3, 1>();
    };
    const int last = take.motion.frameCount() - 1;
    EXPECT_GT(at(last, pelvis).z() - at(0, pelvis).z(), 1.0);  // metres walked along +Z
    for (const int f : {0, last / 2, last}) {
      EXPECT_GT(at(f, leftHip).x(), at(f, rightHip).x() + 0.05) << f;
      EXPECT_GT(at(f, head).y(), at(f, leftAnkle).y() + 1.0) << f;
    }
  }
}

// A scene of two characters (an adult and a 6-year-old synchronised beside it, 1 m to the
// side), each its own figure with its own root node and skin, both where compose puts them.
TEST_F(GltfRealData, AComposedSceneHoldsEveryCharacterWhereComposePutsIt) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const std::string scenePath = (folder / "scene.json").string();
  const std::string take = dir + "/asf-amc/02/02_01.amc";
  const scene::Scene s =
      scene::parseScene(R"({"characters": [{"name": "adult", "file": ")" + take +
                            R"("}, {"name": "child", "file": ")" + take +
                            R"(", "offset": [18, 0, 0], "retarget": {"to": "child", "age": 6}}]})",
                        scenePath);
  const ComposeResult result = compose(s);
  ASSERT_EQ(result.characters.size(), 2u);
  std::vector<core::io::GltfCharacter> characters;
  for (const ComposedCharacter& c : result.characters)
    characters.push_back({c.name, &c.take.skeleton, &c.take.motion});
  const std::string output = (folder / "scene.glb").string();
  core::io::writeTakes(output, characters, "scene");
  const GltfFile file(output);
  ASSERT_EQ(file.figures().size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const ComposedCharacter& c = result.characters[i];
    const GltfFigure& figure = file.figures()[i];
    EXPECT_EQ(figure.name, c.name);
    expectSameJoints(file, figure, c.take.skeleton);
    expectFrameTimes(figure, c.take.motion);
    const Worst worst = compare(file, figure, c.take.skeleton,
                                core::jointPositions(c.take.skeleton, c.take.motion));
    EXPECT_LE(worst.error, kToleranceMetres)
        << c.name << ": " << worst.joint << " at frame " << worst.frame;
    std::cout << "scene " << c.name << ": worst " << worst.error * 1e6 << " µm\n";
  }
  EXPECT_NE(file.figures()[0].skin, file.figures()[1].skin);
  EXPECT_NE(file.figures()[0].meshNode, file.figures()[1].meshNode);
  TRAJEX_REQUIRE_JS_TOOLS();
  test::expectValidGltf({output});
}

}  // namespace
}  // namespace trajex::ops
