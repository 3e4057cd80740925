// Every file in tests/data/malformed must be rejected with an InputError that names the file, the
// right 1-based line (0 when no line is to blame) and what was wrong. The BVH files are small
// edits of kValidBvh below, the ASF files of tiny.asf, the AMC files (read with tiny.asf) of
// kValidAmc; the Valid* tests check that these bases load, so each error comes from the one edit.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <ostream>
#include <set>
#include <string>
#include <string_view>

#include "test_data.h"
#include "trajex/core/error.h"
#include "trajex/core/io/asf_amc.h"
#include "trajex/core/io/bvh.h"

namespace trajex::core::io {
namespace {

struct MalformedCase {
  const char* file;     // in tests/data/malformed
  long line;            // expected InputError::line(): 1-based, 0 when the error names no line
  const char* message;  // a substring expected in InputError::message()
};

void PrintTo(const MalformedCase& c, std::ostream* os) {
  *os << c.file;
}

constexpr MalformedCase kCases[] = {
    // BVH: the hierarchy.
    {"bvh_empty.bvh", 0, "the file is empty"},
    {"bvh_no_hierarchy_keyword.bvh", 1,
     "expected HIERARCHY at the start of a BVH file, found 'ROOT'"},
    {"bvh_binary_junk.bvh", 1, "expected HIERARCHY at the start of a BVH file, found '\\x89PNG'"},
    {"bvh_binary_nul.bvh", 4, "binary data (a NUL byte)"},
    {"bvh_truncated_after_root_name.bvh", 2,
     "expected '{' after the name of joint 'Hips', found the end of the file"},
    {"bvh_truncated_in_joint.bvh", 8, "in joint 'Chest', found the end of the file"},
    {"bvh_missing_open_brace.bvh", 7,
     "expected '{' after the name of joint 'Chest', found 'OFFSET'"},
    {"bvh_missing_close_brace.bvh", 15, "in joint 'Hips', found 'MOTION'"},
    {"bvh_no_motion.bvh", 15, "expected ROOT or MOTION, found the end of the file"},
    {"bvh_channels_count_mismatch.bvh", 9, "CHANNELS 3 lists 2 channel names"},
    {"bvh_channels_too_many_names.bvh", 9, "CHANNELS 2 lists more channel names"},
    {"bvh_channels_count_7.bvh", 5,
     "expected a channel count from 0 to 6 after CHANNELS, found '7'"},
    {"bvh_channels_count_negative.bvh", 9,
     "expected a channel count from 0 to 6 after CHANNELS, found '-1'"},
    {"bvh_unknown_channel.bvh", 9,
     "expected a channel name (Xposition ... Zrotation), found 'Wrotation'"},
    {"bvh_duplicate_channel.bvh", 9, "joint 'Chest' lists 'Zrotation' twice"},
    {"bvh_offset_nan.bvh", 8, "3 numbers after OFFSET, found the non-finite value 'nan'"},
    {"bvh_offset_two_numbers.bvh", 8, "expected 3 numbers after OFFSET, found 2"},
    {"bvh_offset_plus_minus.bvh", 8, "expected 3 numbers after OFFSET, found '+-10'"},
    {"bvh_truncated_trailing_newline.bvh", 8, "in joint 'Chest', found the end of the file"},
    {"bvh_no_channels.bvh", 0, "the skeleton has no channels to animate"},
    {"bvh_two_offsets.bvh", 9, "joint 'Chest' has two OFFSETs"},
    {"bvh_joint_without_offset.bvh", 13, "joint 'Chest' has no OFFSET"},
    {"bvh_missing_end_site.bvh", 10, "joint 'Chest' has no child JOINT and no End Site"},
    {"bvh_end_site_without_offset.bvh", 12, "expected 'OFFSET' in End Site, found 'CHANNELS'"},
    {"bvh_duplicate_joint_name.bvh", 6, "joint name 'Hips' is used twice"},
    {"bvh_unknown_keyword_in_joint.bvh", 9, "in joint 'Chest', found 'CHANELS'"},
    // BVH: the motion header.
    {"bvh_frames_zero.bvh", 17, "'Frames: 0': the take has no frames"},
    {"bvh_frames_negative.bvh", 17, "expected a frame count after 'Frames:', found '-2'"},
    {"bvh_frames_huge.bvh", 17,
     "frame count 99999999999 is over trajex's limit of 10000000 frames"},
    {"bvh_missing_frame_time.bvh", 18, "expected 'Frame Time:' after the frame count"},
    {"bvh_frame_time_zero.bvh", 18,
     "expected a frame time from 1e-06 s (1 MHz) to 3600 s, found '0'"},
    {"bvh_frame_time_negative.bvh", 18,
     "expected a frame time from 1e-06 s (1 MHz) to 3600 s, found '-0.0333333'"},
    {"bvh_frame_time_nan.bvh", 18,
     "expected a frame time in seconds after 'Frame Time:', found 'nan'"},
    {"bvh_text_after_frame_time.bvh", 18, "unexpected text after the frame time"},
    // BVH: the frame lines.
    {"bvh_frames_large_few_lines.bvh", 20, "the file ends after 2 frames; 'Frames:' says 9000000"},
    {"bvh_fewer_frame_lines.bvh", 20, "the file ends after 2 frames; 'Frames:' says 3"},
    {"bvh_more_frame_lines.bvh", 20, "more frame lines than 'Frames: 1'"},
    {"bvh_frame_too_few_values.bvh", 20, "expected 9 channel values on frame 1, found 8"},
    {"bvh_frame_too_many_values.bvh", 19, "expected 9 channel values on frame 0, found more"},
    {"bvh_crlf_frame_too_few_values.bvh", 19, "expected 9 channel values on frame 0, found 8"},
    {"bvh_frame_nan.bvh", 19, "channel 5 of frame 0 is not finite: 'nan'"},
    {"bvh_frame_inf.bvh", 20, "channel 2 of frame 1 is not finite: '-inf'"},
    {"bvh_frame_text.bvh", 19, "expected a number (channel 3 of frame 0), found 'abc'"},

    // ASF: whole file and sections.
    {"asf_empty.asf", 0, "the file is empty"},
    {"asf_only_comments.asf", 0, "the file is empty"},
    {"asf_binary_nul.asf", 2, "binary data (a NUL byte)"},
    {"asf_binary_junk.asf", 1, "expected a ':' section keyword"},
    {"asf_not_a_section.asf", 3, "expected a ':' section keyword"},
    {"asf_no_root.asf", 0, "no :root section"},
    {"asf_no_hierarchy.asf", 0, "no :hierarchy section"},
    // ASF: :units and :root.
    {"asf_bad_angle_unit.asf", 6, "expected 'angle deg' or 'angle rad', found 'grad'"},
    {"asf_zero_length_unit.asf", 5, "the length multiplier must be positive"},
    {"asf_root_unknown_order.asf", 10, "in the root order, found 'RW'"},
    {"asf_root_unknown_field.asf", 12, "in :root, found 'positon'"},
    // ASF: :bonedata.
    {"asf_unknown_dof.asf", 32, "unknown dof 'rw'"},
    {"asf_duplicate_dof.asf", 32, "dof 'rx' is listed twice"},
    {"asf_bone_without_direction.asf", 26, "bone 'lfemur' has no direction"},
    {"asf_bone_without_length.asf", 37, "bone 'ltibia' has no length"},
    {"asf_bone_without_name.asf", 37, "bone without a name"},
    {"asf_direction_two_numbers.asf", 29, "expected 3 numbers after direction"},
    {"asf_direction_nan.asf", 40, "direction is not finite"},
    {"asf_negative_length.asf", 30, "a bone length must not be negative"},
    {"asf_unknown_bone_field.asf", 31, "unknown bone field 'axes'"},
    {"asf_bad_axis_order.asf", 31,
     "expected a rotation order of X, Y and Z (e.g. XYZ), found 'XXY'"},
    {"asf_bone_missing_end.asf", 36, "expected 'end' to close the bone that starts on line 26"},
    {"asf_bone_missing_end_at_eof.asf", 37, "the bone that starts here has no 'end'"},
    {"asf_duplicate_bone_name.asf", 37, "bone name 'lfemur' is used twice"},
    {"asf_limits_fewer_than_dofs.asf", 26, "bone 'lfemur' has 3 dofs but 2 limits"},
    {"asf_limits_more_than_dofs.asf", 37, "bone 'ltibia' has 1 dofs but 2 limits"},
    {"asf_limits_reversed.asf", 44, "a lower limit is above its upper limit"},
    {"asf_limits_not_a_pair.asf", 34, "expected a limit pair '(lo hi)'"},
    // ASF: :hierarchy.
    {"asf_hierarchy_without_begin.asf", 46, "expected 'begin' after :hierarchy"},
    {"asf_hierarchy_without_end.asf", 46, "the :hierarchy has no 'end'"},
    {"asf_hierarchy_unknown_child.asf", 49, "unknown bone 'lfoot' in :hierarchy"},
    {"asf_hierarchy_unknown_parent.asf", 48, "unknown bone 'hips' in :hierarchy"},
    {"asf_bone_two_parents.asf", 49, "bone 'ltibia' has two parents"},
    {"asf_bone_not_in_hierarchy.asf", 37,
     "bone 'ltibia' is not reached from the root in :hierarchy"},

    // AMC, read with tiny.asf (root + lowerback, lfemur: rx ry rz; ltibia: rx).
    {"amc_empty.amc", 0, "the file is empty"},
    {"amc_binary_nul.amc", 4, "binary data (a NUL byte)"},
    {"amc_zero_channels_two_frames.amc", 0, "the skeleton has no dofs"},
    {"amc_no_frames.amc", 2, "no frames"},
    {"amc_bone_line_before_frame.amc", 3, "expected a frame number before the first bone line"},
    {"amc_header_after_frame.amc", 13, "header keyword ':RADIANS' after the first frame"},
    {"amc_bad_frame_number.amc", 8, "expected a frame number or a bone line, found '2x'"},
    {"amc_non_sequential_frames.amc", 8, "expected frame number 2, found 3"},
    {"amc_bone_missing_values.amc", 6, "bone 'lfemur' has 3 dofs, found 2 values"},
    {"amc_bone_too_many_values.amc", 12, "bone 'ltibia' has 1 dofs, found more values"},
    // A frame's missing bone is reported on the frame's number line; the message says where
    // the frame ends.
    {"amc_frame_missing_bone.amc", 3,
     "frame 1 has no line for bone 'lowerback' (the frame ends on line 7)"},
    {"amc_last_frame_missing_bone.amc", 8,
     "frame 2 has no line for bone 'lfemur' (the frame ends on line 11)"},
    {"amc_unknown_bone.amc", 11, "unknown bone 'rfemur' (not in the ASF)"},
    {"amc_duplicate_bone.amc", 7, "bone 'lfemur' appears twice in frame 1"},
    {"amc_value_abc.amc", 10, "expected a number for bone 'lowerback', found 'abc'"},
    {"amc_value_nan.amc", 6, "value 2 of bone 'lfemur' is not finite"},
    {"amc_value_inf.amc", 4, "value 4 of bone 'root' is not finite"},
};

// Files of the folder that are not in kCases.
constexpr const char* kAmcSkeleton = "tiny.asf";  // the valid skeleton of the AMC files
constexpr const char* kHelperFiles[] = {kAmcSkeleton, "zero_channels.asf"};

std::string malformedPath(std::string_view name) {
  return trajex::test::testDataDir() + "/malformed/" + std::string(name);
}

// Reads a corpus file with the reader its extension names.
void readMalformed(std::string_view name) {
  const std::string path = malformedPath(name);
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".bvh") {
    (void)readBvh(path);
  } else if (ext == ".asf") {
    (void)readAsf(path);
  } else if (ext == ".amc") {
    const bool noDofs = name.starts_with("amc_zero_channels");
    (void)readAsfAmc(malformedPath(noDofs ? "zero_channels.asf" : kAmcSkeleton), path);
  } else {
    FAIL() << path << ": no reader for this extension";
  }
}

class MalformedFile : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(MalformedFile, RaisesInputErrorNamingFileLineAndProblem) {
  const MalformedCase& c = GetParam();
  const std::string path = malformedPath(c.file);
  ASSERT_TRUE(std::filesystem::is_regular_file(path)) << path << " is missing";
  bool raised = false;
  try {
    readMalformed(c.file);
  } catch (const InputError& e) {
    raised = true;
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_NE(e.message().find(c.message), std::string::npos)
        << "message: " << e.message() << "\nexpected to contain: " << c.message;
    const std::string prefix =
        c.line > 0 ? path + ":" + std::to_string(c.line) + ": " : path + ": ";
    EXPECT_TRUE(std::string_view(e.what()).starts_with(prefix))
        << "what(): " << e.what() << "\nexpected to start with: " << prefix;
  } catch (const std::exception& e) {
    raised = true;
    ADD_FAILURE() << path << ": expected an InputError, got another exception: " << e.what();
  }
  EXPECT_TRUE(raised) << path << " was accepted; expected an InputError";
}

std::string caseName(const ::testing::TestParamInfo<MalformedCase>& info) {
  std::string name = info.param.file;
  std::replace_if(
      name.begin(), name.end(),
      [](char ch) { return !std::isalnum(static_cast<unsigned char>(ch)); }, '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Malformed, MalformedFile, ::testing::ValuesIn(kCases), caseName);

TEST(MalformedCorpus, EveryFileIsChecked) {
  std::set<std::string> listed;
  for (const MalformedCase& c : kCases)
    EXPECT_TRUE(listed.insert(c.file).second) << c.file << " is twice in kCases";
  std::set<std::string> accounted = listed;
  for (const char* f : kHelperFiles) EXPECT_TRUE(accounted.insert(f).second) << f;

  const std::string dir = trajex::test::testDataDir() + "/malformed";
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  std::set<std::string> present;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    present.insert(name);
    EXPECT_TRUE(accounted.count(name))
        << name << " is in " << dir << " but in no table of malformed_test.cpp";
  }
  for (const std::string& name : accounted)
    EXPECT_TRUE(present.count(name)) << name << " is in a table but not in " << dir;
  EXPECT_GE(listed.size(), 30u);
}

// The bases the corpus files are edited from load without error.
constexpr const char* kValidBvh = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
  JOINT Chest
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Yrotation Xrotation
    End Site
    {
      OFFSET 0 5 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.0333333
0 90 0 0 0 0 0 0 0
1 90 0 0 0 0 0 0 0
)";

constexpr const char* kValidAmc = R"(:FULLY-SPECIFIED
:DEGREES
1
root 0 17 0 0 0 0
lowerback 1 2 3
lfemur 4 5 6
ltibia 7
2
root 0 17 1 0 0 0
lowerback 1 2 3
lfemur 4 5 6
ltibia 8
)";

TEST(MalformedCorpus, ValidBvhBaseLoads) {
  const Take take = parseBvh(kValidBvh, "valid.bvh");
  EXPECT_EQ(take.skeleton.jointCount(), 2);
  EXPECT_EQ(take.motion.frameCount(), 2);
}

TEST(MalformedCorpus, ValidAsfAndAmcBasesLoad) {
  const Skeleton skeleton = readAsf(malformedPath(kAmcSkeleton));
  EXPECT_EQ(skeleton.jointCount(), 4);
  EXPECT_EQ(skeleton.channelCount(), 6 + 3 + 3 + 1);
  const Motion motion = parseAmc(kValidAmc, "valid.amc", skeleton);
  EXPECT_EQ(motion.frameCount(), 2);
}

}  // namespace
}  // namespace trajex::core::io
