// End-to-end tests of the trajex command line: exit codes, outputs and error messages.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "process.h"
#include "test_data.h"

namespace fs = std::filesystem;

namespace {

using Result = trajex::test::ProcessResult;
using trajex::test::slurp;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override { dir = trajex::test::freshTestFolder("cli"); }
  void TearDown() override { fs::remove_all(dir); }

  Result run(const std::string& args) {
    return trajex::test::runShell(std::string(TRAJEX_CLI) + " " + args, dir);
  }

  fs::path write(const std::string& name, const std::string& content) {
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }

  static std::string smallBvh() {
    return "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition "
           "Zrotation "
           "Yrotation Xrotation\n\tJOINT Spine\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 3 Zrotation "
           "Yrotation "
           "Xrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 8 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 3\n"
           "Frame Time: 0.04\n0 90 0 0 0 0 0 0 0\n1 90 0 0 0 0 0 0 90\n2 90 0 0 0 0 0 0 0\n";
  }

  fs::path dir;
};

TEST_F(Cli, InfoPrintsTextAndJson) {
  const fs::path bvh = write("small.bvh", smallBvh());
  Result r = run("info " + bvh.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("joints:    2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frames:    3"), std::string::npos) << r.out;
  r = run("info --json " + bvh.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["joints"], 2);
  EXPECT_EQ(j["frames"], 3);
  EXPECT_DOUBLE_EQ(j["fps"].get<double>(), 25.0);
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 0.12);
  EXPECT_EQ(j["channels"], 9);
  EXPECT_EQ(j["joint_names"], (nlohmann::json{"Hips", "Spine"}));
  EXPECT_TRUE(j.contains("units"));
}

