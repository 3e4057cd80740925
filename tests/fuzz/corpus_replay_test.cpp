// Runs every seed and every malformed test file through the fuzz entry points, so each build
// (including the sanitizer build) checks the corpus without needing libFuzzer.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz_targets.h"
#include "test_data.h"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> filesWithExtension(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ext) out.push_back(e.path());
  return out;
}

void replay(int (*target)(const std::uint8_t*, std::size_t), const std::vector<fs::path>& files) {
  ASSERT_FALSE(files.empty());
  for (const fs::path& p : files) {
    SCOPED_TRACE(p.string());
    std::ifstream in(p, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
    EXPECT_EQ(target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
  }
}

// Every seed of the kind, plus the malformed test files with the given extension.
std::vector<fs::path> corpus(const std::string& kind, const std::string& malformed = "") {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(TRAJEX_FUZZ_SEEDS) / kind))
    if (e.is_regular_file()) files.push_back(e.path());
  if (!malformed.empty()) {
    auto bad = filesWithExtension(fs::path(trajex::test::testDataDir()) / "malformed", malformed);
    files.insert(files.end(), bad.begin(), bad.end());
  }
  return files;
}

TEST(FuzzCorpus, Bvh) {
  replay(trajex::fuzz::fuzzBvh, corpus("bvh", ".bvh"));
}
TEST(FuzzCorpus, Asf) {
  replay(trajex::fuzz::fuzzAsf, corpus("asf", ".asf"));
}
TEST(FuzzCorpus, Amc) {
  replay(trajex::fuzz::fuzzAmc, corpus("amc", ".amc"));
}
TEST(FuzzCorpus, Scene) {
  replay(trajex::fuzz::fuzzScene, corpus("scene"));
}
TEST(FuzzCorpus, Targets) {
  replay(trajex::fuzz::fuzzTargets, corpus("targets"));
}
TEST(FuzzCorpus, Labels) {
  replay(trajex::fuzz::fuzzLabels, corpus("labels"));
}
TEST(FuzzCorpus, Segments) {
  replay(trajex::fuzz::fuzzSegments, corpus("segments"));
}
#ifdef TRAJEX_FUZZ_HAS_CLI
TEST(FuzzCorpus, Cli) {
  replay(trajex::fuzz::fuzzCli, corpus("cli"));
}
#endif

}  // namespace
