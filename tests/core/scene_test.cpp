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
                      "sigma_range": ["0.5f", "0.9f"], "keep_feet": false}},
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
  // Built: the stretched wrist ends twice as far along its chord (a second of walking: the body
  // is pulled along, its feet free); the targeted one reaches its target.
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

// The gap between a contact's joints on frame f of the composed characters, in file units.
double contactGap(const ops::ComposeResult& composed, const std::string& ja, const std::string& jb,
                  int f) {
  const ops::ComposedCharacter& a = composed.characters[0];
  const ops::ComposedCharacter& b = composed.characters[1];
  const core::Trajectories pa = core::jointPositions(a.take.skeleton, a.take.motion);
  const core::Trajectories pb = core::jointPositions(b.take.skeleton, b.take.motion);
  return (pa.position(*a.take.skeleton.find(ja), f) - pb.position(*b.take.skeleton.find(jb), f))
      .norm();
}

// A contact over the whole take (the default range) is held on every frame, the first and the
// last included, and has no blend at all.
TEST(Scene, HandInHandIsHeldOnEveryFrame) {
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
  const ops::ContactReport& r = reports[0];
  const int last = c[0].take.motion.frameCount() - 1;
  EXPECT_EQ(r.first, 0);
  EXPECT_EQ(r.last, last);
  EXPECT_EQ(r.blendInFirst, 0);
  EXPECT_EQ(r.blendOutLast, last);
  EXPECT_EQ(r.blend.frames, 0);
  EXPECT_EQ(r.held.frames, last + 1);
  // The demo walk is in CMU units (inches / 0.45).
  EXPECT_NEAR(r.metresPerUnit, 0.0254 / 0.45, 1e-12);
  EXPECT_GT(r.before.mean, 5.0);  // about 40 cm apart when walking side by side
  EXPECT_LE(r.held.max * r.metresPerUnit, 0.01);
  EXPECT_TRUE(r.within);
  EXPECT_GE(r.ikPasses, 1);
  // What the report says is what the characters do, at both ends too.
  for (int f : {0, 1, last / 2, last - 1, last})
    EXPECT_LE(contactGap(composed, "LeftWrist", "RightWrist", f) * r.metresPerUnit, 0.01)
        << "frame " << f;
  // Both stay rigid and keep walking: the child's root still covers the adult's path.
  const core::Trajectories a = core::jointPositions(c[0].take.skeleton, c[0].take.motion);
  const core::Trajectories b = core::jointPositions(c[1].take.skeleton, c[1].take.motion);
  EXPECT_LT(std::abs((a.position(0, last) - a.position(0, 0)).z() -
                     (b.position(0, last) - b.position(0, 0)).z()),
            1.0);
}

// A contact over part of the take: held over [first, last], the blend_s ramp before first and
// after last, and the characters' own motion beyond the blend.
TEST(Scene, ContactBlendsInAndOutOutsideItsRange) {
  const std::string walk = test::projectDataDir() + "/demo/walk.bvh";
  const std::string people = R"({"characters": [{"name": "adult", "file": ")" + walk +
                             R"("}, {"name": "child", "file": ")" + walk +
                             R"(", "offset": [11, 0, 0], "retarget": {"to": "child", "age": 6}}])";
  const ops::ComposeResult apart = ops::compose(parseScene(people + "}", "apart.json"));
  const ops::ComposeResult composed = ops::compose(
      parseScene(people + R"(, "contacts": [{"a": "adult", "joint_a": "LeftWrist", "b": "child",
      "joint_b": "RightWrist", "frames": [200, 700], "blend_s": 0.25}]})",
                 "scene.json"));
  ASSERT_EQ(composed.contacts.size(), 1u);
  const ops::ContactReport& r = composed.contacts[0];
  EXPECT_EQ(r.first, 200);
  EXPECT_EQ(r.last, 700);
  EXPECT_EQ(r.blendInFirst, 170);  // 0.25 s at 120 fps
  EXPECT_EQ(r.blendOutLast, 730);
  EXPECT_EQ(r.held.frames, 501);
  EXPECT_EQ(r.blend.frames, 60);
  EXPECT_TRUE(r.within);
  EXPECT_LE(r.held.max * r.metresPerUnit, 0.01);
  for (int f : {200, 201, 450, 699, 700})
    EXPECT_LE(contactGap(composed, "LeftWrist", "RightWrist", f) * r.metresPerUnit, 0.01)
        << "frame " << f;
  // The blend closes the gap smoothly: nearly shut next to the range, nearly the placed gap at
  // its far end, and in between about (1 − smoothstep) of it.
  auto placedGap = [&](int f) { return contactGap(apart, "LeftWrist", "RightWrist", f); };
  auto gap = [&](int f) { return contactGap(composed, "LeftWrist", "RightWrist", f); };
  EXPECT_LT(gap(199), 0.05 * placedGap(199));
  EXPECT_LT(gap(701), 0.05 * placedGap(701));
  EXPECT_GT(gap(170), 0.9 * placedGap(170));
  EXPECT_GT(gap(730), 0.9 * placedGap(730));
  EXPECT_NEAR(gap(185), 0.5 * placedGap(185), 0.1 * placedGap(185));  // smoothstep(½) = ½
  EXPECT_NEAR(gap(715), 0.5 * placedGap(715), 0.1 * placedGap(715));
  EXPECT_LT(r.blend.max, r.before.max + 1e-9);
  // Beyond the blend, both characters move exactly as they would without the contact.
  for (std::size_t i = 0; i < 2; ++i) {
    const core::Trajectories p = core::jointPositions(composed.characters[i].take.skeleton,
                                                      composed.characters[i].take.motion);
    const core::Trajectories q =
        core::jointPositions(apart.characters[i].take.skeleton, apart.characters[i].take.motion);
    for (int f : {0, 100, 169, 731, 800, 959})
      for (int j = 0; j < p.jointCount(); ++j)
        EXPECT_LT((p.position(j, f) - q.position(j, f)).norm(), 1e-9) << i << " " << f << " " << j;
  }
}

