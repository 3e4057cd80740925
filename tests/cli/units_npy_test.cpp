// --units on every command that writes BVH (and positions, batch), and positions as a NumPy
// array: the files trajex writes read back in the units they were written in, every length
// scaled and nothing else, and every report says which unit its outputs are in.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "process.h"
#include "test_data.h"

namespace fs = std::filesystem;

namespace {

using Result = trajex::test::ProcessResult;
using trajex::test::slurp;

// A .npy as trajex writes it (checked byte for byte in npy_test.cpp): its shape and values.
struct Array {
  std::vector<long long> shape;
  std::vector<double> values;
  double at(long long f, long long j, int c) const {
    return values[static_cast<std::size_t>((f * shape[1] + j) * 3 + c)];
  }
};

Array readNpy(const fs::path& p) {
  const std::string bytes = slurp(p);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const std::size_t length = static_cast<unsigned char>(bytes.at(8)) |
                             static_cast<std::size_t>(static_cast<unsigned char>(bytes.at(9))) << 8;
  const std::string header = bytes.substr(10, length);
  EXPECT_NE(header.find("'descr': '<f8', 'fortran_order': False"), std::string::npos) << header;
  Array a;
  std::istringstream shape(header.substr(header.find("'shape': (") + 10));
  for (long long n; shape >> n;) {
    a.shape.push_back(n);
    if (shape.peek() == ',') shape.ignore();
  }
  a.values.resize((bytes.size() - 10 - length) / 8);
  std::memcpy(a.values.data(), bytes.data() + 10 + length, a.values.size() * 8);
  EXPECT_EQ(a.shape.size(), 3u);
  return a;
}

double maxAbs(const Array& a) {
  double m = 0;
  for (double v : a.values) m = std::max(m, std::abs(v));
  return m;
}

// max |a − scale·b| over the largest |a|.
double relativeDifference(const Array& a, const Array& b, double scale) {
  EXPECT_EQ(a.shape, b.shape);
  double worst = 0;
  for (std::size_t i = 0; i < std::min(a.values.size(), b.values.size()); ++i)
    worst = std::max(worst, std::abs(a.values[i] - scale * b.values[i]));
  return worst / maxAbs(a);
}

// Height of a skeleton's rest pose (joints and end sites, y up) from `trajex info --json`.
double restHeight(const nlohmann::json& info) {
  std::map<std::string, std::array<double, 3>> at;
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& joint : info["hierarchy"]) {
    std::array<double, 3> p{};
    if (!joint["parent"].is_null()) p = at.at(joint["parent"].get<std::string>());
    for (int k = 0; k < 3; ++k) p[k] += joint["offset"][k].get<double>();
    at[joint["name"].get<std::string>()] = p;
    lo = std::min(lo, p[1]);
    hi = std::max(hi, p[1]);
    if (joint.contains("end_site")) {
      lo = std::min(lo, p[1] + joint["end_site"][1].get<double>());
      hi = std::max(hi, p[1] + joint["end_site"][1].get<double>());
    }
  }
  return hi - lo;
}

class Units : public ::testing::Test {
 protected:
  void SetUp() override { dir = trajex::test::freshTestFolder("units"); }
  void TearDown() override { fs::remove_all(dir); }

  Result run(const std::string& args) {
    return trajex::test::runShell(std::string(TRAJEX_CLI) + " " + args, dir);
  }
  nlohmann::json info(const fs::path& take) {
    const Result r = run("info --json " + take.string());
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  }
  double metresPerUnit(const fs::path& take) {
    return info(take)["units"]["metres_per_unit"].get<double>();
  }
  Array positions(const fs::path& take, const std::string& options = "") {
    const fs::path npy = dir / (take.stem().string() + "_positions.npy");
    const Result r = run("positions " + take.string() + " " + options + " -o " + npy.string());
    EXPECT_EQ(r.code, 0) << r.err;
    return readNpy(npy);
  }

  fs::path dir;
  const std::string demo = trajex::test::projectDataDir() + "/demo/walk.bvh";
};

