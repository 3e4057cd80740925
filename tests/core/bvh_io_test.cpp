#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "test_data.h"
#include "trajex/core/error.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/kinematics.h"

namespace trajex::core::io {
namespace {

double maxDifference(const Trajectories& a, const Trajectories& b) {
  return (a.data() - b.data()).cwiseAbs().maxCoeff();
}

TEST(Bvh, TabsCrlfAndMixedLineEndings) {
  const std::string text =
      "HIERARCHY\r\nROOT Hips\r\n{\r\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\r\n\tJOINT Chest\n\t{\r\n\t\tOFFSET 0 10 0\r\n\t\tCHANNELS 3 "
      "Zrotation Xrotation Yrotation\n\t\tEnd Site\r\n\t\t{\n\t\t\tOFFSET 0 5 "
      "0\r\n\t\t}\n\t}\r\n}\n"
      "MOTION\r\nFrames:\t2\nFrame Time: 0.5\r\n0 1 2 0 0 0 0 0 0\r\n\t3 4 5  90 0 0   0 0 90 \n\n";
  const Take t = parseBvh(text, "mixed.bvh");
  EXPECT_EQ(t.skeleton.jointCount(), 2);
  EXPECT_EQ(t.motion.frameCount(), 2);
  EXPECT_DOUBLE_EQ(t.motion.fps(), 2.0);
  const Trajectories p = jointPositions(t.skeleton, t.motion);
  EXPECT_TRUE(p.position(1, 0).isApprox(Eigen::Vector3d(0, 11, 2)));
  // Root turned 90° about Z: the chest offset (0,10,0) points along -X.
  EXPECT_TRUE(p.position(1, 1).isApprox(Eigen::Vector3d(-7, 4, 5)));
}

TEST(Bvh, TranslationChannelsOnAJointReplaceItsOffset) {
  // Like the Bandai Namco files: every joint has 6 channels and carries its offset again in
  // its position channels. Adding them would double the bone.
  const std::string text =
      "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation Yrotation\nJOINT b\n{\nOFFSET 0 10 0\nCHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n}\nMOTION\nFrames: 1\n"
      "Frame Time: 0.0333333\n0 0 0 0 0 0 0 10 0 0 0 0\n";
  const Take t = parseBvh(text, "six.bvh");
  const Trajectories p = jointPositions(t.skeleton, t.motion);
  EXPECT_TRUE(p.position(1, 0).isApprox(Eigen::Vector3d(0, 10, 0)));
}

TEST(Bvh, SeveralRootsAreSupported) {
  const std::string text =
      "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\nEnd Site\n{\n"
      "OFFSET 0 1 0\n}\n}\nROOT b\n{\nOFFSET 5 0 0\nCHANNELS 1 Yrotation\nEnd Site\n{\nOFFSET 0 1 "
      "0\n}\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3 45\n";
  const Take t = parseBvh(text, "roots.bvh");
  EXPECT_EQ(t.skeleton.roots(), (std::vector<int>{0, 1}));
  const Trajectories p = jointPositions(t.skeleton, t.motion);
  EXPECT_TRUE(p.position(0, 0).isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(p.position(1, 0).isApprox(Eigen::Vector3d(5, 0, 0)));
  const Take converted = toBvh(t);  // b's single Yrotation becomes three rotation channels
  const Take back = parseBvh(formatBvh(converted.skeleton, converted.motion), "roots-out.bvh");
  EXPECT_EQ(back.skeleton.roots().size(), 2u);
  EXPECT_LT(maxDifference(jointPositions(back.skeleton, back.motion), p), 1e-12);
}

TEST(Bvh, LengthScaleScalesEveryLengthAndNoAngle) {
  // Six channels on both joints (as the Bandai Namco files have), an end site and a turn: every
  // offset, end site and position channel is scaled, the rotations are not.
  const std::string text =
      "HIERARCHY\nROOT a\n{\nOFFSET 1 2 3\nCHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation Yrotation\nJOINT b\n{\nOFFSET 0 10 0\nCHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 4 0\n}\n}\n}\nMOTION\nFrames: 2\n"
      "Frame Time: 0.0333333\n7 8 9 30 0 0 0.5 10 0 0 45 0\n-7 8 9 0 20 0 0 11 1 10 0 0\n";
  const Take t = parseBvh(text, "six.bvh");
  const double scale = 0.0254;
  const Take s = parseBvh(formatBvh(t.skeleton, t.motion, {.lengthScale = scale}), "scaled.bvh");
  for (int j = 0; j < 2; ++j)
    EXPECT_EQ(s.skeleton.joint(j).offset, t.skeleton.joint(j).offset * scale);
  EXPECT_EQ(*s.skeleton.joint(1).endSite, *t.skeleton.joint(1).endSite * scale);
  for (int f = 0; f < 2; ++f)
    for (int c = 0; c < 12; ++c) {
      const bool position = c % 6 < 3;
      EXPECT_EQ(s.motion.channels()(f, c), t.motion.channels()(f, c) * (position ? scale : 1.0))
          << f << ' ' << c;
    }
  // So every joint (and end site) is where it was, scaled.
  const Trajectories p = jointPositions(t.skeleton, t.motion);
  const Trajectories q = jointPositions(s.skeleton, s.motion);
  EXPECT_LT((q.data() - p.data() * scale).cwiseAbs().maxCoeff(),
            1e-15 * p.data().cwiseAbs().maxCoeff());
  // Scale 1 writes the same text as before.
  EXPECT_EQ(formatBvh(t.skeleton, t.motion, {.lengthScale = 1.0}), formatBvh(t.skeleton, t.motion));
  EXPECT_THROW(formatBvh(t.skeleton, t.motion, {.lengthScale = 0.0}), std::logic_error);
}

TEST(Bvh, RoundTripIsExactForEveryRotationOrder) {
  for (const EulerOrder& order : kAllEulerOrders) {
    std::string channels;
    for (Axis a : order.axes)
      channels += std::string(" ") + "XYZ"[static_cast<int>(a)] + "rotation";
    const std::string text =
        "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition" + channels +
        "\nJOINT c\n{\nOFFSET 1 2 3\nCHANNELS 3" + channels +
        "\nEnd Site\n{\nOFFSET 0 0 1\n}\n}\n}\nMOTION\nFrames: 2\nFrame Time: .0083333\n"
        "0.1 0.2 0.3 10 20 30 -40 50 -60\n1e-3 -2.5 3 170 -89.9 100 0.123456789012 7 8\n";
    const Take t = parseBvh(text, order.toString() + ".bvh");
    const std::string written = formatBvh(t.skeleton, t.motion);
    const Take back = parseBvh(written, "back.bvh");
    EXPECT_EQ(formatBvh(back.skeleton, back.motion), written) << order.toString();
    EXPECT_EQ(maxDifference(jointPositions(t.skeleton, t.motion),
                            jointPositions(back.skeleton, back.motion)),
              0.0);
    EXPECT_EQ(back.motion.channels(), t.motion.channels());
  }
}

TEST(Bvh, JointsWithoutChannelsAndPartialRotations) {
  const std::string text =
      "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\nJOINT "
      "fixed\n{\n"
      "OFFSET 0 1 0\nCHANNELS 0\nJOINT bend\n{\nOFFSET 0 1 0\nCHANNELS 2 Xrotation Zrotation\nEnd "
      "Site\n{\n"
      "OFFSET 0 1 0\n}\n}\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0 0 90\n";
  const Take t = parseBvh(text, "partial.bvh");
  EXPECT_FALSE(t.skeleton.isBvhCompatible());  // 2 rotation channels: re-laid out on writing
  const Take converted = toBvh(t);
  const Take back = parseBvh(formatBvh(converted.skeleton, converted.motion), "back.bvh");
  const WorldMotion a = forwardKinematics(t.skeleton, t.motion, {.rotations = true});
  const WorldMotion b = forwardKinematics(back.skeleton, back.motion, {.rotations = true});
  EXPECT_LT(maxDifference(a.positions, b.positions), 1e-12);
  EXPECT_LT(maxDifference(endSitePositions(t.skeleton, t.motion, a),
                          endSitePositions(back.skeleton, back.motion, b)),
            1e-12);
  // Zrotation 90 on "bend" turns its end site (0,1,0) to (-1,0,0).
  EXPECT_TRUE(
      endSitePositions(t.skeleton, t.motion, a).position(0, 0).isApprox(Eigen::Vector3d(-1, 2, 0)));
}

TEST(Bvh, ErrorsNameFileAndLine) {
  const std::string text =
      "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\nEnd Site\n{\n"
      "OFFSET 0 1 0\n}\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n1 2\n";
  try {
    parseBvh(text, "short.bvh");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "short.bvh");
    EXPECT_EQ(e.line(), 15);
    EXPECT_STREQ(e.what(), "short.bvh:15: expected 3 channel values on frame 1, found 2");
  }
}

TEST(Bvh, WriterLeavesNothingBehindOnFailure) {
  const std::string text =
      "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\nEnd Site\n{\n"
      "OFFSET 0 1 0\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3\n";
  const Take t = parseBvh(text, "ok.bvh");
  EXPECT_THROW(writeBvh("/nonexistent-folder/out.bvh", t.skeleton, t.motion), InputError);
}

}  // namespace
}  // namespace trajex::core::io

