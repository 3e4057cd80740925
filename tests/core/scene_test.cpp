#include "trajex/scene/scene.h"

#include <gtest/gtest.h>

#include "test_data.h"
#include "trajex/core/error.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/ops/compose.h"

namespace trajex::scene {
namespace {

std::string messageOf(const std::string& json) {
  try {
    parseScene(json, "/tmp/s/scene.json");
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "/tmp/s/scene.json");
    return e.message();
  }
  return "(no error)";
}

TEST(Scene, ParsesCharactersWithPathsRelativeToTheScene) {
  const Scene s = parseScene(R"({"characters": [
      {"name": "a", "file": "walk.bvh", "offset": [1, 2, 3], "heading_deg": 90, "time_offset_s": 0.5},
      {"file": "/data/x.amc", "skeleton": "x.asf", "retarget": {"to": "child", "age": 6, "method": "naive"},
       "exaggerate": {"amount": 0.01, "sigma": "6f", "keep_feet": false}}]})",
                             "/tmp/s/scene.json");
  ASSERT_EQ(s.characters.size(), 2u);
  EXPECT_EQ(s.characters[0].file, "/tmp/s/walk.bvh");
  EXPECT_EQ(s.characters[0].offset[2], 3);
  EXPECT_EQ(s.characters[0].headingDeg, 90);
  EXPECT_EQ(s.characters[1].name, "character2");
  EXPECT_EQ(s.characters[1].file, "/data/x.amc");
  EXPECT_EQ(s.characters[1].skeleton, "/tmp/s/x.asf");
  ASSERT_TRUE(s.characters[1].retarget);
  EXPECT_EQ(s.characters[1].retarget->method, core::RetargetMethod::Naive);
  ASSERT_TRUE(s.characters[1].exaggerate);
  EXPECT_FALSE(s.characters[1].exaggerate->keepFeet);
}

TEST(Scene, WrittenScenesReadBackTheSame) {
  const Scene s = parseScene(R"({"characters": [
      {"name": "a", "file": "walk.bvh", "offset": [1, 2, 3], "heading_deg": 90, "time_offset_s": 0.5},
      {"name": "b", "file": "/data/x.amc", "skeleton": "sub/x.asf", "fps": 60,
       "retarget": {"to": "child", "height": 1.2, "method": "velocity", "velocity_ratio": 0.8},
       "exaggerate": {"amount": 0.01, "sigma": "6f", "mode": "seed", "keep_feet": false}}],
      "contacts": [{"a": "a", "joint_a": "lwrist", "b": "b", "joint_b": "rwrist",
                    "frames": [10, 20], "weight": 50, "blend_s": 0.1}]})",
                             "/tmp/s/scene.json");
  // Written beside itself (paths stay relative) and elsewhere (paths become absolute).
  for (const char* where : {"/tmp/s/copy.json", "/elsewhere/copy.json"}) {
    SCOPED_TRACE(where);
    const std::string text = formatScene(s, where);
    if (std::string(where) == "/tmp/s/copy.json") {
      EXPECT_NE(text.find("\"walk.bvh\""), std::string::npos) << text;
    }
    const Scene r = parseScene(text, where);
    ASSERT_EQ(r.characters.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(r.characters[i].name, s.characters[i].name);
      EXPECT_EQ(r.characters[i].file, s.characters[i].file);
      EXPECT_EQ(r.characters[i].skeleton, s.characters[i].skeleton);
      EXPECT_EQ(r.characters[i].fps, s.characters[i].fps);
      EXPECT_EQ(r.characters[i].offset, s.characters[i].offset);
      EXPECT_EQ(r.characters[i].headingDeg, s.characters[i].headingDeg);
      EXPECT_EQ(r.characters[i].timeOffsetS, s.characters[i].timeOffsetS);
    }
    ASSERT_TRUE(r.characters[1].retarget && r.characters[1].exaggerate);
    EXPECT_EQ(r.characters[1].retarget->height, 1.2);
    EXPECT_EQ(r.characters[1].retarget->method, core::RetargetMethod::Velocity);
    EXPECT_EQ(r.characters[1].retarget->velocityRatio, 0.8);
    EXPECT_EQ(r.characters[1].exaggerate->mode, core::FilterMode::Seed);
    EXPECT_EQ(r.characters[1].exaggerate->sigma, "6f");
    EXPECT_FALSE(r.characters[1].exaggerate->keepFeet);
    ASSERT_EQ(r.contacts.size(), 1u);
    EXPECT_EQ(r.contacts[0].jointB, "rwrist");
    EXPECT_EQ(r.contacts[0].last, 20);
    EXPECT_EQ(r.contacts[0].weight, 50);
  }
}