// The minor page faults of one run of trajex with `args`, GLIBC_TUNABLES set to `tunables` (or
// unset for nullptr); 0 when the run failed.
long pageFaultsOf(const std::vector<std::string>& args, const char* tunables) {
  std::vector<char*> argv{const_cast<char*>(TRAJEX_CLI)};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t child = fork();
  if (child == 0) {
    if (tunables)
      setenv("GLIBC_TUNABLES", tunables, 1);
    else
      unsetenv("GLIBC_TUNABLES");
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execv(TRAJEX_CLI, argv.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  if (child < 0 || wait4(child, &status, 0, &usage) != child || !WIFEXITED(status) ||
      WEXITSTATUS(status) != 0)
    return 0;
  return usage.ru_minflt;
}

// trajex starts itself again with glibc's malloc asking for huge pages for its large blocks
// (trajex/core/huge_pages.h): a long take's buffers then cost a fraction of the page faults, with
// the same output. A user's own setting of the tunable is kept.
#if defined(__SANITIZE_ADDRESS__)
#define TRAJEX_CLI_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TRAJEX_CLI_TEST_ASAN 1
#endif
#endif
TEST_F(Cli, LongTakesAreReadOntoHugePages) {
#ifdef TRAJEX_CLI_TEST_ASAN
  GTEST_SKIP() << "AddressSanitizer has its own allocator";
#endif
  if (slurp("/sys/kernel/mm/transparent_hugepage/enabled").find("[never]") != std::string::npos)
    GTEST_SKIP() << "transparent huge pages are off on this machine";
  // The small take's three frames repeated: 150,000 frames of 9 channels, 6 MB of text.
  std::string bvh = smallBvh();
  const std::string rows = bvh.substr(bvh.find("0 90 0"));
  bvh = bvh.substr(0, bvh.find("Frames: 3")) + "Frames: 150000\nFrame Time: 0.04\n";
  for (int i = 0; i < 50000; ++i) bvh += rows;
  const fs::path take = write("long.bvh", bvh);
  const long huge =
      pageFaultsOf({"positions", take.string(), "-o", (dir / "a.npy").string()}, nullptr);
  const long small = pageFaultsOf({"positions", take.string(), "-o", (dir / "b.npy").string()},
                                  "glibc.malloc.hugetlb=0");
  ASSERT_GT(huge, 0);
  ASSERT_GT(small, 0);
  EXPECT_LT(huge, small / 2) << huge << " page faults with huge pages, " << small << " without";
  EXPECT_EQ(slurp(dir / "a.npy"), slurp(dir / "b.npy"));
}

TEST_F(Cli, PositionsWritesTheDocumentedCsv) {
  const fs::path bvh = write("small.bvh", smallBvh());
  const fs::path csv = dir / "pos.csv";
  Result r = run("positions " + bvh.string() + " -o " + csv.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(slurp(csv));
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(lines, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 1u + 3 * 2);
  EXPECT_EQ(rows[0], "frame,time,joint,x,y,z");
  EXPECT_EQ(rows[1], "0,0,Hips,0,90,0");
  EXPECT_EQ(rows[2], "0,0,Spine,0,100,0");
  EXPECT_EQ(rows[3], "1,0.04,Hips,1,90,0");
  EXPECT_EQ(rows[6], "2,0.08,Spine,2,100,0");
}

TEST_F(Cli, PositionsInMetresUsesTheGuessedUnitAndSaysSo) {
  const fs::path bvh = write("small.bvh", smallBvh());
  const fs::path csv = dir / "pos.csv";
  Result r = run("positions " + bvh.string() + " --units m -o " + csv.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("does not state its length unit"), std::string::npos) << r.err;
  const double scale =
      nlohmann::json::parse(run("info --json " + bvh.string()).out)["units"]["metres_per_unit"];
  std::istringstream rows(slurp(csv));
  std::string header, first;
  std::getline(rows, header);
  std::getline(rows, first);
  std::vector<std::string> fields;
  std::istringstream row(first);
  for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
  ASSERT_EQ(fields.size(), 6u) << first;
  EXPECT_EQ(fields[2], "Hips");
  EXPECT_NEAR(std::stod(fields[4]), 90 * scale, 1e-8) << first;
}

TEST_F(Cli, ConvertWritesABvhThatReadsBack) {
  const fs::path bvh = write("small.bvh", smallBvh());
  const fs::path out = dir / "out.bvh";
  Result r = run("convert " + bvh.string() + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("info --json " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["frames"], 3);
}

TEST_F(Cli, BadInputExitsWithCodeTwoAndNamesFileAndLine) {
  std::string text = smallBvh();
  text.replace(text.find("2 90 0 0 0 0 0 0 0"), 18, "2 90 0 0 0 0 0 0");
  const fs::path bvh = write("bad.bvh", text);
  const fs::path csv = dir / "pos.csv";
  Result r = run("positions " + bvh.string() + " -o " + csv.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(bvh.string() + ":21: expected 9 channel values on frame 2, found 8"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(csv)) << "no output on error";
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << "temporary file left";
}

TEST_F(Cli, MissingFileUnknownOptionAndMissingOutput) {
  EXPECT_EQ(run("info " + (dir / "nope.bvh").string()).code, 2);
  EXPECT_EQ(run("info --no-such-flag x.bvh").code, 2);
  const fs::path bvh = write("small.bvh", smallBvh());
  EXPECT_EQ(run("positions " + bvh.string()).code, 2);
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("positions " + bvh.string() + " --units furlongs -o x.csv").code, 2);
}

TEST_F(Cli, NeverOverwritesTheInput) {
  const fs::path bvh = write("small.bvh", smallBvh());
  Result r = run("convert " + bvh.string() + " -o " + bvh.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("refusing to overwrite an input file"), std::string::npos);
  EXPECT_EQ(slurp(bvh), smallBvh());
}

TEST_F(Cli, AmcWithoutSkeletonNeedsExactlyOneAsfBeside) {
  write("take.amc", ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\n");
  Result r = run("info " + (dir / "take.amc").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no .asf file"), std::string::npos) << r.err;
}

TEST_F(Cli, RealAmcFindsItsAsfAndConvertsToBvh) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const std::string amc = data + "/asf-amc/02/02_01.amc";
  Result r = run("info --json " + amc);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["joints"], 31);
  EXPECT_EQ(j["frames"], 343);
  EXPECT_DOUBLE_EQ(j["fps"].get<double>(), 120.0);
  EXPECT_TRUE(j["units"]["length_known"].get<bool>());
  const fs::path out = dir / "02_01.bvh";
  r = run("convert " + amc + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("info --json " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["channels"], 96);
  // --fps overrides the AMC default.
  r = run("info --json --fps 60 " + amc);
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.out)["duration_s"].get<double>(), 343 / 60.0);
}

TEST_F(Cli, FilterWritesTrajectoriesResponseAndBoneLengths) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const std::string amc = data + "/asf-amc/02/02_01.amc";
  const fs::path out = dir / "f.csv", response = dir / "r.csv", bones = dir / "b.csv";
  Result r = run("filter " + amc + " --mode cartoon --sigma 0.1s --amount 0.01 -o " + out.string() +
                 " --response " + response.string() + " --bone-lengths " + bones.string());
  ASSERT_EQ(r.code, 0) << r.err;
  auto lines = [](const std::string& text) {
    std::vector<std::string> v;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  };
  const auto f = lines(slurp(out));
  ASSERT_EQ(f.size(), 1u + 343 * 31);
  EXPECT_EQ(f[0], "frame,time,joint,x,y,z");
  EXPECT_EQ(f.back().rfind("342,", 0), 0u) << "the take's own frames, 0-based";
  const auto rr = lines(slurp(response));
  EXPECT_EQ(rr[0], "frame,time,joint,rx,ry,rz,magnitude");
  EXPECT_EQ(rr.size(), 1u + 343 * 31);
  const auto b = lines(slurp(bones));
  EXPECT_EQ(b[0], "frame,time,bone,length,relative_change");
  EXPECT_GT(b.size(), 1u + 343 * 20);
  EXPECT_NE(r.out.find("largest bone-length change"), std::string::npos);
  // Seed mode with σ in frames.
  r = run("filter " + amc + " --mode seed --sigma 0.7f -o " + out.string());
  EXPECT_EQ(r.code, 0) << r.err;
}

// The paper filters a motion segment: `filter --frames a:b` writes only those frames, numbered
// as in the take, with the seed filter translated to start where each joint is at a.
TEST_F(Cli, FilterOfAFrameRangeStartsWhereTheJointsAre) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const std::string amc = data + "/asf-amc/02/02_05.amc";
  const fs::path in = dir / "in.csv", out = dir / "f.csv", bones = dir / "b.csv";
  ASSERT_EQ(run("positions " + amc + " -o " + in.string()).code, 0);
  const Result r = run("filter " + amc + " --mode seed --sigma 0.6f --frames 300:420 -o " +
                       out.string() + " --bone-lengths " + bones.string());
  ASSERT_EQ(r.code, 0) << r.err;
  auto rows = [](const std::string& text, const std::string& prefix) {
    std::vector<std::string> v;
    std::istringstream lines(text);
    for (std::string l; std::getline(lines, l);)
      if (l.rfind(prefix, 0) == 0) v.push_back(l);
    return v;
  };
  const std::string filtered = slurp(out);
  EXPECT_EQ(std::count(filtered.begin(), filtered.end(), '\n'), 1 + 121 * 31);
  EXPECT_TRUE(rows(filtered, "299,").empty());
  EXPECT_EQ(rows(filtered, "421,").size(), 0u);
  // At frame 300 every joint is where the take has it (the time column is the take's too).
  const auto start = rows(filtered, "300,");
  ASSERT_EQ(start.size(), 31u);
  EXPECT_EQ(start, rows(slurp(in), "300,"));
  EXPECT_FALSE(rows(slurp(bones), "300,").empty());
  EXPECT_TRUE(rows(slurp(bones), "299,").empty());
  EXPECT_EQ(
      run("filter " + amc + " --mode seed --sigma 0.6f --frames 0:10,20:30 -o " + out.string())
          .code,
      2);
  EXPECT_EQ(
      run("filter " + amc + " --mode seed --sigma 0.6f --frames 300:99999 -o " + out.string()).code,
      2);
}

TEST_F(Cli, FilterRejectsBadSigmaAndOptions) {
  const fs::path bvh = write("small.bvh", smallBvh());
  const fs::path out = dir / "f.csv";
  for (const std::string sigma : {"0.5", "0s", "-1f", "nan s", "abc"}) {
    Result r =
        run("filter " + bvh.string() + " --mode seed --sigma '" + sigma + "' -o " + out.string());
    EXPECT_EQ(r.code, 2) << sigma;
    EXPECT_NE(r.err.find("--sigma"), std::string::npos) << r.err;
  }
  EXPECT_EQ(run("filter " + bvh.string() + " --mode blur --sigma 1f -o " + out.string()).code, 2);
  EXPECT_EQ(run("filter " + bvh.string() + " --mode cartoon --sigma 1f --boundary wrap -o " +
                out.string())
                .code,
            2);
  EXPECT_EQ(
      run("filter " + bvh.string() + " --mode seed --sigma 1f --amount 2 -o " + out.string()).code,
      2);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, StretchReportsTheFitAndReachesTheTarget) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const std::string amc = data + "/asf-amc/02/02_05.amc";
  const fs::path out = dir / "s.csv", report = dir / "s.json";
  Result r = run("stretch " + amc + " --stretch 5 --joints rwrist,lwrist --frames 300:420 -o " +
                 out.string() + " --report " + report.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(report));
  ASSERT_EQ(j["segments"].size(), 1u);
  const auto& seg = j["segments"][0];
  EXPECT_EQ(seg["first_frame"], 300);
  EXPECT_EQ(seg["last_frame"], 420);
  ASSERT_EQ(seg["joints"].size(), 2u);
  for (const auto& joint : seg["joints"]) {
    EXPECT_EQ(joint["method"], "interpolate");
    EXPECT_LT(joint["end_point_error"].get<double>(), 1e-9);
    EXPECT_TRUE(joint.contains("sigma_weight"));
    EXPECT_TRUE(joint.contains("rotation_deg"));
    EXPECT_LT(joint["end_point_line_max_distance_over_chord"].get<double>(), 0.05);
  }
  // An absolute target, read back from the CSV at the last frame of the range.
  r = run("stretch " + amc + " --target rwrist=10,15,-20 --frames 300:420 -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream in(slurp(out));
  bool found = false;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("420,", 0) == 0 && line.find(",rwrist,") != std::string::npos) {
      found = true;
      EXPECT_NE(line.find(",rwrist,10,15,-20"), std::string::npos) << line;
    }
  EXPECT_TRUE(found);
}