// A blend is clamped at the take's ends: a contact from frame 10 ramps in over frames 0..9 only.
TEST(Scene, ContactBlendIsClampedAtTheTakesEnds) {
  const std::string walk = test::projectDataDir() + "/demo/walk.bvh";
  const ops::ComposeResult composed = ops::compose(parseScene(
      R"({"characters": [{"name": "a", "file": ")" + walk + R"("}, {"name": "b", "file": ")" +
          walk + R"(", "offset": [11, 0, 0]}], "contacts": [{"a": "a", "joint_a": "LeftWrist",
      "b": "b", "joint_b": "RightWrist", "frames": [10, 940], "blend_s": 0.5}]})",
      "scene.json"));
  ASSERT_EQ(composed.contacts.size(), 1u);
  const ops::ContactReport& r = composed.contacts[0];
  EXPECT_EQ(r.blendInFirst, 0);
  EXPECT_EQ(r.blendOutLast, 959);
  EXPECT_EQ(r.blend.frames, 10 + 19);
  EXPECT_TRUE(r.within);
  EXPECT_LE(contactGap(composed, "LeftWrist", "RightWrist", 10) * r.metresPerUnit, 0.01);
  EXPECT_LE(contactGap(composed, "LeftWrist", "RightWrist", 940) * r.metresPerUnit, 0.01);
}

// On a real take whose unit is known (CMU ASF: inches × 0.45), a walk hand in hand with a
// synchronised 6-year-old: the held gap is under 1 cm on every frame of the range.
TEST(Scene, RealWalkHandInHandIsHeldWithinOneCentimetre) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const std::string amc = data + "/asf-amc/02/02_01.amc", asf = data + "/asf-amc/02/02.asf";
  const std::string take = R"("file": ")" + amc + R"(", "skeleton": ")" + asf + R"(")";
  const ops::ComposeResult composed = ops::compose(parseScene(
      R"({"characters": [{"name": "adult", )" + take + R"(}, {"name": "child", )" + take +
          R"(, "offset": [8, 0, 0], "retarget": {"to": "child", "age": 6, "method": "sync"}}],
      "contacts": [{"a": "adult", "joint_a": "lwrist", "b": "child", "joint_b": "rwrist",
      "frames": [60, 240]}]})",
      "scene.json"));
  ASSERT_EQ(composed.contacts.size(), 1u);
  const ops::ContactReport& r = composed.contacts[0];
  EXPECT_NEAR(r.metresPerUnit, 0.0254 / 0.45, 1e-12);
  EXPECT_GT(r.before.mean * r.metresPerUnit, 0.3);  // 41 cm apart before the contact
  EXPECT_EQ(r.held.frames, 181);
  EXPECT_LE(r.held.max * r.metresPerUnit, 0.01);
  EXPECT_TRUE(r.within);
  EXPECT_EQ(r.blend.frames, 60);
  for (int f = 60; f <= 240; ++f)
    ASSERT_LE(contactGap(composed, "lwrist", "rwrist", f) * r.metresPerUnit, 0.01) << f;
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