TEST(Scene, EndPointStretchAndTargetsReadBackAndAreReached) {
  const std::string walk = test::projectDataDir() + "/demo/walk.bvh";
  const core::io::Take original = core::io::readTake(walk);
  const core::Trajectories p0 = core::jointPositions(original.skeleton, original.motion);
  const int lw = *original.skeleton.find("LeftWrist"), rw = *original.skeleton.find("RightWrist");
  // A target a hand's length beyond where the right wrist ends.
  const Eigen::Vector3d target = p0.position(rw, 220) + Eigen::Vector3d(4, 2, 1);
  const Scene s =
      parseScene(R"({"characters": [
      {"name": "a", "file": ")" +
                     walk + R"(",
       "exaggerate": {"stretch": 2, "joints": ["LeftWrist"], "frames": [100, 220],
                      "sigma_range": ["0.5f", "0.9f"]}},
      {"name": "b", "file": ")" +
                     walk + R"(",
       "exaggerate": {"targets": {"RightWrist": [)" +
                     std::to_string(target.x()) + ", " + std::to_string(target.y()) + ", " +
                     std::to_string(target.z()) + R"(]}, "frames": [100, 220]}}]})",
                 "/tmp/s/scene.json");
  const Scene r = parseScene(formatScene(s, "/tmp/s/scene.json"), "/tmp/s/scene.json");
  ASSERT_TRUE(r.characters[0].exaggerate && r.characters[1].exaggerate);
  EXPECT_EQ(r.characters[0].exaggerate->stretch, 2);
  EXPECT_EQ(r.characters[0].exaggerate->joints, std::vector<std::string>{"LeftWrist"});
  EXPECT_EQ(r.characters[0].exaggerate->first, 100);
  EXPECT_EQ(r.characters[0].exaggerate->last, 220);
  EXPECT_EQ(r.characters[0].exaggerate->sigma1, "0.5f");
  EXPECT_EQ(r.characters[0].exaggerate->sigma2, "0.9f");
  ASSERT_EQ(r.characters[1].exaggerate->targets.size(), 1u);
  EXPECT_NEAR(r.characters[1].exaggerate->targets[0].second[0], target.x(), 1e-5);
  // Built: the stretched wrist ends twice as far along its chord; the targeted one reaches its
  // target (up to the IK's tracking of an arm that must stay rigid).
  const auto built = ops::compose(s).characters;
  const core::Trajectories a = core::jointPositions(built[0].take.skeleton, built[0].take.motion);
  const Eigen::Vector3d chord = p0.position(lw, 220) - p0.position(lw, 100);
  const Eigen::Vector3d reached = a.position(lw, 220) - p0.position(lw, 100);
  EXPECT_NEAR(reached.dot(chord) / chord.squaredNorm(), 2.0, 0.15);
  const core::Trajectories b = core::jointPositions(built[1].take.skeleton, built[1].take.motion);
  EXPECT_LT((b.position(rw, 220) - target).norm(), 1.0);
  EXPECT_NE(messageOf(R"({"characters": [{"file": "w.bvh",
      "exaggerate": {"stretch": 2, "targets": {"a": [1, 2, 3]}, "joints": ["a"]}}]})")
                .find("not both"),
            std::string::npos);
}

TEST(Scene, InvalidScenesNameTheField) {
  EXPECT_NE(messageOf("{").find("not valid JSON"), std::string::npos);
  // Where the parser stopped: the JSON path of the value, and its line.
  const std::string overflow = "{\"characters\": [{\"file\": \"a.bvh\",\n \"fps\": 1e999}]}";
  EXPECT_EQ(messageOf(overflow),
            "not valid JSON at /characters/0/fps: number overflow parsing '1e999'");
  // A frame number beyond an int used to wrap: [0, 4294967396] read as [0, 100].
  EXPECT_EQ(messageOf(R"({"characters": [{"file": "a.bvh",
      "exaggerate": {"stretch": 2, "frames": [0, 4294967396]}}]})"),
            "/characters/0/exaggerate/frames: expected [first, last] whole frames, 0 <= first < "
            "last");
  try {
    parseScene(overflow, "s.json");
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.line(), 2);
  }
  EXPECT_EQ(messageOf("[]"), ": expected an object with \"characters\"");
  EXPECT_EQ(messageOf(R"({"characters": []})"),
            "/characters: expected a non-empty array of characters");
  EXPECT_EQ(messageOf(R"({"characters": [{}]})"),
            "/characters/0/file: missing (expected a string)");
  EXPECT_EQ(messageOf(R"({"characters": [{"file": "a.bvh", "offset": [1, 2]}]})"),
            "/characters/0/offset: expected three numbers [x, y, z]");
  EXPECT_EQ(messageOf(R"({"characters": [{"file": "a.bvh", "colour": "red"}]})"),
            "/characters/0/colour: unknown field");
  EXPECT_EQ(
      messageOf(
          R"({"characters": [{"file": "a.bvh"}, {"file": "b.bvh", "retarget": {"to": "child"}}]})"),
      "/characters/1/retarget: give exactly one of \"age\" and \"height\"");
  EXPECT_EQ(
      messageOf(R"({"characters": [{"file": "a.bvh", "retarget": {"to": "child", "age": 1}}]})"),
      "/characters/0/retarget/age: expected a number from 2 to 99");
  EXPECT_EQ(
      messageOf(R"({"characters": [{"file": "a.bvh", "retarget": {"to": "robot", "age": 6}}]})"),
      "/characters/0/retarget/to: only \"child\" is supported");
  EXPECT_NE(messageOf(R"({"characters": [{"file": "a.bvh", "exaggerate": {"sigma": "0.5"}}]})")
                .find("/characters/0/exaggerate/sigma: the filter width '0.5' needs a unit"),
            std::string::npos);
  EXPECT_EQ(
      messageOf(
          R"({"characters": [{"name": "x", "file": "a.bvh"}, {"name": "x", "file": "b.bvh"}]})"),
      "/characters/1/name: name 'x' is used twice");
  EXPECT_EQ(messageOf(R"({"characters": [{"file": "a.bvh", "heading_deg": "north"}]})"),
            "/characters/0/heading_deg: expected a number");
}

