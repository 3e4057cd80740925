// Outputs appear whole or not at all and replace only regular files.

#include "trajex/core/io/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "trajex/core/error.h"

namespace trajex::core::io {
namespace {

namespace fs = std::filesystem;

class AtomicOutput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("trajex-atomic-" +
           std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
           std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  fs::path dir;
};

TEST_F(AtomicOutput, ReplacesARegularFileAndLeavesNoTemporaryFile) {
  const fs::path out = dir / "out.csv";
  writeFileAtomically(out.string(), "first\n");
  writeFileAtomically(out.string(), std::string(300000, 'x'));  // past the stream's buffer
  EXPECT_EQ(slurp(out), std::string(300000, 'x'));
  EXPECT_EQ(entries(), std::vector<std::string>{"out.csv"});
  struct stat st {};
  ASSERT_EQ(::stat(out.c_str(), &st), 0);
  EXPECT_NE(st.st_mode & S_IRGRP, 0u) << "an output is not private to its owner";
}

TEST_F(AtomicOutput, UncommittedLeavesNothing) {
  {
    AtomicFile f((dir / "out.bvh").string());
    f.stream() << "partial";
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicOutput, WritesThroughACharacterDevice) {
  writeFileAtomically("/dev/null", "discarded\n");
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "/dev/null was replaced";
}

TEST_F(AtomicOutput, RefusesEveryOtherSpecialFile) {
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(writeFileAtomically(fifo.string(), "x"), InputError);
  EXPECT_TRUE(fs::is_fifo(fifo));
  const fs::path target = dir / "target.txt";
  std::ofstream(target) << "keep";
  const fs::path link = dir / "link.txt";
  fs::create_symlink(target, link);
  EXPECT_THROW(writeFileAtomically(link.string(), "x"), InputError);
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(slurp(target), "keep");
  fs::create_directories(dir / "folder");
  EXPECT_THROW(writeFileAtomically((dir / "folder").string(), "x"), InputError);
  try {
    writeFileAtomically(fifo.string(), "x");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a FIFO; trajex replaces only regular files"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(AtomicOutput, TwoWritersOfOneFileUseTheirOwnTemporaryFiles) {
  const fs::path out = dir / "out.json";
  AtomicFile a(out.string()), b(out.string());
  a.stream() << "a";
  b.stream() << "b";
  EXPECT_EQ(entries().size(), 2u);
  a.commit();
  b.commit();
  EXPECT_EQ(slurp(out), "b");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.json"});
}

TEST_F(AtomicOutput, AnInterruptedWriteRemovesItsTemporaryFile) {
  const fs::path out = dir / "big.bvh";
  EXPECT_EXIT(
      {
        AtomicFile f(out.string());
        f.stream() << std::string(1 << 20, 'x');
        std::raise(SIGTERM);
      },
      ::testing::KilledBySignal(SIGTERM), "");
  EXPECT_TRUE(entries().empty()) << entries().front();
}

}  // namespace
}  // namespace trajex::core::io