// End points are met after IK: the punch stretched ×3 and an off-line point the arm can reach
// (7.3 units from the shoulder, the arm is 8.4) end within 1 mm of their targets; a point 2.8 m
// above the ground with the feet held is reported with its shortfall in metres (2.4 m: held feet
// come first, the end point is not allowed to lift the body off them). The same from a
// scene, which runs the same operation. Measured: 0.14 mm and 0.41 mm.
TEST_F(Cli, EndPointsAreMetAfterIk) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const std::string amc = data + "/asf-amc/02/02_05.amc";
  const fs::path out = dir / "e.bvh", report = dir / "e.json", csv = dir / "e.csv";
  auto endPoint = [&](const std::string& edit) {
    const Result r = run("exaggerate " + amc + " " + edit + " --frames 300:420 -o " + out.string() +
                         " --report " + report.string());
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("end points after IK"), std::string::npos) << r.out;
    const auto j = nlohmann::json::parse(slurp(report));
    EXPECT_EQ(j["ik"]["end_point_tolerance_m"], 1e-3);
    EXPECT_GT(j["metres_per_unit"].get<double>(), 0.05);
    return j["ik"]["target_end_points"].at(0);
  };
  for (const std::string edit :
       {"--stretch 3 --joints rwrist", "--target rwrist=1.3178,23.8183,2.1640"}) {
    SCOPED_TRACE(edit);
    const auto e = endPoint(edit);
    EXPECT_TRUE(e["reached"].get<bool>());
    EXPECT_LE(e["end_point_error_after_ik_m"].get<double>(), 1e-3);
    // What the BVH holds, read back: the wrist at frame 420.
    ASSERT_EQ(run("positions " + out.string() + " --units m -o " + csv.string()).code, 0);
    EXPECT_NE(slurp(csv).find("420,"), std::string::npos);
  }
  const auto far = endPoint("--target rwrist=6,80,-3 --keep-feet");
  EXPECT_FALSE(far["reached"].get<bool>());
  EXPECT_GT(far["end_point_error_after_ik_m"].get<double>(), 1.0);
  EXPECT_NEAR(far["end_point_error_after_ik_m"].get<double>(),
              far["end_point_error_after_ik"].get<double>() * 0.056444, 1e-3);
  // A scene's stretch goes through the same operation.
  const fs::path scene = dir / "stretch.json";
  {
    std::ofstream f(scene);
    f << R"({"characters": [{"name": "a", "file": ")" << amc
      << R"(", "exaggerate": {"stretch": 3, "joints": ["rwrist"], "frames": [300, 420]}}]})";
  }
  const Result c = run("compose " + scene.string() + " -o " + (dir / "scene").string());
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("IK: 1 of 1 within 1 mm"), std::string::npos) << c.out;
}