TEST(Scene, ContactsNameCharactersThatExist) {
  const std::string two = R"({"name": "a", "file": "a.bvh"}, {"name": "b", "file": "b.bvh"})";
  EXPECT_EQ(messageOf(R"({"characters": [)" + two +
                      R"(], "contacts": [{"a": "a", "joint_a": "x", "b": "c", "joint_b": "y"}]})"),
            "/contacts/0: no character is named 'c'");
  EXPECT_EQ(messageOf(R"({"characters": [)" + two +
                      R"(], "contacts": [{"a": "a", "joint_a": "x", "b": "a", "joint_b": "y"}]})"),
            "/contacts/0: a contact ties two different characters");
  EXPECT_EQ(
      messageOf(
          R"({"characters": [)" + two +
          R"(], "contacts": [{"a": "a", "joint_a": "x", "b": "b", "joint_b": "y", "frames": [5, 2]}]})"),
      "/contacts/0/frames: expected [first, last] whole frames, 0 <= first <= last");
  EXPECT_EQ(messageOf(R"({"characters": [)" + two +
                      R"(], "contacts": [{"a": "a", "b": "b", "joint_b": "y"}]})"),
            "/contacts/0/joint_a: missing (expected a string)");
}

TEST(Scene, HandInHandClosesTheGap) {
  const std::string walk = test::projectDataDir() + "/demo/walk.bvh";
  const Scene s =
      parseScene(R"({"characters": [{"name": "adult", "file": ")" + walk + R"("},
      {"name": "child", "file": ")" +
                     walk + R"(", "offset": [11, 0, 0], "retarget": {"to": "child", "age": 6}}],
      "contacts": [{"a": "adult", "joint_a": "LeftWrist", "b": "child", "joint_b": "RightWrist"}]})",
                 "scene.json");
  const ops::ComposeResult composed = ops::compose(s);
  const std::vector<ops::ComposedCharacter>& c = composed.characters;
  const std::vector<ops::ContactReport>& reports = composed.contacts;
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_GT(reports[0].gapBeforeMean, 5.0);  // about 40 cm apart when walking side by side
  EXPECT_LT(reports[0].gapAfterMean, 0.1 * reports[0].gapBeforeMean);
  // Both stay rigid and keep walking: the child's root still covers the adult's path.
  const core::Trajectories a = core::jointPositions(c[0].take.skeleton, c[0].take.motion);
  const core::Trajectories b = core::jointPositions(c[1].take.skeleton, c[1].take.motion);
  const int last = a.frameCount() - 1;
  EXPECT_LT(std::abs((a.position(0, last) - a.position(0, 0)).z() -
                     (b.position(0, last) - b.position(0, 0)).z()),
            1.0);
}

TEST(Scene, PlacementTurnsShiftsAndDelaysTheCharacter) {
  const std::string walk = test::projectDataDir() + "/demo/walk.bvh";
  const Scene s = parseScene(
      R"({"characters": [{"name": "a", "file": ")" + walk + R"("},
      {"name": "b", "file": ")" +
          walk + R"(", "offset": [10, 0, 0], "heading_deg": 90, "time_offset_s": 0.5}]})",
      "scene.json");
  const std::vector<ops::ComposedCharacter> c = ops::compose(s).characters;
  ASSERT_EQ(c.size(), 2u);
  const core::Trajectories a = core::jointPositions(c[0].take.skeleton, c[0].take.motion);
  const core::Trajectories b = core::jointPositions(c[1].take.skeleton, c[1].take.motion);
  EXPECT_EQ(b.frameCount(), a.frameCount() + 60);  // 0.5 s at 120 fps of held first pose
  // Frame 60 of b is frame 0 of a, turned 90° about y and moved 10 along x.
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(core::degToRad(90), Eigen::Vector3d::UnitY()));
  for (int j = 0; j < a.jointCount(); ++j)
    EXPECT_LT((b.position(j, 60) - (turn * a.position(j, 0) + Eigen::Vector3d(10, 0, 0))).norm(),
              1e-9);
  EXPECT_LT((b.position(0, 0) - b.position(0, 60)).norm(), 1e-12);
}

}  // namespace
}  // namespace trajex::scene
