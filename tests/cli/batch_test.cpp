// trajex batch over a generated library of 200+ takes: the same outputs with 1 and 2 threads and
// with 3 MPI ranks, corrupted takes reported without stopping the batch, and --resume after a
// killed run redoing only what was missing.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "motion_library.h"
#include "test_data.h"

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& command) {
  const int status = std::system((command + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Every output file under `dir` with the given suffix, relative path → content.
std::map<std::string, std::string> outputs(const fs::path& dir, const std::string& suffix) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string p = e.path().string();
    if (e.is_regular_file() && p.size() > suffix.size() &&
        p.compare(p.size() - suffix.size(), suffix.size(), suffix) == 0 &&
        p.find(".trajex.json") == std::string::npos && e.path().filename() != "summary.csv")
      out[e.path().lexically_relative(dir).string()] = slurp(e.path());
  }
  return out;
}

nlohmann::json summary(const fs::path& dir) {
  return nlohmann::json::parse(slurp(dir / "summary.json"));
}

// Takes whose outputs were kept from an earlier run.
int resumedCount(const fs::path& dir) {
  const nlohmann::json s = summary(dir);  // a named copy: the loop must not outlive it
  int n = 0;
  for (const auto& r : s["results"]) n += r["resumed"].get<bool>();
  return n;
}

class Batch : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const char* env = std::getenv("TRAJEX_DATA_DIR");
    const std::string data = env ? env : TRAJEX_DEFAULT_DATA_DIR;
    if (!fs::exists(data + "/asf-amc/02/02_01.amc")) return;
    root = new fs::path(fs::temp_directory_path() / ("trajex_batch_" + std::to_string(getpid())));
    fs::remove_all(*root);
    library = new trajex::test::MotionLibrary(
        trajex::test::makeMotionLibrary(data, (*root / "library").string(), 200, 4, 120));
  }
  static void TearDownTestSuite() {
    if (root) fs::remove_all(*root);
    delete root;
    delete library;
    root = nullptr;
    library = nullptr;
  }
  void SetUp() override {
    TRAJEX_REQUIRE_REAL_DATA(found);
    (void)found;
    ASSERT_TRUE(library);
  }
  static std::string trajex() { return TRAJEX_CLI; }
  static std::string mpirun() {
#ifdef TRAJEX_MPIRUN
    return std::string(TRAJEX_MPIRUN) + " --allow-run-as-root --oversubscribe";
#else
    return "";
#endif
  }
  // A manifest of the first n good takes.
  static fs::path subset(int n, const std::string& name) {
    std::string text;
    for (int i = 0; i < n; ++i)
      text += "library/" + library->takes[static_cast<std::size_t>(i)] + "\n";
    const fs::path p = *root / name;
    std::ofstream(p) << text;
    return p;
  }

  static fs::path* root;
  static trajex::test::MotionLibrary* library;
};
fs::path* Batch::root = nullptr;
trajex::test::MotionLibrary* Batch::library = nullptr;

TEST_F(Batch, SameOutputsWithOneAndTwoThreadsAndThreeRanks) {
  const fs::path lib = *root / "library";
  const fs::path one = *root / "positions1", two = *root / "positions2",
                 ranks = *root / "positions3";
  // Corrupted takes fail, the batch goes on: exit code 1.
  EXPECT_EQ(run(trajex() + " batch --input " + lib.string() + " --op positions --jobs 1 -o " +
                one.string()),
            1);
  EXPECT_EQ(run(trajex() + " batch --input " + lib.string() + " --op positions --jobs 2 -o " +
                two.string()),
            1);
  const auto a = outputs(one, ".csv"), b = outputs(two, ".csv");
  EXPECT_EQ(a.size(), library->takes.size());
  EXPECT_TRUE(a == b) << "1 and 2 threads wrote different positions";
  // Outputs mirror the input tree.
  EXPECT_TRUE(fs::exists(one / "cmu/02/02_01_v000.csv"));
  EXPECT_TRUE(fs::exists(one / "bvh/bandai-namco/dataset-1_walk_normal_001_v007.csv"));
  const auto s = summary(one);
  EXPECT_EQ(s["takes"], library->takes.size() + library->corrupt.size());
  EXPECT_EQ(s["failed"], library->corrupt.size());
  for (const auto& r : s["results"])
    if (r["take"].get<std::string>().rfind("corrupt/", 0) == 0) {
      EXPECT_EQ(r["status"], "failed");
      EXPECT_NE(r["error"].get<std::string>().find("broken_"), std::string::npos) << r["error"];
    } else {
      EXPECT_EQ(r["status"], "ok") << r["take"] << ": " << r["error"];
    }
  // The truncated BVH names its file and line.
  const std::string csv = slurp(one / "summary.csv");
  EXPECT_NE(csv.find("broken_0.bvh:"), std::string::npos);
  if (mpirun().empty()) GTEST_SKIP() << "built without MPI";
  EXPECT_EQ(run(mpirun() + " -np 3 " + trajex() + " batch --input " + lib.string() +
                " --op positions -o " + ranks.string()),
            1);
  EXPECT_TRUE(outputs(ranks, ".csv") == a) << "3 MPI ranks wrote different positions";
  EXPECT_EQ(summary(ranks)["failed"], library->corrupt.size());
}