TEST_F(Units, CmuTakeInMetresAndCentimetresReadsBackInThoseUnits) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const fs::path amc = data + "/asf-amc/02/02_01.amc";
  const double file = metresPerUnit(amc);  // CMU: inches / 0.45
  EXPECT_NEAR(file, 0.0254 / 0.45, 1e-15);
  const Array original = positions(amc);
  for (const auto& [units, metres] : {std::pair{"m", 1.0}, std::pair{"cm", 0.01}}) {
    const fs::path bvh = dir / (std::string("02_01_") + units + ".bvh");
    const Result r = run("convert " + amc.string() + " --units " + units + " -o " + bvh.string());
    ASSERT_EQ(r.code, 0) << r.err;
    // trajex reads the unit back from the skeleton's size.
    EXPECT_DOUBLE_EQ(metresPerUnit(bvh), metres) << units;
    // Every joint on every frame is where it was, in the new unit.
    const Array scaled = positions(bvh);
    ASSERT_EQ(scaled.shape, (std::vector<long long>{343, 31, 3}));
    EXPECT_LT(relativeDifference(scaled, original, file / metres), 1e-9) << units;
    // And positions --units m of the BVH is the AMC's in metres.
    EXPECT_LT(relativeDifference(positions(bvh, "--units m"), positions(amc, "--units m"), 1.0),
              1e-9)
        << units;
    // CMU subject 02 stands 1.54 m from the heels to the head's end in the rest pose.
    EXPECT_GT(restHeight(info(bvh)) * metres, 1.5) << units;
    EXPECT_LT(restHeight(info(bvh)) * metres, 1.9) << units;
  }
  // --units file is today's BVH, byte for byte.
  const fs::path plain = dir / "plain.bvh", asFile = dir / "file.bvh";
  ASSERT_EQ(run("convert " + amc.string() + " -o " + plain.string()).code, 0);
  ASSERT_EQ(run("convert " + amc.string() + " --units file -o " + asFile.string()).code, 0);
  EXPECT_EQ(slurp(plain), slurp(asFile));
}

TEST_F(Units, SixChannelJointsScaleTheirTranslationsToo) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  // Bandai Namco: every joint has position channels (centimetres).
  const fs::path take = data + "/bvh/bandai-namco/dataset-1_walk_normal_001.bvh";
  const double file = metresPerUnit(take);
  const fs::path metres = dir / "bn_m.bvh";
  ASSERT_EQ(run("convert " + take.string() + " --units m -o " + metres.string()).code, 0);
  EXPECT_DOUBLE_EQ(metresPerUnit(metres), 1.0);
  EXPECT_LT(relativeDifference(positions(metres), positions(take), file), 1e-9);
}

