// glTF export on small takes made here and the bundled walk: what the file holds, read back with
// the test's own reader (tests/support/gltf_reader.h), never with the writer's code.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gltf_reader.h"
#include "process.h"
#include "test_data.h"
#include "trajex/core/error.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/io/gltf.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/io/take_writer.h"
#include "trajex/core/kinematics.h"

namespace trajex::core::io {
namespace {

namespace fs = std::filesystem;
using test::GltfFile;

class Gltf : public ::testing::Test {
 protected:
  void SetUp() override { dir = test::freshTestFolder("gltf"); }
  void TearDown() override { fs::remove_all(dir); }

  // The take written to NAME (.glb or .gltf) and read back.
  GltfFile roundTrip(const Take& take, const std::string& name) {
    const std::string path = (dir / name).string();
    writeTake(path, take.skeleton, take.motion);
    return GltfFile(path);
  }

  fs::path dir;
};

// The largest distance, in metres, between each joint's world position in the file at every key
// time and trajex's forward kinematics of the take.
double worstPositionError(const GltfFile& file, const test::GltfFigure& figure, const Take& take) {
  const Trajectories p = jointPositions(take.skeleton, take.motion);
  const double metres = take.skeleton.lengthUnit().metresPerUnit;
  double worst = 0;
  for (int f = 0; f < take.motion.frameCount(); ++f) {
    const auto world = file.worldTransforms(figure.keyTimes.at(f));
    for (int j = 0; j < take.skeleton.jointCount(); ++j) {
      const Eigen::Vector3d g = world[figure.joints[j]].topRightCorner<3, 1>();
      worst = std::max(worst, (g - metres * p.position(j, f)).norm());
    }
  }
  return worst;
}

// Two roots, one with an end site only, a joint without channels, rotations past 180° between
// frames and a translated second root.
const char* kTwoRoots =
    "HIERARCHY\n"
    "ROOT a\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
    "Yrotation\n"
    "JOINT b\n{\nOFFSET 0 10 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "JOINT c\n{\nOFFSET 0 0 8\nCHANNELS 0\nEnd Site\n{\nOFFSET 0 0 4\n}\n}\n}\n}\n"
    "ROOT d\n{\nOFFSET 30 0 0\nCHANNELS 3 Xposition Yposition Zposition\n"
    "End Site\n{\nOFFSET 0 5 0\n}\n}\n"
    "MOTION\nFrames: 4\nFrame Time: 0.1\n"
    "0 0 0 0 0 0 0 0 0 30 0 0\n"
    "1 2 3 170 10 20 45 0 0 31 0 0\n"
    "2 4 6 -170 20 40 90 0 10 32 1 0\n"
    "3 6 9 -10 30 60 180 20 0 33 2 0\n";

TEST_F(Gltf, EveryJointOfTwoRootsIsWhereTrajexPutsIt) {
  Take take = parseBvh(kTwoRoots, "two_roots.bvh");
  for (const char* name : {"two_roots.glb", "two_roots.gltf"}) {
    const GltfFile file = roundTrip(take, name);
    ASSERT_EQ(file.figures().size(), 1u) << name;
    const test::GltfFigure& figure = file.figures()[0];
    EXPECT_EQ(figure.name, "two_roots");
    ASSERT_EQ(figure.joints.size(), 4u);
    for (int j = 0; j < 4; ++j)
      EXPECT_EQ(file.model().nodes[figure.joints[j]].name, take.skeleton.name(j));
    // Both roots are children of the character's node; c (no channels) is not animated.
    EXPECT_EQ(file.model().nodes[figure.node].children,
              (std::vector<int>{figure.joints[0], figure.joints[3]}));
    EXPECT_LE(worstPositionError(file, figure, take), 1e-6) << name;
    EXPECT_EQ(file.model().animations.at(0).name, "two_roots");
  }
}