namespace trajex::core::io {
namespace {

// `trajex info` reads the channels without decoding them: the same skeleton, timing and
// channels as a full read, and no rotations until decode() (which then gives the full read's).
TEST(Bvh, AReadOfTheChannelsAloneHasTheFullReadsChannels) {
  const std::string walk = trajex::test::projectDataDir() + "/demo/walk.bvh";
  const Take full = readBvh(walk);
  Take channels = readBvh(walk, Decoding::ChannelsOnly);
  ASSERT_TRUE(full.motion.isDecoded());
  EXPECT_FALSE(channels.motion.isDecoded());
  EXPECT_EQ(channels.skeleton.jointCount(), full.skeleton.jointCount());
  EXPECT_EQ(channels.motion.frameCount(), full.motion.frameCount());
  EXPECT_EQ(channels.motion.frameTime(), full.motion.frameTime());
  EXPECT_EQ(channels.motion.channels(), full.motion.channels());
  EXPECT_LT(channels.motion.memoryBytes(), full.motion.memoryBytes() / 2);
  channels.motion.decode(channels.skeleton);
  ASSERT_TRUE(channels.motion.isDecoded());
  for (int j = 0; j < full.skeleton.jointCount(); ++j)
    for (int f = 0; f < full.motion.frameCount(); f += 37)
      EXPECT_EQ(channels.motion.localRotation(j, f).coeffs(),
                full.motion.localRotation(j, f).coeffs());
}

}  // namespace
}  // namespace trajex::core::io