TEST_F(Units, ExaggerateRetargetSegmentAndComposeWriteInTheChosenUnit) {
  const double file = metresPerUnit(demo);
  // exaggerate: the BVH in cm, the report's own lengths in the take's unit, its output's in cm.
  const fs::path ex = dir / "ex.bvh", exReport = dir / "ex.json";
  Result r = run("exaggerate " + demo + " --amount 0.002 --sigma 0.1s --units cm -o " +
                 ex.string() + " --report " + exReport.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_DOUBLE_EQ(metresPerUnit(ex), 0.01);
  nlohmann::json j = nlohmann::json::parse(slurp(exReport));
  EXPECT_DOUBLE_EQ(j["metres_per_unit"].get<double>(), file);
  EXPECT_EQ(j["output"]["units"], "cm");
  EXPECT_DOUBLE_EQ(j["output"]["metres_per_unit"].get<double>(), 0.01);
  EXPECT_EQ(j["output"]["file"], ex.string());
  const fs::path exFile = dir / "ex_file.bvh";
  ASSERT_EQ(run("exaggerate " + demo + " --amount 0.002 --sigma 0.1s -o " + exFile.string()).code,
            0);
  EXPECT_LT(relativeDifference(positions(ex), positions(exFile), file / 0.01), 1e-9);

  // retarget: children down to the youngest trajex makes (2 years, 0.865 m) read back in the
  // unit they were written in, metres or centimetres, and are where the file-unit child is.
  for (const char* age : {"2", "6"}) {
    const fs::path inFile = dir / "child_file.bvh";
    ASSERT_EQ(run("retarget " + demo + " --to child --age " + age + " -o " + inFile.string()).code,
              0);
    const Array original = positions(inFile);
    for (const auto& [units, metres] : {std::pair{"m", 1.0}, std::pair{"cm", 0.01}}) {
      SCOPED_TRACE(std::string("age ") + age + " in " + units);
      const fs::path child = dir / "child.bvh", childReport = dir / "child.json";
      r = run("retarget " + demo + " --to child --age " + age + " --units " + units + " -o " +
              child.string() + " --report " + childReport.string());
      ASSERT_EQ(r.code, 0) << r.err;
      EXPECT_DOUBLE_EQ(metresPerUnit(child), metres);
      j = nlohmann::json::parse(slurp(childReport));
      EXPECT_DOUBLE_EQ(j["metres_per_unit"].get<double>(), file);
      EXPECT_EQ(j["output"]["units"], units);
      EXPECT_DOUBLE_EQ(j["output"]["metres_per_unit"].get<double>(), metres);
      EXPECT_LT(relativeDifference(positions(child), original, file / metres), 1e-9);
      // The rest pose, heels to the head's end, is within 15 % of the child's stature.
      EXPECT_NEAR(restHeight(info(child)) * metres, j["child_stature_m"].get<double>(),
                  0.15 * j["child_stature_m"].get<double>());
    }
  }

  // segment: clips in metres, and the JSON says so.
  const fs::path clips = dir / "clips", segments = dir / "seg.json";
  r = run("segment " + demo + " -o " + (dir / "seg.csv").string() + " --json " + segments.string() +
          " --export-clips " + clips.string() + " --units m");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(slurp(segments));
  EXPECT_DOUBLE_EQ(j["metres_per_unit"].get<double>(), file);
  EXPECT_EQ(j["clips"]["units"], "m");
  EXPECT_DOUBLE_EQ(j["clips"]["metres_per_unit"].get<double>(), 1.0);
  int clipCount = 0;
  for (const auto& e : fs::directory_iterator(clips)) {
    EXPECT_DOUBLE_EQ(metresPerUnit(e.path()), 1.0) << e.path();
    ++clipCount;
  }
  EXPECT_EQ(clipCount, static_cast<int>(j["segments"].size()));
  // --units names the clips' unit: without clips it is a mistake.
  r = run("segment " + demo + " -o " + (dir / "seg2.csv").string() + " --units m");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--units"), std::string::npos) << r.err;

  // compose: every character's BVH and positions.csv in metres.
  const fs::path out = dir / "scene", report = dir / "scene.json";
  r = run("compose " + trajex::test::projectDataDir() + "/scenes/walk_with_child.json -o " +
          out.string() + " --units m --report " + report.string());
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(slurp(report));
  EXPECT_EQ(j["units"], "m");
  ASSERT_FALSE(j["characters"].empty());
  for (const auto& c : j["characters"]) {
    EXPECT_DOUBLE_EQ(c["output"]["metres_per_unit"].get<double>(), 1.0);
    EXPECT_GT(c["metres_per_unit"].get<double>(), 0);
    EXPECT_DOUBLE_EQ(metresPerUnit(c["bvh"].get<std::string>()), 1.0) << c["bvh"];
  }
  // The adult's hips in positions.csv are its BVH's, in metres.
  std::istringstream rows(slurp(out / "positions.csv"));
  std::string header, first;
  std::getline(rows, header);
  std::getline(rows, first);
  EXPECT_EQ(header, "character,frame,time,joint,x,y,z");
  const double y = std::stod(first.substr(first.rfind(',', first.rfind(',') - 1) + 1));
  EXPECT_GT(y, 0.5) << first;  // hips about 0.9 m above the floor, not 16 units
  EXPECT_LT(y, 1.3) << first;

  // A unit that is not in the table is refused with the choices.
  r = run("convert " + demo + " --units in -o " + (dir / "x.bvh").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--units"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.bvh"));
}