TEST_F(Gltf, KeyTimesAreTheFrameTimesInFloatWithBounds) {
  const Take take = parseBvh(kTwoRoots, "t.bvh");
  const GltfFile file = roundTrip(take, "t.glb");
  const tinygltf::Model& m = file.model();
  const tinygltf::AnimationSampler& s = m.animations.at(0).samplers.at(0);
  EXPECT_EQ(s.interpolation, "LINEAR");
  const std::vector<double> times = test::accessorValues(m, s.input);
  ASSERT_EQ(times.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(times[k], static_cast<float>(k * 0.1)) << k;
  EXPECT_EQ(m.accessors[s.input].minValues, std::vector<double>{0.0});
  EXPECT_EQ(m.accessors[s.input].maxValues, std::vector<double>{static_cast<float>(0.3)});
  // Every sampler of the figure runs on those times; rotations are unit quaternions whose
  // neighbours never differ in sign (so interpolation turns the short way).
  for (const tinygltf::AnimationSampler& sampler : m.animations[0].samplers) {
    EXPECT_EQ(sampler.input, s.input);
    if (test::components(m, sampler.output) != 4) continue;
    const std::vector<double> q = test::accessorValues(m, sampler.output);
    for (std::size_t k = 0; k + 4 <= q.size(); k += 4) {
      const Eigen::Vector4d now(q[k], q[k + 1], q[k + 2], q[k + 3]);
      EXPECT_NEAR(now.norm(), 1.0, 1e-6);
      if (k >= 4) {
        const Eigen::Vector4d before(q[k - 4], q[k - 3], q[k - 2], q[k - 1]);
        EXPECT_GE(now.dot(before), 0.0) << "key " << k / 4;
      }
    }
  }
}

TEST_F(Gltf, SamplersForRotationsAndForTranslationsThatMove) {
  const Take take = parseBvh(kTwoRoots, "t.bvh");
  const GltfFile file = roundTrip(take, "t.glb");
  const tinygltf::Model& m = file.model();
  const std::vector<int>& joints = file.figures()[0].joints;
  std::vector<std::string> channels;
  for (const tinygltf::AnimationChannel& c : m.animations.at(0).channels) {
    const auto at = std::find(joints.begin(), joints.end(), c.target_node);
    ASSERT_NE(at, joints.end());
    channels.push_back(take.skeleton.name(static_cast<int>(at - joints.begin())) + "." +
                       c.target_path);
  }
  EXPECT_EQ(channels, (std::vector<std::string>{"a.rotation", "a.translation", "b.rotation",
                                                "d.translation"}));
}

TEST_F(Gltf, TheBundledWalkInMetresWithASkinnedOctahedronPerBone) {
  const Take take = readTake(test::projectDataDir() + "/demo/walk.bvh");
  const GltfFile file = roundTrip(take, "walk.glb");
  const test::GltfFigure& figure = file.figures().at(0);
  EXPECT_LE(worstPositionError(file, figure, take), 1e-5);
  ASSERT_GE(figure.meshNode, 0);
  // The mesh node is a root of the scene without a transform; the skin lists the joints in
  // joint order with one inverse bind matrix each.
  const tinygltf::Node& mesh = file.model().nodes[figure.meshNode];
  EXPECT_TRUE(mesh.translation.empty() && mesh.rotation.empty() && mesh.matrix.empty());
  const tinygltf::Skin& skin = file.model().skins.at(figure.skin);
  EXPECT_EQ(skin.joints, figure.joints);
  EXPECT_EQ(file.model().accessors.at(skin.inverseBindMatrices).count, figure.joints.size());
  // 24 vertices (8 flat triangles) per bone: one per joint with a parent and one per end site,
  // but for links shorter than 1 mm.
  const auto world0 = file.worldTransforms(0);
  const auto vertices = file.skinnedVertices(figure, world0);
  const double metres = take.skeleton.lengthUnit().metresPerUnit;
  int bones = 0;
  for (int j = 0; j < take.skeleton.jointCount(); ++j) {
    const Joint& joint = take.skeleton.joint(j);
    bones += joint.parent >= 0 && joint.offset.norm() * metres >= 1e-3;
    bones += joint.endSite && joint.endSite->norm() * metres >= 1e-3;
  }
  EXPECT_EQ(static_cast<int>(vertices.size()), 24 * bones);
  for (const test::SkinnedVertex& v : vertices) {
    EXPECT_EQ(v.weight, 1.0);
    EXPECT_EQ(v.weightSum, 1.0);
    // At the bind pose (the first frame) skinning leaves every vertex where it is.
    EXPECT_LE((v.skinned - v.bind).norm(), 1e-6);
  }
  // Faces wind counter-clockwise seen from outside: each face's normal points away from the
  // line through the bone's two tips.
  const tinygltf::Primitive& p = file.model().meshes.at(mesh.mesh).primitives.at(0);
  const std::vector<double> normals = test::accessorValues(file.model(), p.attributes.at("NORMAL"));
  for (std::size_t b = 0; b < vertices.size(); b += 24) {
    // The bone's tips: its two vertices farthest apart.
    Eigen::Vector3d start = vertices[b].bind, end = vertices[b + 1].bind;
    double longest = -1;
    for (std::size_t u = b; u < b + 24; ++u)
      for (std::size_t w = u + 1; w < b + 24; ++w)
        if ((vertices[u].bind - vertices[w].bind).norm() > longest) {
          longest = (vertices[u].bind - vertices[w].bind).norm();
          start = vertices[u].bind;
          end = vertices[w].bind;
        }
    const Eigen::Vector3d axis = (end - start).normalized();
    for (std::size_t t = b; t < b + 24; t += 3) {
      const Eigen::Vector3d a = vertices[t].bind, c = vertices[t + 1].bind,
                            d = vertices[t + 2].bind;
      const Eigen::Vector3d n = (c - a).cross(d - a).normalized();
      EXPECT_LE(
          (n - Eigen::Vector3d(normals[3 * t], normals[3 * t + 1], normals[3 * t + 2])).norm(),
          1e-5);
      const Eigen::Vector3d centroid = (a + c + d) / 3;
      const Eigen::Vector3d radial = centroid - start - axis * axis.dot(centroid - start);
      EXPECT_GT(n.dot(radial), 0) << "face " << (t - b) / 3 << " of bone " << b / 24;
    }
  }
}

TEST_F(Gltf, AsfTakesAreWrittenWithTheirOwnAxesAndDofs) {
  // tests/data/hostile/tiny.asf: bone axes that are not the identity, so the local rotation is
  // C·M·C⁻¹, written as it is (glTF needs no BVH layout).
  ReadOptions options;
  options.skeletonPath = test::testDataDir() + "/hostile/tiny.asf";
  const Take take = readTake(test::testDataDir() + "/hostile/tiny.amc", options);
  ASSERT_FALSE(take.skeleton.isBvhCompatible());
  const GltfFile file = roundTrip(take, "tiny.gltf");
  EXPECT_LE(worstPositionError(file, file.figures().at(0), take), 1e-6);
}

TEST_F(Gltf, AOneFrameTakeHoldsItsPoseWithStepSamplers) {
  const Take take = parseBvh(
      "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 10 0\n}\n}\nMOTION\nFrames: 1\nFrame Time: "
      "0.04\n1 2 3 10 20 30\n",
      "one.bvh");
  const GltfFile file = roundTrip(take, "one.glb");
  for (const tinygltf::AnimationSampler& s : file.model().animations.at(0).samplers)
    EXPECT_EQ(s.interpolation, "STEP");
  EXPECT_LE(worstPositionError(file, file.figures().at(0), take), 1e-6);
}

TEST_F(Gltf, ChainsOfMoreThan256JointsUseShortJointIndices) {
  std::ostringstream text;
  const int n = 300;
  text << "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition "
          "Zrotation Xrotation Yrotation\n";
  for (int j = 1; j < n; ++j)
    text << "JOINT j" << j << "\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n";
  text << "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (int j = 0; j < n; ++j) text << "}\n";
  text << "MOTION\nFrames: 2\nFrame Time: 0.01\n";
  for (int f = 0; f < 2; ++f) {
    text << "0 0 0 0 0 0";
    for (int j = 1; j < n; ++j) text << " " << f * 0.5 << " " << f * 0.3 << " 0";
    text << "\n";
  }
  const Take take = parseBvh(text.str(), "chain.bvh");
  const GltfFile file = roundTrip(take, "chain.glb");
  const test::GltfFigure& figure = file.figures().at(0);
  const tinygltf::Primitive& p =
      file.model().meshes.at(file.model().nodes[figure.meshNode].mesh).primitives.at(0);
  EXPECT_EQ(file.model().accessors[p.attributes.at("JOINTS_0")].componentType,
            TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
  // The chain is 300 bones long (in CMU's guessed unit or not): positions still agree.
  EXPECT_LE(worstPositionError(file, figure, take), 1e-5);
  const auto vertices = file.skinnedVertices(figure, file.worldTransforms(figure.keyTimes[1]));
  EXPECT_EQ(vertices.back().joint, n - 1);
}

TEST_F(Gltf, NamesThatAreNotUtf8AreWrittenWithReplacementCharacters) {
  std::string text = kTwoRoots;
  text.replace(text.find("JOINT b"), 7, "JOINT Sp\xFFine\xC3");
  const Take take = parseBvh(text, "names.bvh");
  const GltfFile file = roundTrip(take, "names.gltf");
  EXPECT_EQ(file.model().nodes[file.figures()[0].joints[1]].name, "Sp\xEF\xBF\xBDine\xEF\xBF\xBD");
}

TEST_F(Gltf, TheContainerFollowsTheExtension) {
  const Take take = parseBvh(kTwoRoots, "t.bvh");
  writeTake((dir / "a.GLB").string(), take.skeleton, take.motion);
  writeTake((dir / "b.gltf").string(), take.skeleton, take.motion);
  std::ifstream glb(dir / "a.GLB", std::ios::binary);
  char header[8] = {};
  glb.read(header, 8);
  EXPECT_EQ(std::string(header, 4), "glTF");
  EXPECT_EQ(header[4], 2);  // version 2, little-endian
  std::ifstream gltf(dir / "b.gltf");
  std::stringstream json;
  json << gltf.rdbuf();
  EXPECT_EQ(json.str().front(), '{');
  EXPECT_NE(json.str().find("\"uri\": \"data:application/octet-stream;base64,"), std::string::npos);
  EXPECT_EQ(gltfContainerFor("x.glb"), GltfContainer::Binary);
  EXPECT_EQ(gltfContainerFor("x.gltf"), GltfContainer::Json);
  EXPECT_FALSE(gltfContainerFor("x.bvh"));
  // Anything else is BVH, as before.
  writeTake((dir / "c.bvh").string(), take.skeleton, take.motion);
  EXPECT_EQ(readTake((dir / "c.bvh").string()).motion.frameCount(), 4);
}

TEST_F(Gltf, SeveralCharactersAreFiguresOfTheirOwn) {
  const Take a = parseBvh(kTwoRoots, "a.bvh");
  const Take walk = readTake(test::projectDataDir() + "/demo/walk.bvh");
  const std::vector<GltfCharacter> characters = {{"first", &a.skeleton, &a.motion},
                                                 {"walk", &walk.skeleton, &walk.motion}};
  const std::string path = (dir / "scene.glb").string();
  writeTakes(path, characters, "scene");
  const GltfFile file(path);
  ASSERT_EQ(file.figures().size(), 2u);
  EXPECT_EQ(file.figures()[0].name, "first");
  EXPECT_EQ(file.figures()[1].name, "walk");
  EXPECT_NE(file.figures()[0].skin, file.figures()[1].skin);
  EXPECT_EQ(file.model().animations.size(), 1u);
  EXPECT_EQ(file.model().materials.size(), 2u);
  EXPECT_NE(file.model().materials[0].pbrMetallicRoughness.baseColorFactor,
            file.model().materials[1].pbrMetallicRoughness.baseColorFactor);
  EXPECT_LE(worstPositionError(file, file.figures()[0], a), 1e-6);
  EXPECT_LE(worstPositionError(file, file.figures()[1], walk), 1e-5);
  EXPECT_THROW(writeTakes((dir / "scene.bvh").string(), characters, "scene"), std::logic_error);
}

TEST_F(Gltf, ATakeWithoutFramesIsRefusedAndLeavesNoFile) {
  const Take take = parseBvh(kTwoRoots, "t.bvh");
  const Motion empty = take.motion.slice(0, 0);
  const std::string path = (dir / "empty.glb").string();
  try {
    writeTake(path, take.skeleton, empty);
    ADD_FAILURE() << "a take without frames was written";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("no frames"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(GltfKeyTimes, TwoFramesOnOneFloatTimeAreAnInputError) {
  EXPECT_EQ(gltfKeyTimes(3, 0.5), (std::vector<float>{0.0f, 0.5f, 1.0f}));
  // A frame time just below 2^-7 s: floats from 65.536 s on are 2^-7 s apart, more than a
  // frame, so frames 8,473,349 and 8,473,350 round to one time. At 120 fps times rise up to
  // trajex's limit of ten million frames.
  const double frameTime = 0.99 / 128;
  EXPECT_NO_THROW(gltfKeyTimes(8'000'000, frameTime));
  EXPECT_NO_THROW(gltfKeyTimes(10'000'000, 1.0 / 120));
  try {
    (void)gltfKeyTimes(9'000'000, frameTime);
    ADD_FAILURE() << "colliding key times were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("32-bit floats, and frames 8473349 and 8473350"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace trajex::core::io