TEST_F(Cli, StretchReadsTargetsFromJson) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const std::string amc = data + "/asf-amc/02/02_05.amc";
  const fs::path json =
      write("targets.json", R"({"targets": {"rwrist": [10, 15, -20], "lwrist": [5, 15, -20]}})");
  const fs::path out = dir / "s.csv";
  Result r = run("stretch " + amc + " --targets-json " + json.string() + " --frames 300:420 -o " +
                 out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(out);
  EXPECT_NE(csv.find("420,3.5,rwrist,10,15,-20\n"), std::string::npos);
  EXPECT_NE(csv.find("420,3.5,lwrist,5,15,-20\n"), std::string::npos);
  const fs::path bad = write("bad.json", R"({"targets": {"rwrist": [10, 15]}})");
  r = run("stretch " + amc + " --targets-json " + bad.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/targets/rwrist: expected three numbers"), std::string::npos) << r.err;
  const fs::path broken = write("broken.json", "{\"targets\": ");
  EXPECT_EQ(
      run("stretch " + amc + " --targets-json " + broken.string() + " -o " + out.string()).code, 2);
}

TEST_F(Cli, StretchRejectsBadTargetsAndRanges) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const std::string amc = data + "/asf-amc/02/02_05.amc";
  const fs::path out = dir / "s.csv";
  Result r = run("stretch " + amc + " --target nose=1,2,3 -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown joint; the take's joints are: root, lhipjoint"), std::string::npos)
      << r.err;
  r = run("stretch " + amc + " --target rwrist=1,2,3 --target rwrist=4,5,6 -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("has two targets"), std::string::npos) << r.err;
  r = run("stretch " + amc + " --stretch 2 --frames 40:40 -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is empty"), std::string::npos) << r.err;
  EXPECT_EQ(run("stretch " + amc + " --stretch 2 --frames 10:99999 -o " + out.string()).code, 2);
  EXPECT_EQ(run("stretch " + amc + " --stretch 2 --sigma-range 0.4,1.0 -o " + out.string()).code,
            2);
  EXPECT_EQ(run("stretch " + amc + " --target rwrist=1,2 -o " + out.string()).code, 2);
  EXPECT_EQ(run("stretch " + amc + " -o " + out.string()).code, 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, ExaggerateWritesARigidBvhThatReadsBack) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const std::string amc = data + "/asf-amc/02/02_01.amc";
  const fs::path out = dir / "ex.bvh", report = dir / "ex.json", csv = dir / "ex.csv";
  Result r = run("exaggerate " + amc + " --amount 0.01 --sigma 0.1s --keep-feet -o " +
                 out.string() + " --report " + report.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(report));
  const auto& ik = j["ik"];
  EXPECT_GT(ik["bone_length_change_before_ik_max_relative"].get<double>(), 0.05);
  EXPECT_LE(ik["bone_length_error_after_ik_max_relative"].get<double>(), 1e-9);
  EXPECT_LT(ik["foot_skate_after_m_per_s"].get<double>(),
            ik["foot_skate_before_m_per_s"].get<double>());
  EXPECT_TRUE(ik.contains("tracking_rms"));
  // The BVH reads back with the same skeleton size and frame count.
  r = run("info --json " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto info = nlohmann::json::parse(r.out);
  EXPECT_EQ(info["joints"], 31);
  EXPECT_EQ(info["frames"], 343);
  EXPECT_EQ(info["channels"], 96);
  // End-point targets reach the report too.
  r = run("exaggerate " + amc + " --stretch 2 --joints lwrist --frames 100:200 -o " + out.string() +
          " --report " + report.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto k = nlohmann::json::parse(slurp(report));
  ASSERT_EQ(k["ik"]["target_end_points"].size(), 1u);
  EXPECT_EQ(k["segments"][0]["joints"][0]["joint"], "lwrist");
}

TEST_F(Cli, ExaggerateNeedsExactlyOneKindOfChange) {
  const fs::path bvh = write("small.bvh", smallBvh());
  const fs::path out = dir / "ex.bvh";
  EXPECT_EQ(run("exaggerate " + bvh.string() + " -o " + out.string()).code, 2);
  EXPECT_EQ(
      run("exaggerate " + bvh.string() + " --amount 0.01 --stretch 2 -o " + out.string()).code, 2);
  EXPECT_EQ(
      run("exaggerate " + bvh.string() + " --mode seed --amount 0.01 -o " + out.string()).code, 2);
  EXPECT_EQ(run("exaggerate " + bvh.string() + " --amount 0.01 --sigma 3 -o " + out.string()).code,
            2);
  EXPECT_FALSE(fs::exists(out));
  Result r = run("exaggerate " + bvh.string() + " --amount 0.001 --sigma 1f -o " + out.string());
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST_F(Cli, RetargetToAChildWritesABvhAndAReport) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const std::string amc = data + "/asf-amc/02/02_01.amc";
  const fs::path out = dir / "child.bvh", report = dir / "child.json";
  Result r = run("retarget " + amc + " --to child --age 6 --method sync -o " + out.string() +
                 " --report " + report.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(report));
  EXPECT_DOUBLE_EQ(j["child_stature_m"].get<double>(), 1.157);
  EXPECT_LT(j["leg_ratio"].get<double>(), 1.0);
  // The synchronised child keeps the adult's step timing and place without sliding.
  const double adultSlide = j["source"]["foot_skate_m_per_s"].get<double>();
  EXPECT_LE(j["child"]["foot_skate_m_per_s"].get<double>(), 1.2 * adultSlide);
  EXPECT_EQ(j["child"]["contact_onsets"], j["source"]["contact_onsets"]);
  EXPECT_LE(j["contact_onset_offset_max_frames"].get<double>(), 2);
  EXPECT_LE(std::abs(j["stance_hover_m"].get<double>()), 0.01);
  EXPECT_LE(j["progress_gap_end_m"].get<double>(), 0.05);
  EXPECT_TRUE(j["progress_gap_10s_m"].is_null());  // a 2.9 s take
  EXPECT_NE(r.out.find("stance-foot slide"), std::string::npos) << r.out;
  r = run("info --json " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["frames"], 343);
  // Velocity: the child's own pace, √k of the adult's in √k of the time; naive slides.
  r = run("retarget " + amc + " --to child --age 6 --method velocity -o " + out.string() +
          " --report " + report.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto v = nlohmann::json::parse(slurp(report));
  EXPECT_NEAR(v["time_scale"].get<double>(), std::sqrt(v["leg_ratio"].get<double>()), 1e-12);
  EXPECT_LE(v["child"]["foot_skate_m_per_s"].get<double>(), 1.2 * adultSlide);
  r = run("info --json " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["frames"],
            static_cast<int>(std::floor(342 * v["time_scale"].get<double>() + 1e-9)) + 1);
  r = run("retarget " + amc + " --to child --age 6 --method naive -o " + out.string() +
          " --report " + report.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(nlohmann::json::parse(slurp(report))["child"]["foot_skate_m_per_s"].get<double>(),
            2 * adultSlide);
  EXPECT_EQ(run("retarget " + amc + " --to child --age 1 -o " + out.string()).code, 2);
  EXPECT_EQ(run("retarget " + amc + " --to child -o " + out.string()).code, 2);
  EXPECT_EQ(run("retarget " + amc + " --to child --age 6 --height 1.2 -o " + out.string()).code, 2);
  r = run("retarget " + amc + " --to " + (dir / "nothere.bvh").string() + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cannot open the file"), std::string::npos) << r.err;
  // Onto another skeleton file, with the built-in joint maps or a user map.
  const std::string cgspeed = data + "/bvh/cmu-cgspeed/131_01.bvh";
  r = run("retarget " + amc + " --to " + cgspeed + " -o " + out.string() + " --report " +
          report.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto onto = nlohmann::json::parse(slurp(report));
  EXPECT_EQ(onto["joint_pairs"]["lfemur"], "LeftHip");
  EXPECT_EQ(onto["method"], "sync");
  EXPECT_LT(onto["root_progress_gap_end"].get<double>(), 1.0);  // keeps pace (CMU units)
  const fs::path map = write("map.json", R"({"nope": "Hips"})");
  r = run("retarget " + amc + " --to " + cgspeed + " --map " + map.string() + " -o " +
          out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("the source has no joint 'nope'"), std::string::npos) << r.err;
}

TEST_F(Cli, ComposeWritesEveryCharacterAndOnePositionsFile) {
  const std::string walk = trajex::test::projectDataDir() + "/demo/walk.bvh";
  const fs::path scene = write(
      "scene.json", R"({"characters": [{"name": "adult", "file": ")" + walk +
                        R"("}, {"name": "child", "file": ")" + walk +
                        R"(", "offset": [18, 0, 0], "retarget": {"to": "child", "age": 6}}]})");
  const fs::path out = dir / "out";
  Result r = run("compose " + scene.string() + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "adult.bvh"));
  EXPECT_TRUE(fs::exists(out / "child.bvh"));
  const std::string csv = slurp(out / "positions.csv");
  EXPECT_EQ(csv.rfind("character,frame,time,joint,x,y,z\n", 0), 0u);
  EXPECT_NE(csv.find("\nchild,959,"), std::string::npos);
  const fs::path bad =
      write("bad.json", R"({"characters": [{"file": "a.bvh", "offset": "left"}]})");
  r = run("compose " + bad.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/characters/0/offset: expected three numbers"), std::string::npos) << r.err;
}

// The bundled hand-in-hand scene, as a user runs it: the summary and the report give the held
// gap in units and in centimetres, and the written BVHs hold it on every frame.
TEST_F(Cli, ComposeReportsTheHeldContactGap) {
  const std::string scene = trajex::test::projectDataDir() + "/scenes/hand_in_hand.json";
  const fs::path out = dir / "out", report = dir / "report.json";
  Result r = run("compose " + scene + " -o " + out.string() + " --report " + report.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("contact adult.LeftWrist - child.RightWrist: held frames 0..959 (960)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("within 1 cm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("blend: none"), std::string::npos) << r.out;
  const auto json = nlohmann::json::parse(slurp(report));
  ASSERT_EQ(json["contacts"].size(), 1u);
  const auto& c = json["contacts"][0];
  EXPECT_EQ(c["frames"], nlohmann::json({0, 959}));
  EXPECT_TRUE(c["blend_in_frames"].is_null());
  EXPECT_TRUE(c["blend_out_frames"].is_null());
  EXPECT_EQ(c["held"]["frames"], 960);
  EXPECT_EQ(c["blend"]["frames"], 0);
  EXPECT_LE(c["held"]["gap_max_m"].get<double>(), 0.01);
  EXPECT_NEAR(c["held"]["gap_max_m"].get<double>(),
              c["held"]["gap_max"].get<double>() * c["metres_per_unit"].get<double>(), 1e-12);
  EXPECT_GT(c["before_ik"]["gap_mean_m"].get<double>(), 0.3);
  EXPECT_TRUE(c["held_within_tolerance"].get<bool>());
  EXPECT_EQ(json["characters"].size(), 2u);
  // The wrists in the written files, in metres, first and last frames included.
  for (const char* name : {"adult", "child"}) {
    r = run("positions " + (out / (std::string(name) + ".bvh")).string() + " --units m -o " +
            (dir / (std::string(name) + ".csv")).string());
    ASSERT_EQ(r.code, 0) << r.err;
  }
  auto wrist = [&](const char* name, const std::string& joint) {
    std::vector<std::array<double, 3>> p;
    std::istringstream in(slurp(dir / (std::string(name) + ".csv")));
    std::string line;
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::stringstream cells(line);
      for (std::string cell; std::getline(cells, cell, ',');) f.push_back(cell);
      if (f.size() == 6 && f[2] == joint)
        p.push_back({std::stod(f[3]), std::stod(f[4]), std::stod(f[5])});
    }
    return p;
  };
  const auto a = wrist("adult", "LeftWrist"), b = wrist("child", "RightWrist");
  ASSERT_EQ(a.size(), 960u);
  ASSERT_EQ(b.size(), 960u);
  for (std::size_t f = 0; f < a.size(); ++f)
    ASSERT_LE(std::hypot(a[f][0] - b[f][0], a[f][1] - b[f][1], a[f][2] - b[f][2]), 0.01)
        << "frame " << f;
}

TEST_F(Cli, SegmentAndEvaluateAgainstTheLabels) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const std::string amc = data + "/asf-amc/86/86_01.amc";
  const std::string labels = data + "/segmentation/cmu86_segments.csv";
  const fs::path csv = dir / "seg.csv", json = dir / "seg.json", cue = dir / "cue.csv",
                 clips = dir / "clips";
  Result r = run("segment " + amc + " -o " + csv.string() + " --json " + json.string() + " --cue " +
                 cue.string() + " --export-clips " + clips.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(csv).rfind("segment,start_frame,end_frame,start_s,end_s,score,label\n0,0,", 0),
            0u);
  EXPECT_EQ(nlohmann::json::parse(slurp(json))["frames_are_zero_based"], true);
  EXPECT_EQ(slurp(cue).rfind("frame,time,cue\n", 0), 0u);
  EXPECT_TRUE(fs::exists(clips / "86_01_segment00.bvh"));
  r = run("segment-eval --truth " + labels + " --trial 86_01 --pred " + csv.string() +
          " --tolerance 1s --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto e = nlohmann::json::parse(r.out);
  for (const char* key : {"precision", "recall", "f1", "tp", "fp", "fn"})
    EXPECT_TRUE(e.contains(key)) << key;
  EXPECT_GE(e["f1"].get<double>(), 0.99);  // measured 1.00 (tp 6, fp 0)
  r = run("segment-eval --truth " + labels + " --trial 86_01 --pred " + csv.string());
  EXPECT_NE(r.out.find("precision"), std::string::npos);
  // Unknown trial, and segments of another take (frame counts disagree): clear errors.
  r = run("segment-eval --truth " + labels + " --trial 42_01 --pred " + csv.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no segments for trial '42_01'"), std::string::npos) << r.err;
  r = run("segment-eval --truth " + labels + " --trial 86_09 --pred " + csv.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cover 4579 frames but trial 86_09 has 4794"), std::string::npos) << r.err;
  // An empty prediction (no cuts) is a stated result: F1 0.
  const fs::path one =
      write("one.csv", "segment,start_frame,end_frame,start_s,end_s,score\n0,0,4578,0,38.15,1\n");
  r = run("segment-eval --truth " + labels + " --trial 86_01 --pred " + one.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["f1"], 0.0);
  EXPECT_EQ(run("segment " + amc + " --min-length 3f -o " + csv.string()).code, 2);
}

// A minimum segment longer than the take is not a mistake: it cannot be met, so the take stays
// one segment (it used to overflow into ten short ones).
TEST_F(Cli, MinimumLongerThanTheTakeLeavesOneSegment) {
  const std::string walk = trajex::test::projectDataDir() + "/demo/walk.bvh";
  const fs::path csv = dir / "one.csv";
  const Result r = run("segment " + walk + " --min-length 1e8s -o " + csv.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = slurp(csv);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2) << text;
  EXPECT_EQ(text.rfind("segment,start_frame,end_frame,start_s,end_s,score,label\n0,0,959,", 0), 0u)
      << text;
}

TEST_F(Cli, SegmentWithTheBaselinesAndByVoting) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const std::string amc = data + "/asf-amc/86/86_09.amc";
  const std::string labels = data + "/segmentation/cmu86_segments.csv";
  auto f1 = [&](const std::string& options) {
    const fs::path csv = dir / "seg.csv";
    const Result r = run("segment " + amc + " " + options + " -o " + csv.string());
    EXPECT_EQ(r.code, 0) << options << ": " << r.err;
    const Result e = run("segment-eval --truth " + labels + " --trial 86_09 --pred " +
                         csv.string() + " --tolerance 1s --json");
    EXPECT_EQ(e.code, 0) << e.err;
    return e.code == 0 ? nlohmann::json::parse(e.out)["f1"].get<double>() : -1.0;
  };
  // Measured: ppca 0.80, pca 0.46, three widths voting 1.00, and 0.80 with the cuts that
  // close the sitting down and standing up kept (see the README's table).
  EXPECT_GE(f1("--method ppca"), 0.75);
  EXPECT_GE(f1("--method pca"), 0.4);
  EXPECT_LT(f1("--method ppca --ppca-rise 15"), 0.5);  // the paper's R over-cuts these features
  EXPECT_GE(f1("--sigma 0.05s --sigma 0.1s --sigma 0.2s --vote"), 0.99);
  EXPECT_LT(f1("--sigma 0.05s --sigma 0.1s --sigma 0.2s --vote --keep-transitions"), 0.81);
  EXPECT_EQ(run("segment " + amc + " --method ppca --threshold -1 -o x.csv").code, 2);
}

// The benchmark made from the real takes, scored whole by segment-eval; the one-trial mode
// reads its labels too. Mistakes in the folder name the file and the field.
TEST_F(Cli, SegmentBenchmarkIsBuiltAndScored) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const fs::path bench = dir / "bench";
  Result r = run("segment-benchmark --data " + data + " -o " + bench.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("24 joined takes"), std::string::npos) << r.out;
  // A folder that is not empty is refused, and left as it was.
  r = run("segment-benchmark --data " + data + " -o " + bench.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not empty"), std::string::npos) << r.err;

  for (const char* half : {"tune", "test"}) {
    const fs::path json = dir / (std::string(half) + ".json");
    r = run("segment-eval --benchmark " + bench.string() + " --half " + half + " --json " +
            json.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("false cuts per minute"), std::string::npos) << r.out;
    const auto j = nlohmann::json::parse(slurp(json));
    EXPECT_EQ(j["half"], half);
    EXPECT_GE(j["joined"]["takes"].get<int>(), 10);
    EXPECT_GE(j["steady"]["takes"].get<int>(), 8);
    for (const char* tolerance : {"within_0_5s", "within_1s"}) {
      const double f1 = j["joined"][tolerance]["f1"];
      EXPECT_GE(f1, 0.0);
      EXPECT_LE(f1, 1.0);
    }
    EXPECT_GE(j["steady"]["false_cuts_per_minute"].get<double>(), 0.0);
    for (const char* family : {"cmu86", "cmu02", "cgspeed131", "bandai"})
      EXPECT_TRUE(j["families"][family].contains("joined")) << half << " " << family;
    for (const auto& t : j["takes"]) {
      EXPECT_EQ(t["half"], half);
    }
  }
  // Method options apply to every take; a bare --json prints the report.
  r = run("segment-eval --benchmark " + bench.string() + " --half test --min-length 2s --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["half"], "test");

  // The one-trial mode reads labels.csv.
  const fs::path csv = dir / "joined_03.csv";
  r = run("segment " + (bench / "joined_03.bvh").string() + " -o " + csv.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("segment-eval --truth " + (bench / "labels.csv").string() + " --trial joined_03 --pred " +
          csv.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out).contains("f1"));

  // The two modes do not mix; the method options need --benchmark.
  r = run("segment-eval --benchmark " + bench.string() + " --truth " +
          (bench / "labels.csv").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--truth"), std::string::npos) << r.err;
  r = run("segment-eval --truth " + (bench / "labels.csv").string() + " --trial joined_03 --pred " +
          csv.string() + " --method pca");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--method"), std::string::npos) << r.err;
  r = run("segment-eval --trial joined_03 --pred " + csv.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--truth"), std::string::npos) << r.err;

  // A folder without benchmark.json, a malformed one, a missing take.
  fs::create_directories(dir / "empty");
  r = run("segment-eval --benchmark " + (dir / "empty").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("benchmark.json"), std::string::npos) << r.err;
  fs::create_directories(dir / "bad");
  auto doc = nlohmann::json::parse(slurp(bench / "benchmark.json"));
  doc["takes"][2]["kind"] = "wobbly";
  write("bad/benchmark.json", doc.dump());
  r = run("segment-eval --benchmark " + (dir / "bad").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/takes/2/kind"), std::string::npos) << r.err;
  doc = nlohmann::json::parse(slurp(bench / "benchmark.json"));
  doc["takes"][0].erase("fps");
  write("bad/benchmark.json", doc.dump());
  r = run("segment-eval --benchmark " + (dir / "bad").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/takes/0/fps"), std::string::npos) << r.err;
  write("bad/benchmark.json", "{\"takes\": [");
  r = run("segment-eval --benchmark " + (dir / "bad").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("benchmark.json"), std::string::npos) << r.err;
  doc = nlohmann::json::parse(slurp(bench / "benchmark.json"));
  doc["takes"][1]["file"] = "gone.bvh";
  write("bad/benchmark.json", doc.dump());
  r = run("segment-eval --benchmark " + (dir / "bad").string() + " --half test");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("gone.bvh"), std::string::npos) << r.err;
}

}  // namespace

#ifdef TRAJEX_HAS_VIS  // render and plot exist only in builds with the visualization library
namespace {

// Offscreen rendering needs an X server; ctest runs under xvfb-run (scripts/test).
bool haveDisplay() {
  const char* d = std::getenv("DISPLAY");
  return d && *d;
}

#define TRAJEX_REQUIRE_DISPLAY()                                \
  do {                                                          \
    if (!haveDisplay()) {                                       \
      if (std::getenv("CI")) FAIL() << "no X display under CI"; \
      GTEST_SKIP() << "no X display: run under xvfb-run";       \
    }                                                           \
  } while (0)

// Width and height from a PNG's IHDR chunk.
std::pair<int, int> pngSize(const fs::path& p) {
  const std::string s = slurp(p);
  if (s.size() < 24 || s.compare(1, 3, "PNG") != 0) return {0, 0};
  auto be = [&](std::size_t at) {
    return (static_cast<unsigned char>(s[at]) << 24) |
           (static_cast<unsigned char>(s[at + 1]) << 16) |
           (static_cast<unsigned char>(s[at + 2]) << 8) | static_cast<unsigned char>(s[at + 3]);
  };
  return {static_cast<int>(be(16)), static_cast<int>(be(20))};
}

TEST_F(Cli, RenderFramesImagesAndVideo) {
  TRAJEX_REQUIRE_DISPLAY();
  const std::string walk = trajex::test::projectDataDir() + "/demo/walk.bvh";
  const fs::path png = dir / "frame.png";
  Result r = run("render " + walk + " --frame 100 --size 320x200 --show trajectories,ghosts -o " +
                 png.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(pngSize(png), std::make_pair(320, 200));
  r = run("render " + walk +
          " --time 1.5 --stretch 2 --stretch-frames 100:200 --joints "
          "LeftWrist --ik --show trajectories,ghosts,labels -o " +
          png.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(pngSize(png), std::make_pair(1280, 720));
  const fs::path video = dir / "walk.ogv";
  r = run("render " + walk + " --frames 0:29 --size 320x180 -o " + video.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(video).rfind("OggS", 0), 0u);
  EXPECT_FALSE(fs::exists(video.string() + ".partial.ogv"));
  const fs::path frames = dir / "frames";
  r = run("render " + walk + " --frames 10:14 --size 160x120 -o " + frames.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(frames / "frame_00010.png"));
  EXPECT_TRUE(fs::exists(frames / "frame_00014.png"));
  EXPECT_FALSE(fs::exists(frames / "frame_00015.png"));
  // A scene file: all its characters.
  r = run("render " + trajex::test::projectDataDir() +
          "/scenes/walk_with_child.json --frame 50 "
          "--size 320x180 -o " +
          png.string());
  ASSERT_EQ(r.code, 0) << r.err;
  // Bad input: exit 2, nothing written.
  const fs::path none = dir / "none.png";
  for (const std::string bad :
       {"--frame 5000", "--frame 1 --size 12x5", "--frame 1 --show trajectory",
        "--frame 1 --joints nope", "--frames 5:2"}) {
    r = run("render " + walk + " " + bad + " -o " + none.string());
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(none)) << bad;
  }
  r = run("render " + walk + " -o " + none.string());
  EXPECT_NE(r.err.find("choose --frame N, --time T or --frames a:b"), std::string::npos) << r.err;
}

// --compare makes a render test one command line: exit 0 within the tolerance, 1 with the image
// and its difference written, 2 when there is no baseline to compare with.
TEST_F(Cli, RenderAndPlotCompareWithABaseline) {
  TRAJEX_REQUIRE_DISPLAY();
  unsetenv("TRAJEX_UPDATE_BASELINES");  // this test says when baselines are rewritten
  const std::string walk = trajex::test::projectDataDir() + "/demo/walk.bvh";
  const std::string frame40 = "render " + walk + " --frame 40 --size 320x180";
  const fs::path baseline = dir / "baseline.png", out = dir / "out.png",
                 diff = dir / "out.diff.png";
  ASSERT_EQ(run(frame40 + " -o " + baseline.string()).code, 0);

  // The same render matches, and -o is still written.
  Result r = run(frame40 + " --compare " + baseline.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("matches baseline " + baseline.string()), std::string::npos) << r.out;
  EXPECT_EQ(pngSize(out), std::make_pair(320, 180));
  EXPECT_FALSE(fs::exists(diff));
  // Without -o a match writes nothing.
  fs::remove(out);
  EXPECT_EQ(run(frame40 + " --compare " + baseline.string()).code, 0);
  EXPECT_FALSE(fs::exists(out));

  // Another frame differs: exit 1, the image and the difference written, one line naming the
  // baseline, the error, the tolerance and both files.
  const std::string frame70 = "render " + walk + " --frame 70 --size 320x180";
  r = run(frame70 + " --compare " + baseline.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(pngSize(out), std::make_pair(320, 180));
  EXPECT_EQ(pngSize(diff), std::make_pair(320, 180));
  for (const std::string& part :
       {"differs from baseline " + baseline.string(), std::string("image error "),
        std::string("above tolerance 1;"), "actual " + out.string(), "difference " + diff.string()})
    EXPECT_NE(r.err.find(part), std::string::npos) << part << " in " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // A looser tolerance accepts it, and the difference image of the failed run goes.
  r = run(frame70 + " --compare " + baseline.string() + " --tolerance 100000 -o " + out.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(diff));
  // Another size: exit 1, both sizes named.
  r = run("render " + walk + " --frame 40 --size 320x200 --compare " + baseline.string() + " -o " +
          out.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("the image is 320x200 but the baseline 320x180"), std::string::npos)
      << r.err;

  // No baseline: a user error, nothing written.
  const fs::path missing = dir / "missing.png";
  fs::remove(out);
  r = run(frame40 + " --compare " + missing.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no such baseline"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(missing));
  // Unless TRAJEX_UPDATE_BASELINES=1: then it is written, and so is a baseline that differs.
  setenv("TRAJEX_UPDATE_BASELINES", "1", 1);
  r = run(frame40 + " --compare " + missing.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("updated baseline " + missing.string()), std::string::npos) << r.out;
  r = run(frame70 + " --compare " + missing.string());
  EXPECT_EQ(r.code, 0) << r.err;
  unsetenv("TRAJEX_UPDATE_BASELINES");
  EXPECT_EQ(run(frame70 + " --compare " + missing.string()).code, 0);
  EXPECT_EQ(run(frame40 + " --compare " + missing.string() + " -o " + out.string()).code, 1);

  // Bad uses: exit 2.
  const fs::path notPng = write("not.png", "not a PNG");
  r = run(frame40 + " --compare " + notPng.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not a PNG"), std::string::npos) << r.err;
  r = run("render " + walk + " --frames 0:9 --size 320x180 --compare " + baseline.string() +
          " -o " + (dir / "v.ogv").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--compare"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "v.ogv"));
  EXPECT_EQ(run(frame40 + " --compare " + baseline.string() + " -o " + baseline.string()).code, 2);
  EXPECT_EQ(run(frame40 + " --tolerance 2 -o " + out.string()).code, 2);
  EXPECT_EQ(run(frame40).code, 2);  // neither -o nor --compare

  // plot compares the same way.
  const std::string plot = "plot " + walk + " --size 320x180 --kind ";
  const fs::path plotBaseline = dir / "response.png";
  ASSERT_EQ(run(plot + "response -o " + plotBaseline.string()).code, 0);
  EXPECT_EQ(run(plot + "response --compare " + plotBaseline.string()).code, 0);
  r = run(plot + "trajectory --compare " + plotBaseline.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(fs::exists(diff));
}

// What the dynamic loader loads for the commands that do not draw (LD_DEBUG=libs lists each
// library as it initialises it): no VTK, Qt or MPI, which cost every command some 50 ms.
TEST_F(Cli, CommandsThatDoNotDrawLoadNoVtkQtOrMpi) {
  const std::string walk = trajex::test::projectDataDir() + "/demo/walk.bvh";
  for (const std::string& args : {std::string("--version"), "info " + walk,
                                  "positions " + walk + " -o " + (dir / "p.npy").string()}) {
    SCOPED_TRACE(args);
    const Result r =
        trajex::test::runShell("LD_DEBUG=libs " + std::string(TRAJEX_CLI) + " " + args, dir);
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_NE(r.err.find("calling init: "), std::string::npos) << "LD_DEBUG listed nothing";
    ASSERT_NE(r.err.find("libstdc++"), std::string::npos) << r.err;
    for (const char* unwanted : {"libvtk", "libQt", "libmpi", "libopen-rte", "libX11", "libGL"})
      EXPECT_EQ(r.err.find(unwanted), std::string::npos) << unwanted << " loaded:\n" << r.err;
  }
}

#ifdef TRAJEX_HAS_VIS
// Render and plot run in trajex-full; without it trajex says where it looked.
TEST_F(Cli, RenderAndPlotRunInTheFullProgram) {
  Result r = run("plot --help");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("--kind"), std::string::npos) << r.out;
  r = run("--help");
  EXPECT_NE(r.out.find("render"), std::string::npos) << r.out;
  const std::string walk = trajex::test::projectDataDir() + "/demo/walk.bvh";
  r = trajex::test::runShell("TRAJEX_FULL_PROGRAM=" + (dir / "missing").string() + " " +
                                 TRAJEX_CLI + " render " + walk + " --frame 1 -o " +
                                 (dir / "f.png").string(),
                             dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("render runs in trajex-full"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find((dir / "missing").string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "f.png"));
}
#endif

TEST_F(Cli, RenderWithoutADisplaySaysHowToRunIt) {
  const std::string walk = trajex::test::projectDataDir() + "/demo/walk.bvh";
  const fs::path png = dir / "frame.png";
  const std::string cmd = "env -u DISPLAY " + std::string(TRAJEX_CLI) + " render " + walk +
                          " --frame 1 -o " + png.string() + " 2>" + (dir / "err.txt").string();
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(slurp(dir / "err.txt").find("xvfb-run"), std::string::npos) << slurp(dir / "err.txt");
  EXPECT_FALSE(fs::exists(png));
}

TEST_F(Cli, PlotEveryKind) {
  TRAJEX_REQUIRE_DISPLAY();
  const std::string walk = trajex::test::projectDataDir() + "/demo/walk.bvh";
  for (const std::string options :
       {"--kind trajectory --joints LeftWrist --mode cartoon", "--kind response",
        "--kind bone-length --sigma 0.08s", "--kind segments", "--kind segments --scale 2"}) {
    const fs::path png = dir / "plot.png";
    fs::remove(png);
    const Result r = run("plot " + walk + " " + options + " --size 400x300 -o " + png.string());
    EXPECT_EQ(r.code, 0) << options << ": " << r.err;
    EXPECT_EQ(pngSize(png), std::make_pair(400, 300)) << options;
  }
  const fs::path segments = write("seg.csv",
                                  "segment,start_frame,end_frame,start_s,end_s,score\n"
                                  "0,0,499,0,4.15,1\n1,500,959,4.16,7.99,1\n");
  Result r = run("plot " + walk + " --kind segments --segments " + segments.string() + " -o " +
                 (dir / "s.png").string());
  EXPECT_EQ(r.code, 0) << r.err;
  const fs::path wrong = write("wrong.csv",
                               "segment,start_frame,end_frame,start_s,end_s,score\n"
                               "0,0,99,0,1,1\n");
  r = run("plot " + walk + " --kind segments --segments " + wrong.string() + " -o " +
          (dir / "w.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cover 100 frames but the take has 960"), std::string::npos) << r.err;
  EXPECT_EQ(run("plot " + walk + " --kind nonsense -o x.png").code, 2);
}

}  // namespace
#endif  // TRAJEX_HAS_VIS

// Every command fed the mistakes a user makes: each is a clear error on stderr naming the
// option, field or file, exit code 2 (never 1, which is for trajex's own failures) and no output
// left behind.
TEST_F(Cli, EveryUserMistakeExitsTwo) {
  const std::string walk = trajex::test::projectDataDir() + "/demo/walk.bvh";
  const std::string o = (dir / "out").string();
  const fs::path scene = write("bad_scene.json", R"({"characters": [{"file": "walk.bvh",
      "exaggerate": {"mode": "blur"}}]})");
  const fs::path labels = write("labels.csv",
                                "trial,segment,label,start_frame,end_frame\n"
                                "walk,1,walking,1,960\n");
  const fs::path segments = write("segments.csv", "segment,start_frame,end_frame\n0,0,959\n");
  struct Case {
    std::string args;
    std::string names;  // what the message must name
  };
  std::vector<Case> cases = {
      {"info " + o + ".bvh", "no such file"},
      {"info", "FILE"},
      {"info " + walk + " --skeleton x.asf", "--skeleton"},
      {"positions " + walk + " -o " + o + ".npz", "--output"},
      {"positions " + walk + " --units furlongs -o " + o + ".csv", "--units"},
      {"convert " + walk + " -o " + o + ".fbx", "--output"},
      {"convert " + walk + " -o " + walk, "refusing to overwrite an input file"},
      {"filter " + walk + " --mode blur --sigma 0.1s -o " + o + ".csv", "--mode"},
      {"filter " + walk + " --mode seed --sigma 0.1 -o " + o + ".csv", "--sigma"},
      {"filter " + walk + " --mode seed --sigma 0f -o " + o + ".csv", "--sigma"},
      {"filter " + walk + " --mode seed --sigma 1e300s -o " + o + ".csv", "--sigma"},
      {"filter " + walk + " --mode seed --sigma 1f --amount 1 -o " + o + ".csv", "--amount"},
      {"filter " + walk + " --mode cartoon --sigma 1f --boundary wrap -o " + o + ".csv",
       "--boundary"},
      {"filter " + walk + " --mode cartoon --sigma 1f -o " + o + ".csv --response " + o + ".csv",
       "--response"},
      {"stretch " + walk + " --stretch 2 --joints nose -o " + o + ".csv", "--joints"},
      {"stretch " + walk + " --stretch 2 --frames 10:5 -o " + o + ".csv", "--frames"},
      {"stretch " + walk + " --stretch 2 --frames 0:99999 -o " + o + ".csv", "--frames"},
      {"stretch " + walk + " --stretch 2 --frames a:b -o " + o + ".csv", "--frames"},
      {"stretch " + walk + " --target LeftWrist=1,2 -o " + o + ".csv", "--target"},
      {"stretch " + walk + " --target nose=1,2,3 -o " + o + ".csv", "--target"},
      {"stretch " + walk + " --stretch 2 --sigma-range 0.4f -o " + o + ".csv", "--sigma-range"},
      {"stretch " + walk + " --stretch 2 --sigma-range 0.4f,1s -o " + o + ".csv", "--sigma-range"},
      {"stretch " + walk + " --stretch 2 -o " + o + ".csv --report " + o + ".txt", "--report"},
      {"stretch " + walk + " -o " + o + ".csv", "--stretch"},
      {"exaggerate " + walk + " -o " + o + ".bvh", "choose one"},
      {"exaggerate " + walk + " --mode seed --amount 0.01 -o " + o + ".bvh", "--amount"},
      {"exaggerate " + walk + " --amount 0.01 -o " + o + ".csv", "--output"},
      {"exaggerate " + walk + " --amount 0.01 -o " + o + ".bvh --report " + o + ".bvh", "--report"},
      {"exaggerate " + walk + " --amount 0.01 --stretch 2 -o " + o + ".bvh", "choose one"},
      {"retarget " + walk + " --to child -o " + o + ".bvh", "--age or --height"},
      {"retarget " + walk + " --to child --age 1 -o " + o + ".bvh", "--age"},
      {"retarget " + walk + " --to child --height 3 -o " + o + ".bvh", "--height"},
      {"retarget " + walk + " --to other.txt -o " + o + ".bvh", "--to"},
      {"retarget " + walk + " --to child --age 6 --method magic -o " + o + ".bvh", "--method"},
      {"compose " + o + ".json -o " + o, "cannot open the file"},
      {"compose " + scene.string() + " -o " + o, "/characters/0/exaggerate/mode"},
      {"segment " + walk + " --method magic -o " + o + ".csv", "--method"},
      {"segment " + walk + " --min-length 3 -o " + o + ".csv", "--min-length"},
      {"segment " + walk + " --min-length -1s -o " + o + ".csv", "--min-length"},
      {"segment " + walk + " --sigma 2 -o " + o + ".csv", "--sigma"},
      {"segment " + walk + " -o " + o + ".csv --cue " + o + ".csv", "--cue"},
      {"segment " + walk + " -o " + o + ".json", "--output"},
      {"segment-eval --truth " + o + ".csv --trial walk --pred " + segments.string(), "out.csv"},
      {"segment-eval --truth " + labels.string() + " --trial walk --pred " + segments.string() +
           " --tolerance 1",
       "--tolerance"},
      {"segment-eval --truth " + labels.string() + " --trial nobody --pred " + segments.string(),
       "nobody"},
      {"batch --op magic --input " + dir.string() + " -o " + o, "--op"},
      {"batch --op positions --input " + o + "_missing -o " + o, "expected a folder"},
      {"batch --op exaggerate --sigma 0f --input " + dir.string() + " -o " + o, "--sigma"},
      {"batch --op retarget --age 200 --input " + dir.string() + " -o " + o, "--age"},
      {"batch --op exaggerate --amount inf --input " + dir.string() + " -o " + o, "--amount"},
  };
#ifdef TRAJEX_HAS_VIS
  for (const Case& c : std::vector<Case>{
           {"render " + walk + " --frame 99999 -o " + o + ".png", "--frame"},
           {"render " + walk + " --frame 1 --size 0x0 -o " + o + ".png", "--size"},
           {"render " + walk + " --frame 1 -o " + o + ".jpg", "--output"},
           {"render " + walk + " --frame 1 --show magic -o " + o + ".png", "--show"},
           {"render " + walk + " --frame 1 --mode seed --stretch 2 --stretch-frames 0:10 -o " + o +
                ".png",
            "--stretch"},
           {"plot " + walk + " --kind magic -o " + o + ".png", "--kind"},
           {"plot " + walk + " --kind trajectory --joints nose -o " + o + ".png", "--joints"},
           {"plot " + walk + " --kind response -o " + o + ".jpg", "--output"},
       })
    cases.push_back(c);
#endif
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << c.args << "\n" << r.err;
    for (const char* ext :
         {".bvh", ".csv", ".npy", ".glb", ".gltf", ".fbx", ".png", ".jpg", ".txt", ".json"})
      EXPECT_FALSE(fs::exists(o + ext)) << c.args << " left " << o << ext;
  }
}

// Every number of two texts, which must have the same words, as far apart as `tolerance` allows
// (relative to the number's size, at least 1).
void expectSameNumbers(const std::string& a, const std::string& b, double tolerance) {
  std::istringstream sa(a), sb(b);
  std::string ta, tb;
  int differences = 0;
  while (sa >> ta) {
    ASSERT_TRUE(static_cast<bool>(sb >> tb)) << "second text is shorter";
    char* end = nullptr;
    const double va = std::strtod(ta.c_str(), &end);
    if (*end != '\0' || ta.empty()) {
      ASSERT_EQ(ta, tb);
      continue;
    }
    const double vb = std::strtod(tb.c_str(), nullptr);
    differences += std::abs(va - vb) > tolerance * std::max(1.0, std::abs(va));
  }
  EXPECT_FALSE(static_cast<bool>(sb >> tb)) << "second text is longer";
  EXPECT_EQ(differences, 0);
}

// One pipeline: the same exaggeration asked of `exaggerate`, a batch and a scene writes the same
// motion: byte for byte from the first two; the scene places its character (here with no offset
// or turn), which rounds the last digit of some channels.
TEST_F(Cli, ExaggerateComposeAndBatchRunTheSameOperation) {
  const std::string walk = trajex::test::projectDataDir() + "/demo/walk.bvh";
  fs::create_directories(dir / "in");
  fs::copy_file(walk, dir / "in" / "walk.bvh");
  Result r = run("exaggerate " + walk + " --amount 0.02 --sigma 0.1s --keep-feet --threads 1 -o " +
                 (dir / "cli.bvh").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path scene = write("scene.json", R"({"characters": [{"name": "walk", "file": ")" +
                                                 walk + R"(", "exaggerate": {"amount": 0.02,
      "sigma": "0.1s", "keep_feet": true}}]})");
  r = run("compose " + scene.string() + " -o " + (dir / "scene").string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("batch --op exaggerate --amount 0.02 --sigma 0.1s --input " + (dir / "in").string() +
          " -o " + (dir / "batch").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string cli = slurp(dir / "cli.bvh");
  ASSERT_FALSE(cli.empty());
  EXPECT_EQ(slurp(dir / "batch" / "walk.bvh"), cli);
  expectSameNumbers(slurp(dir / "scene" / "walk.bvh"), cli, 1e-12);
}

// Only regular files are replaced: a character device is written through, anything else
// non-regular refused (exit 2) and left as it was.
TEST_F(Cli, OutputsReplaceOnlyRegularFiles) {
  const std::string walk = trajex::test::projectDataDir() + "/demo/walk.bvh";
  Result r = run("convert " + walk + " -o /dev/null");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  r = run("positions " + walk + " -o /dev/null");
  EXPECT_EQ(r.code, 0) << r.err;
  const fs::path fifo = dir / "out.bvh";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  r = run("convert " + walk + " -o " + fifo.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is a FIFO; trajex replaces only regular files"), std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::is_fifo(fifo));
  const fs::path target = write("target.csv", "keep");
  const fs::path link = dir / "link.csv";
  fs::create_symlink(target, link);
  r = run("positions " + walk + " -o " + link.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(slurp(target), "keep");
  // Nothing else in the folder: no temporary file left by the refused writes.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir))
    entries += e.path().filename().string().find(".trajex-") != std::string::npos;
  EXPECT_EQ(entries, 0);
}

// Scene character names become one file name each inside the output folder: never a path out
// of it, never the scene itself, never two characters in one file.
TEST_F(Cli, ComposeNamesStayInsideTheOutputFolder) {
  const std::string walk = trajex::test::projectDataDir() + "/demo/walk.bvh";
  auto scene = [&](const std::string& a, const std::string& b) {
    return write("scene.json", R"({"characters": [{"name": ")" + a + R"(", "file": ")" + walk +
                                   R"("}, {"name": ")" + b + R"(", "file": ")" + walk + R"("}]})");
  };
  const fs::path out = dir / "out";
  Result r =
      run("compose " + scene("../../escape", "/tmp/absolute").string() + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "_.._.._escape.bvh"));
  EXPECT_TRUE(fs::exists(out / "_tmp_absolute.bvh"));
  EXPECT_FALSE(fs::exists(dir / "escape.bvh"));
  // A NUL in the name is not where the file name ends.
  r = run("compose " + scene("scene.json\\u0000", "b").string() + " -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "scene.json_.bvh"));
  EXPECT_NE(slurp(dir / "scene.json").find("characters"), std::string::npos);
  r = run("compose " + scene("a/b", "a_b").string() + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/characters/1/name"), std::string::npos) << r.err;
}

// CSV fields are quoted as RFC 4180 says, and names a spreadsheet would run are defused.
TEST_F(Cli, CsvFieldsAreQuoted) {
  std::string bvh = smallBvh();
  bvh.replace(bvh.find("JOINT Spine"), 11, "JOINT a,b\"c");
  bvh.replace(bvh.find("ROOT Hips"), 9, "ROOT =1+1");
  const fs::path take = write("names.bvh", bvh);
  Result r = run("positions " + take.string() + " -o " + (dir / "p.csv").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(dir / "p.csv");
  EXPECT_NE(csv.find(",\"a,b\"\"c\","), std::string::npos) << csv;
  EXPECT_NE(csv.find(",\"'=1+1\","), std::string::npos) << csv;
}

// Inputs are read only from regular files of a bounded size: a FIFO does not hang, /dev/zero does
// not fill the memory.
TEST_F(Cli, InputsAreRegularFiles) {
  const fs::path fifo = dir / "take.bvh";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  Result r = run("info " + fifo.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is a FIFO"), std::string::npos) << r.err;
  const std::string walk = trajex::test::projectDataDir() + "/demo/walk.bvh";
  for (const std::string& args : std::vector<std::string>{
           "compose /dev/zero -o " + (dir / "o").string(),
           "stretch " + walk + " --targets-json /dev/zero -o " + (dir / "o.csv").string(),
           "batch --manifest /dev/zero --op positions -o " + (dir / "o").string(),
           "segment-eval --truth /dev/zero --trial x --pred /dev/zero"}) {
    r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("is a character device"), std::string::npos) << args << "\n" << r.err;
  }
}