TEST_F(Batch, ExaggerateIsTheSameEverywhere) {
  const fs::path manifest = subset(24, "exaggerate.txt");
  std::vector<std::map<std::string, std::string>> runs;
  std::vector<std::string> commands{
      trajex() + " batch --manifest " + manifest.string() + " --op exaggerate --jobs 1 -o ",
      trajex() + " batch --manifest " + manifest.string() + " --op exaggerate --jobs 2 -o "};
  if (!mpirun().empty())
    commands.push_back(mpirun() + " -np 3 " + trajex() + " batch --manifest " + manifest.string() +
                       " --op exaggerate -o ");
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const fs::path out = *root / ("exaggerate" + std::to_string(i));
    ASSERT_EQ(run(commands[i] + out.string()), 0) << commands[i];
    runs.push_back(outputs(out, ".bvh"));
    EXPECT_EQ(runs.back().size(), 24u);
    const auto s = summary(out);
    for (const auto& r : s["results"])
      EXPECT_LT(r["figures"]["bone_error_after_ik"].get<double>(), 1e-6) << r["take"];
  }
  for (std::size_t i = 1; i < runs.size(); ++i) EXPECT_TRUE(runs[i] == runs[0]) << commands[i];
}

TEST_F(Batch, ResumeAfterAKilledRunRedoesOnlyWhatWasMissing) {
  const fs::path manifest = subset(60, "resume.txt");
  const fs::path out = *root / "resume";
  const std::string command = trajex() + " batch --manifest " + manifest.string() +
                              " --op exaggerate --jobs 1 -o " + out.string();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + command + " >/dev/null 2>&1").c_str(), nullptr);
    _exit(127);
  }
  // Kill it once some takes are done.
  auto records = [&] {
    int n = 0;
    if (fs::exists(out))
      for (const auto& e : fs::recursive_directory_iterator(out))
        n += e.path().filename().string().ends_with(".trajex.json");
    return n;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (records() < 10 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  const int done = records();
  ASSERT_GE(done, 10);
  ASSERT_LT(done, 60) << "the run finished before it could be killed";
  // No partial files: temporaries of the killed write are not outputs.
  EXPECT_EQ(run(command + " --resume"), 0);
  const auto s = summary(out);
  int reused = resumedCount(out);
  EXPECT_EQ(reused, done);
  EXPECT_EQ(s["failed"], 0);
  EXPECT_EQ(outputs(out, ".bvh").size(), 60u);
  // Again: everything is kept. Other options, or a changed input: redone.
  EXPECT_EQ(run(command + " --resume"), 0);
  reused = resumedCount(out);
  EXPECT_EQ(reused, 60);
  const fs::path changed = *root / "library" / library->takes[3];
  std::ofstream(changed, std::ios::app) << "\n";  // same motion, different bytes
  EXPECT_EQ(run(command + " --resume"), 0);
  reused = resumedCount(out);
  EXPECT_EQ(reused, 59);
  EXPECT_EQ(run(command + " --resume --sigma 0.05s"), 0);
  reused = resumedCount(out);
  EXPECT_EQ(reused, 0);
}

TEST_F(Batch, SegmentReportsF1ForLabelledTrials) {
  const char* env = std::getenv("TRAJEX_DATA_DIR");
  const std::string data = env ? env : TRAJEX_DEFAULT_DATA_DIR;
  const fs::path manifest = *root / "labelled.txt";
  std::ofstream(manifest) << data << "/asf-amc/86/86_01.amc\n" << data << "/asf-amc/02/02_01.amc\n";
  const fs::path out = *root / "segments";
  ASSERT_EQ(run(trajex() + " batch --manifest " + manifest.string() + " --op segment --labels " +
                data + "/segmentation/cmu86_segments.csv -o " + out.string()),
            0);
  EXPECT_TRUE(
      fs::exists(out / "86/86_01.segments.csv"));  // outside the manifest's folder: last two parts
  const auto s = summary(out);
  for (const auto& r : s["results"]) {
    if (r["take"] == "86/86_01") {
      EXPECT_EQ(r["figures"]["segments"], 7);
      EXPECT_NEAR(r["figures"]["f1"].get<double>(), 1.0, 1e-12);  // ±1 s: tp 6, fp 0
    } else {
      EXPECT_FALSE(r["figures"].contains("f1")) << "02_01 has no labels";
    }
  }
}

TEST_F(Batch, BadArgumentsAndManifests) {
  const fs::path bad = *root / "bad.txt";
  std::ofstream(bad) << "# takes\nlibrary/a.bvh\nlibrary/b.bvh skeleton.asf extra\n";
  const std::string err = (*root / "err.txt").string();
  const int status = std::system((trajex() + " batch --manifest " + bad.string() +
                                  " --op positions -o " + (*root / "x").string() + " 2>" + err)
                                     .c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(slurp(err).find("bad.txt:3: expected `TAKE [SKELETON.asf]`"), std::string::npos)
      << slurp(err);
  EXPECT_EQ(run(trajex() + " batch --op positions -o x"), 2);
  EXPECT_EQ(run(trajex() + " batch --input /nonexistent --op positions -o x"), 2);
  EXPECT_EQ(run(trajex() + " batch --input . --op wiggle -o x"), 2);
}

// The batch never writes where it reads or over its own outputs: -o is not the input folder or
// inside it, two takes never share an output, the summary is nobody's output, a take listed
// twice runs once, and manifest paths may hold spaces.
TEST_F(Batch, OutputsNeverMeetInputsOrEachOther) {
  const fs::path in = *root / "guard";
  fs::create_directories(in / "with space");
  const std::string walk = trajex::test::projectDataDir() + "/demo/walk.bvh";
  fs::copy_file(walk, in / "with space" / "walk one.bvh");
  auto batch = [&](const std::string& args) {
    const std::string err = (*root / "guard_err.txt").string();
    const int status =
        std::system((trajex() + " batch " + args + " 2>" + err + " >/dev/null").c_str());
    return std::make_pair(WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(err));
  };
  auto r = batch("--input " + in.string() + " --op positions -o " + in.string());
  EXPECT_EQ(r.first, 2);
  EXPECT_NE(r.second.find("is the input folder"), std::string::npos) << r.second;
  r = batch("--input " + in.string() + " --op positions -o " + (in / "out").string());
  EXPECT_EQ(r.first, 2);
  EXPECT_NE(r.second.find("inside the input folder"), std::string::npos) << r.second;
  fs::copy_file(walk, in / "summary.bvh");
  r = batch("--input " + in.string() + " --op positions -o " + (*root / "guard_out").string());
  EXPECT_EQ(r.first, 2);
  EXPECT_NE(r.second.find("the batch summary"), std::string::npos) << r.second;
  fs::remove(in / "summary.bvh");
  // A manifest: a path with spaces, listed twice.
  const fs::path manifest = in / "takes.txt";
  std::ofstream(manifest) << "with space/walk one.bvh\n  with space/walk one.bvh  # again\n";
  const fs::path out = *root / "guard_manifest";
  r = batch("--manifest " + manifest.string() + " --op positions -o " + out.string());
  ASSERT_EQ(r.first, 0) << r.second;
  EXPECT_EQ(summary(out)["takes"].get<int>(), 1);
  EXPECT_TRUE(fs::exists(out / "with space" / "walk one.csv"));
  // --resume redoes a take whose output was cut short since.
  const fs::path csv = out / "with space" / "walk one.csv";
  const std::string whole = slurp(csv);
  fs::resize_file(csv, whole.size() / 2);
  r = batch("--manifest " + manifest.string() + " --op positions --resume -o " + out.string());
  ASSERT_EQ(r.first, 0) << r.second;
  EXPECT_EQ(resumedCount(out), 0);
  EXPECT_EQ(slurp(csv), whole);
  r = batch("--manifest " + manifest.string() + " --op positions --resume -o " + out.string());
  EXPECT_EQ(resumedCount(out), 1);
}

}  // namespace