TEST_F(Units, BatchWritesInTheChosenUnitAndRecordsIt) {
  const fs::path in = dir / "in", out = dir / "out", outFile = dir / "out_file";
  fs::create_directories(in);
  fs::copy_file(demo, in / "walk.bvh");
  Result r = run("batch --input " + in.string() + " --op positions --units m -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("batch --input " + in.string() + " --op positions -o " + outFile.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const double file = metresPerUnit(demo);
  // The rows' coordinates are the file-unit rows' times metres per unit (10 digits each).
  std::istringstream m(slurp(out / "walk.csv")), f(slurp(outFile / "walk.csv"));
  std::string a, b;
  int rows = 0;
  while (std::getline(m, a) && std::getline(f, b)) {
    if (rows++ == 0) continue;
    const double am = std::stod(a.substr(a.rfind(',') + 1)),
                 bf = std::stod(b.substr(b.rfind(',') + 1));
    EXPECT_NEAR(am, bf * file, 1e-9 * std::max(1.0, std::abs(am))) << a << " / " << b;
  }
  EXPECT_GT(rows, 1000);
  const nlohmann::json record = nlohmann::json::parse(slurp(out / "walk.trajex.json"));
  EXPECT_DOUBLE_EQ(record["result"]["figures"]["metres_per_unit"].get<double>(), 1.0);
  EXPECT_NE(record["options"].get<std::string>().find("units=m"), std::string::npos);
  const nlohmann::json plain = nlohmann::json::parse(slurp(outFile / "walk.trajex.json"));
  EXPECT_DOUBLE_EQ(plain["result"]["figures"]["metres_per_unit"].get<double>(), file);
  // Records written without --units keep their options line (so --resume reuses them).
  EXPECT_EQ(plain["options"].get<std::string>().find("units"), std::string::npos);
  const nlohmann::json summary = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(summary["units"], "m");
  // An operation that writes no lengths refuses --units before any take runs.
  r = run("batch --input " + in.string() + " --op segment --units cm -o " + (dir / "s").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--units"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "s" / "summary.csv"));
}

TEST_F(Units, PositionsAsNumpyArrayWithItsJointNames) {
  const fs::path npy = dir / "walk.npy", csv = dir / "walk.csv";
  Result r = run("positions " + demo + " -o " + npy.string());
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(run("positions " + demo + " -o " + csv.string()).code, 0);
  const nlohmann::json take = info(demo);
  const Array a = readNpy(npy);
  ASSERT_EQ(a.shape, (std::vector<long long>{take["frames"].get<long long>(),
                                             take["joints"].get<long long>(), 3}));
  // The joint names, one per line, in the array's order.
  std::string names;
  for (const auto& n : take["joint_names"]) names += n.get<std::string>() + "\n";
  EXPECT_EQ(slurp(dir / "walk.joints.txt"), names);
  // Every CSV row is the array's value rounded to the CSV's 10 significant digits.
  std::istringstream rows(slurp(csv));
  std::string line;
  std::getline(rows, line);
  long long count = 0;
  while (std::getline(rows, line)) {
    std::vector<std::string> fields;
    std::istringstream row(line);
    for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
    ASSERT_EQ(fields.size(), 6u);
    const long long frame = std::stoll(fields[0]);
    const long long joint = count % a.shape[1];
    for (int c = 0; c < 3; ++c) {
      char rounded[32];
      std::snprintf(rounded, sizeof rounded, "%.10g", a.at(frame, joint, c));
      EXPECT_EQ(std::stod(rounded), std::stod(fields[3 + c])) << line;
    }
    ++count;
  }
  EXPECT_EQ(count, a.shape[0] * a.shape[1]);
  // --units applies: metres are the file units times metres per unit, to rounding.
  EXPECT_LT(relativeDifference(positions(demo, "--units m"), a, metresPerUnit(demo)), 1e-15);

  // Both files are outputs: neither may be an input or a folder, and nothing is written then.
  fs::create_directories(dir / "taken.joints.txt");
  r = run("positions " + demo + " -o " + (dir / "taken.npy").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("taken.joints.txt"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "taken.npy"));
  const fs::path copy = dir / "names.bvh";
  fs::copy_file(demo, copy);
  fs::copy_file(demo, dir / "names.joints.txt");
  r = run("positions " + (dir / "names.joints.txt").string() + " -o " +
          (dir / "names.npy").string());
  EXPECT_EQ(r.code, 2) << "the joint names would overwrite the input";
  EXPECT_FALSE(fs::exists(dir / "names.npy"));
  // stretch and filter write arrays too; other extensions are refused before any work.
  r = run("filter " + demo + " --mode cartoon --sigma 0.1s -o " + (dir / "f.npy").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(readNpy(dir / "f.npy").shape, a.shape);
  EXPECT_TRUE(fs::exists(dir / "f.joints.txt"));
  r = run("positions " + demo + " -o " + (dir / "walk.npz").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(".csv or .npy"), std::string::npos) << r.err;
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".trajex-"), std::string::npos)
        << "temporary file left: " << e.path();
}

}  // namespace