namespace trajex::core::io {
namespace {

// A file whose frame lines pass the 1 MiB chunk readBvh reads at a time: blank lines, CRLF, a
// line longer than a chunk (a run of blanks between two values) and no newline at the end.
std::string longBvhText() {
  std::string text =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n  JOINT Chest\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 "
      "Zrotation Xrotation Yrotation\n    End Site\n    {\n      OFFSET 0 5 0\n    }\n  }\n}\n"
      "MOTION\nFrames: 60000\nFrame Time: 0.0083333\n";
  for (int f = 0; f < 60000; ++f) {
    text += std::to_string(f * 0.01) + " 90.5 -3 " + std::to_string(f % 360) + " 0.25 -1.5e1 7 8 ";
    if (f == 30000) text += std::string(std::size_t{3} << 20, ' ');
    text += std::to_string(f % 17);
    text += f % 3 == 0 ? "\r\n" : f % 1000 == 5 ? "\n\n" : "\n";
  }
  text.pop_back();  // no newline after the last frame
  return text;
}

std::string writeTemporary(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// Reading a file in chunks gives what parsing its whole text gives, channel for channel, and
// the same errors at the same lines.
TEST(Bvh, AFileReadInChunksIsTheWholeTextParsed) {
  const std::string text = longBvhText();
  ASSERT_GT(text.size(), std::size_t{5} << 20);
  const std::string path = writeTemporary("chunked.bvh", text);
  const Take whole = parseBvh(text, path);
  const Take chunked = readBvh(path);
  EXPECT_EQ(chunked.skeleton.jointCount(), whole.skeleton.jointCount());
  ASSERT_EQ(chunked.motion.frameCount(), 60000);
  EXPECT_EQ(chunked.motion.frameTime(), whole.motion.frameTime());
  EXPECT_EQ(chunked.motion.channels(), whole.motion.channels());

  // A bad number, a NUL byte, a missing value and missing frames deep in the file.
  const auto errorOf = [&](const std::string& broken) {
    std::string messages[2];
    try {
      parseBvh(broken, path);
    } catch (const InputError& e) {
      messages[0] = e.what();
    }
    try {
      readBvh(writeTemporary("chunked.bvh", broken));
    } catch (const InputError& e) {
      messages[1] = e.what();
    }
    EXPECT_FALSE(messages[0].empty());
    EXPECT_EQ(messages[1], messages[0]);
  };
  const std::size_t deep = text.find("\n", text.size() * 3 / 4) + 1;
  for (const std::string& insert : {std::string("x"), std::string(1, '\0'), std::string("\n")}) {
    SCOPED_TRACE(insert == "x" ? "bad number" : insert == "\n" ? "short line" : "NUL");
    std::string broken = text;
    broken.insert(deep + 2, insert);
    errorOf(broken);
  }
  errorOf(text.substr(0, deep));

  // A header a plain scan cannot place (the frame time on a line of its own, a joint named
  // after the MOTION keyword) is read with the rest of the text: the same take.
  std::string odd = text;
  odd.replace(odd.find("Frame Time: "), 12, "Frame Time:\n");
  odd.replace(odd.find("JOINT Chest"), 11, "JOINT MOTION_Time_1");
  const Take oddWhole = parseBvh(odd, path);
  const Take oddChunked = readBvh(writeTemporary("chunked.bvh", odd));
  EXPECT_EQ(oddChunked.skeleton.name(1), "MOTION_Time_1");
  EXPECT_EQ(oddChunked.motion.channels(), oddWhole.motion.channels());
  EXPECT_EQ(oddChunked.motion.channels(), whole.motion.channels());
}

}  // namespace
}  // namespace trajex::core::io
