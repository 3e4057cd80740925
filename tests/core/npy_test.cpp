// The NumPy array writer: the header byte for byte as the NPY 1.0 format and numpy.save have
// it, the data in C order (frame, joint, coordinate) as little-endian float64, and the joint
// names beside it. numpy.load itself reads the files in tests/cli/npy_test.py.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "trajex/core/io/positions_npy.h"
#include "trajex/core/io/trajectories_file.h"

namespace trajex::core::io {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(Npy, HeaderIsTheSpecsBytes) {
  const std::string h = npyHeader({4579, 31, 3});
  // Magic, version 1.0, then the header length as little-endian uint16.
  ASSERT_GE(h.size(), 10u);
  EXPECT_EQ(h.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const std::size_t length = static_cast<unsigned char>(h[8]) |
                             static_cast<std::size_t>(static_cast<unsigned char>(h[9])) << 8;
  EXPECT_EQ(length + 10, h.size());
  // The data starts at a multiple of 64 bytes; the dict is padded with spaces to a newline.
  EXPECT_EQ(h.size() % 64, 0u);
  const std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (4579, 31, 3), }";
  EXPECT_EQ(h.substr(10, dict.size()), dict);
  EXPECT_EQ(h.back(), '\n');
  EXPECT_EQ(h.find_first_not_of(' ', 10 + dict.size()), h.size() - 1);
  // numpy.save pads to the next multiple of 64 (it writes 128 bytes here, header length 118).
  EXPECT_EQ(h.size(), 128u);
  EXPECT_EQ(length, 118u);
}

TEST(Npy, HeaderPadsAsNumpyDoesAtEveryLength) {
  // NumPy's padding is 64 − (10 + dict + 1) mod 64: between 1 and 64 spaces, never 0.
  for (long long frames : {1LL, 9LL, 99LL, 99999LL, 1234567890LL}) {
    const std::string h = npyHeader({frames, 22, 3});
    EXPECT_EQ(h.size() % 64, 0u) << frames;
    const std::size_t dictEnd = h.find('}') + 1;
    const std::size_t spaces = h.size() - 1 - dictEnd;
    EXPECT_GE(spaces, 1u) << frames;
    EXPECT_LE(spaces, 64u) << frames;
  }
  EXPECT_NE(npyHeader({5}).find("'shape': (5,), }"), std::string::npos);  // a 1-tuple's comma
}

TEST(Npy, DataIsFramesByJointsByXyzInCOrder) {
  Trajectories t(2, 3);  // 2 joints, 3 frames
  for (int j = 0; j < 2; ++j)
    for (int f = 0; f < 3; ++f)
      t.setPosition(j, f, Eigen::Vector3d(100 * f + 10 * j, 1.5, -j - 0.25 * f));
  const std::string file = formatPositionsNpy(t, {.scale = 2.0});
  const std::string header = npyHeader({3, 2, 3});
  ASSERT_EQ(file.size(), header.size() + 3 * 2 * 3 * sizeof(double));
  EXPECT_EQ(file.substr(0, header.size()), header);
  std::size_t at = header.size();
  for (int f = 0; f < 3; ++f)
    for (int j = 0; j < 2; ++j)
      for (int c = 0; c < 3; ++c) {
        // little-endian: the least significant byte first
        std::uint64_t bits = 0;
        for (int b = 7; b >= 0; --b)
          bits = bits << 8 | static_cast<unsigned char>(file[at + static_cast<std::size_t>(b)]);
        double v = 0;
        std::memcpy(&v, &bits, sizeof v);
        EXPECT_EQ(v, 2.0 * t.position(j, f)[c]) << f << ' ' << j << ' ' << c;
        at += 8;
      }
}

TEST(Npy, JointNamesGoBesideTheArray) {
  EXPECT_EQ(jointNamesPathFor("out/walk.npy"), "out/walk.joints.txt");
  EXPECT_EQ(jointNamesPathFor("WALK.NPY"), "WALK.joints.txt");
  EXPECT_EQ(trajectoriesFiles("a.csv"), std::vector<std::string>{"a.csv"});
  EXPECT_EQ(trajectoriesFiles("a.npy"), (std::vector<std::string>{"a.npy", "a.joints.txt"}));
  EXPECT_EQ(formatJointNames({"Hips", "Left Hand"}), "Hips\nLeft Hand\n");
  EXPECT_THROW(formatJointNames({"a\nb"}), std::logic_error);

  const fs::path dir = fs::temp_directory_path() / "trajex_npy_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Trajectories t(2, 4);
  t.setPosition(1, 3, Eigen::Vector3d(1, 2, 3));
  writeTrajectories((dir / "t.npy").string(), {"root", "hand"}, t, 1.0 / 120);
  EXPECT_EQ(slurp(dir / "t.npy"), formatPositionsNpy(t));
  EXPECT_EQ(slurp(dir / "t.joints.txt"), "root\nhand\n");
  // Nothing else is left in the folder (no temporary files).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace trajex::core::io
