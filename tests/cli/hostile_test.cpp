// trajex run as a hostile user would: every file in tests/data/hostile and every generated case
// of the hardening list (special files as inputs and outputs, planted links, interrupted writes,
// huge and deep inputs, values at the edge of double, names that are not UTF-8 or that a
// spreadsheet would run). Each case checks the exit code (2 for a user mistake, 0 for input that
// is fine), that the message names the file:line, option or JSON field, that no input was
// changed and nothing but the expected outputs was left behind, that no output holds NaN or
// infinity, and that every JSON output is valid UTF-8. tests/data/hostile/README.md maps every
// item of the list to the test that covers it.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "test_data.h"

namespace fs = std::filesystem;

namespace {

// A correct trajex answers every case here in well under a second; the bound stops a case that
// hangs or computes for minutes from holding up the suite.
// Address space of one run: the default memory budget (4 GiB) and room for the program itself.
// Above it a run that ignores the budget fails at once instead of taking the machine's memory.
// Under AddressSanitizer (the sanitize build, where trajex is instrumented too) the shadow
// memory alone reserves terabytes of address space, so there is no cap, and runs are slower.
#if defined(__SANITIZE_ADDRESS__)
#define TRAJEX_HOSTILE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TRAJEX_HOSTILE_ASAN 1
#endif
#endif
#ifdef TRAJEX_HOSTILE_ASAN
constexpr int kCaseTimeoutSeconds = 30;
constexpr long kAddressSpaceKiB = 0;
#else
constexpr int kCaseTimeoutSeconds = 5;
constexpr long kAddressSpaceKiB = 6L << 20;
#endif

// Exit code of a case whose input trajex may either take (exit 0, the bad bytes escaped in valid
// UTF-8) or refuse (exit 2, naming the file).
constexpr int kAcceptedOrRefused = -100;

struct Result {
  int code = -1;  // the exit code, or 128 + the signal that ended trajex
  std::string out;
  std::string err;
  double seconds = 0;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The start of a file, for standard output and error: a trajex that prints gigabytes must fail
// its case, not exhaust the test's memory.
std::string head(const fs::path& p, std::size_t bytes = 1 << 20) {
  std::ifstream in(p, std::ios::binary);
  std::string s(bytes, '\0');
  in.read(s.data(), static_cast<std::streamsize>(bytes));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

void spit(const fs::path& p, const std::string& content) {
  std::ofstream(p, std::ios::binary) << content;
}

// One argument for /bin/sh, whatever bytes it holds.
std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

bool validUtf8(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto lead = static_cast<unsigned char>(s[i]);
    std::size_t more = 0;
    unsigned code = 0, smallest = 0;
    if (lead < 0x80) {
      ++i;
      continue;
    } else if ((lead & 0xE0) == 0xC0) {
      more = 1, code = lead & 0x1F, smallest = 0x80;
    } else if ((lead & 0xF0) == 0xE0) {
      more = 2, code = lead & 0x0F, smallest = 0x800;
    } else if ((lead & 0xF8) == 0xF0) {
      more = 3, code = lead & 0x07, smallest = 0x10000;
    } else {
      return false;
    }
    if (i + more >= s.size()) return false;
    for (std::size_t k = 1; k <= more; ++k) {
      const auto next = static_cast<unsigned char>(s[i + k]);
      if ((next & 0xC0) != 0x80) return false;
      code = (code << 6) | (next & 0x3F);
    }
    // Overlong forms, surrogates and code points beyond Unicode are not UTF-8 either.
    if (code < smallest || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return false;
    i += more + 1;
  }
  return true;
}

// A NaN or an infinity as any writer spells it, as a whole token.
bool holdsNonFinite(const std::string& text) {
  static const std::regex nonFinite(R"((^|[^A-Za-z0-9_])[-+]?(nan|inf|infinity)([^A-Za-z0-9_]|$))",
                                    std::regex::icase);
  return std::regex_search(text, nonFinite);
}

// The rows of a CSV file as RFC 4180 reads them.
std::vector<std::vector<std::string>> parseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"' && field.empty()) {
      quoted = true;
    } else if (c == ',') {
      rows.back().push_back(field);
      field.clear();
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      rows.back().push_back(field);
      field.clear();
      rows.emplace_back();
    } else {
      field += c;
    }
  }
  if (!field.empty() || !rows.back().empty()) rows.back().push_back(field);
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

// Every regular file under `dir`, relative path → content.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = e.path().lexically_relative(dir).string();
    if (e.is_symlink())
      files[rel] = "-> " + fs::read_symlink(e.path()).string();
    else if (e.is_regular_file())
      files[rel] = slurp(e.path());
    else if (!e.is_directory())
      files[rel] = "(special)";
  }
  return files;
}

// The files added, removed or changed from `before` to `after`, one a line; "" when none.
std::string changes(const std::map<std::string, std::string>& before,
                    const std::map<std::string, std::string>& after) {
  std::string text;
  for (const auto& [name, content] : before) {
    const auto now = after.find(name);
    if (now == after.end())
      text += "removed " + name + "\n";
    else if (now->second != content)
      text += "changed " + name + "\n";
  }
  for (const auto& [name, content] : after)
    if (!before.contains(name)) text += "added " + name + "\n";
  return text;
}

struct Case {
  std::string item;                    // the item of the hardening list, for failure messages
  std::vector<std::string> args;       // after `trajex`
  int code;                            // the expected exit code (or kAcceptedOrRefused)
  std::vector<std::string> says = {};  // fragments the message of a refusal must hold
  std::set<std::string> outputs = {};  // files under the output folder an accepted run writes
  std::string neverSays = {};          // a wrong explanation the message must not give
};

std::ostream& operator<<(std::ostream& os, const Case& c) {
  os << c.item << ": trajex";
  for (const auto& a : c.args) os << ' ' << a;
  return os;
}

class Hostile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("trajex-hostile-" +
           std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
           std::to_string(::getpid()));
    fs::remove_all(dir);
    // The corpus is copied, so that a trajex which writes over its inputs harms only the copy.
    fs::create_directories(dir);
    fs::copy(fs::path(trajex::test::testDataDir()) / "hostile", dir / "corpus",
             fs::copy_options::recursive);
    corpus = dir / "corpus";
    out = dir / "out";
    fs::create_directories(out);
    inputs = snapshot(corpus);
    walk = trajex::test::projectDataDir() + "/demo/walk.bvh";
    segments = trajex::test::testDataDir() + "/walk_three_segments.csv";
  }
  void TearDown() override { fs::remove_all(dir); }

  std::string c(const std::string& name) const { return (corpus / name).string(); }
  std::string o(const std::string& name) const { return (out / name).string(); }

  // Runs trajex under the time and memory bounds.
  Result run(const std::vector<std::string>& args) const {
    const fs::path stdoutFile = dir / "stdout.txt", stderrFile = dir / "stderr.txt";
    std::string cmd =
        kAddressSpaceKiB > 0 ? "ulimit -v " + std::to_string(kAddressSpaceKiB) + "; " : "";
    cmd += "exec timeout -s KILL " + std::to_string(kCaseTimeoutSeconds) + " " + TRAJEX_CLI;
    // (append, not operator+: GCC 12 warns falsely on a literal plus a temporary string)
    for (const auto& a : args) cmd.append(" ").append(shellQuote(a));
    cmd += " >" + shellQuote(stdoutFile.string()) + " 2>" + shellQuote(stderrFile.string());
    const auto start = std::chrono::steady_clock::now();
    const int status = std::system(cmd.c_str());
    Result r;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = head(stdoutFile);
    r.err = head(stderrFile);
    fs::remove(stdoutFile);
    fs::remove(stderrFile);
    return r;
  }

  // Every output is finite and every JSON output valid UTF-8 that parses.
  static void expectCleanOutput(const std::string& name, const std::string& content,
                                const Case& c) {
    EXPECT_FALSE(holdsNonFinite(content)) << c << "\n" << name << " holds NaN or infinity";
    if (name.ends_with(".json")) {
      EXPECT_TRUE(validUtf8(content)) << c << "\n" << name << " is not valid UTF-8";
      EXPECT_TRUE(nlohmann::json::accept(content)) << c << "\n" << name << " is not JSON";
    }
  }

  // Runs one case and checks everything the hardening list asks of it. The output folder is
  // emptied afterwards for the next case.
  void check(const Case& c) {
    const Result r = run(c.args);
    const bool accepted = c.code == 0 || (c.code == kAcceptedOrRefused && r.code == 0);
    if (c.code == kAcceptedOrRefused) {
      EXPECT_TRUE(r.code == 0 || r.code == 2) << c << "\nexit " << r.code << "\n" << r.err;
    } else {
      EXPECT_EQ(r.code, c.code) << c << "\nafter " << r.seconds << " s\n" << r.err;
    }
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << c << "\n" << r.err;
    if (!accepted) {
      for (const auto& fragment : c.says) {
        EXPECT_NE(r.err.find(fragment), std::string::npos)
            << c << "\nthe message does not name " << fragment << ":\n"
            << r.err;
      }
    }
    if (!c.neverSays.empty()) {
      EXPECT_EQ(r.err.find(c.neverSays), std::string::npos) << c << "\n" << r.err;
    }
    std::set<std::string> written;
    for (const auto& e : fs::recursive_directory_iterator(out))
      if (!e.is_directory()) written.insert(e.path().lexically_relative(out).string());
    EXPECT_EQ(written, accepted ? c.outputs : std::set<std::string>{})
        << c << "\nexit " << r.code << "\n"
        << r.err;
    // (only of outputs that should be there: a refused case that wrote is reported above, and
    // its output may be huge)
    if (accepted)
      for (const auto& name : written) expectCleanOutput(name, slurp(out / name), c);
    if (c.args.size() > 1 && c.args[1] == "--json" && r.code == 0)
      expectCleanOutput("stdout.json", r.out, c);
    EXPECT_EQ(changes(inputs, snapshot(corpus)), "") << c;
    for (const auto& e : fs::directory_iterator(out)) fs::remove_all(e.path());
  }

  fs::path dir, corpus, out;
  std::map<std::string, std::string> inputs;
  std::string walk, segments;
};

// Items 7 and 8: values at the edge of double, in every reader. A value is refused with the
// file and the line it is on.
TEST_F(Hostile, CorpusValuesOutOfRange) {
  const std::vector<Case> cases = {
      {"7: channels all 1e308",
       {"positions", c("bvh_channels_1e308.bvh"), "-o", o("p.csv")},
       2,
       {"bvh_channels_1e308.bvh:188:"}},
      {"7: channels all 1e308, filtered",
       {"filter", c("bvh_channels_1e308.bvh"), "--mode", "cartoon", "--sigma", "1f", "-o",
        o("f.csv")},
       2,
       {"bvh_channels_1e308.bvh:188:"}},
      {"8: a channel of 1e999",
       {"positions", c("bvh_channel_overflow.bvh"), "-o", o("p.csv")},
       2,
       {"bvh_channel_overflow.bvh:190:"}},
      {"8: Frame Time 4.9e-324",
       {"info", c("bvh_frame_time_denormal.bvh")},
       2,
       {"bvh_frame_time_denormal.bvh:187:"}},
      {"8: Frame Time 4.9e-324, filtered",
       {"filter", c("bvh_frame_time_denormal.bvh"), "--mode", "seed", "--sigma", "0.1s", "-o",
        o("f.csv")},
       2,
       {"bvh_frame_time_denormal.bvh:187:"}},
      {"7: OFFSET 1e308",
       {"positions", c("bvh_offset_1e308.bvh"), "-o", o("p.csv")},
       2,
       {"bvh_offset_1e308.bvh:8:"}},
      {"6: Frames beyond 64 bits",
       {"info", c("bvh_frames_overflow.bvh")},
       2,
       {"bvh_frames_overflow.bvh:17:"}},
      {"7: ASF length 1e308",
       {"positions", c("tiny.amc"), "--skeleton", c("asf_length_1e308.asf"), "-o", o("p.csv")},
       2,
       {"asf_length_1e308.asf:30:"}},
      {"8: ASF direction 1e999",
       {"positions", c("tiny.amc"), "--skeleton", c("asf_direction_overflow.asf"), "-o",
        o("p.csv")},
       2,
       {"asf_direction_overflow.asf:29:"}},
      {"7: AMC value 1e308",
       {"positions", c("amc_value_1e308.amc"), "--skeleton", c("tiny.asf"), "-o", o("p.csv")},
       2,
       {"amc_value_1e308.amc:6:"}},
      {"8: AMC value 1e999",
       {"positions", c("amc_value_overflow.amc"), "--skeleton", c("tiny.asf"), "-o", o("p.csv")},
       2,
       {"amc_value_overflow.amc:12:"}},
      {"8: scene number 1e999",
       {"compose", c("scene_number_overflow.json"), "-o", o("scene")},
       2,
       {"scene_number_overflow.json", "/characters/0/offset"}},
      {"8: scene age 1e999",
       {"compose", c("scene_age_overflow.json"), "-o", o("scene")},
       2,
       {"scene_age_overflow.json", "/characters/0/retarget/age"}},
      {"7: target 1e308 in a targets file",
       {"stretch", walk, "--targets-json", c("targets_1e308.json"), "-o", o("s.csv")},
       2,
       {"targets_1e308.json", "/targets/LeftWrist"}},
      {"8: target 1e999 in a targets file",
       {"stretch", walk, "--targets-json", c("targets_overflow.json"), "-o", o("s.csv")},
       2,
       {"targets_overflow.json"}},
      {"8: a targets file of the wrong shape",
       {"stretch", walk, "--targets-json", c("targets_not_an_object.json"), "-o", o("s.csv")},
       2,
       {"targets_not_an_object.json", "/targets"}},
      {"8: a joint map with 1e999",
       {"retarget", walk, "--to", c("walk8.bvh"), "--map", c("map_overflow.json"), "-o",
        o("r.bvh")},
       2,
       {"map_overflow.json"}},
      {"6: label frame beyond 64 bits",
       {"segment-eval", "--truth", c("labels_overflow.csv"), "--trial", "walk", "--pred", segments},
       2,
       {"labels_overflow.csv:2:"}},
      {"7: label frame nan",
       {"segment-eval", "--truth", c("labels_nan.csv"), "--trial", "walk", "--pred", segments},
       2,
       {"labels_nan.csv:2:"}},
      {"8: label that ends before it starts",
       {"segment-eval", "--truth", c("labels_reversed.csv"), "--trial", "walk", "--pred", segments},
       2,
       {"labels_reversed.csv:3:"}},
      {"8: label line missing a field",
       {"segment-eval", "--truth", c("labels_missing_field.csv"), "--trial", "walk", "--pred",
        segments},
       2,
       {"labels_missing_field.csv:2:"}},
      {"6: segment frame beyond 64 bits",
       {"segment-eval", "--truth", c("labels_walk.csv"), "--trial", "walk", "--pred",
        c("segments_overflow.csv")},
       2,
       {"segments_overflow.csv:2:"}},
      {"7: segment time nan",
       {"segment-eval", "--truth", c("labels_walk.csv"), "--trial", "walk", "--pred",
        c("segments_nan.csv")},
       2,
       {"segments_nan.csv:2:"}},
      {"8: segment score 1e999",
       {"segment-eval", "--truth", c("labels_walk.csv"), "--trial", "walk", "--pred",
        c("segments_1e999.csv")},
       2,
       {"segments_1e999.csv:2:"}},
  };
  for (const Case& k : cases) check(k);
}

// Item 8: a byte order mark is accepted in every text format, and so is the rest of the corpus
// that is fine; names that are not UTF-8 are escaped in JSON or refused, never written as they
// are.
TEST_F(Hostile, CorpusInputsThatAreFine) {
  const std::vector<Case> cases = {
      {"base take", {"positions", c("walk8.bvh"), "-o", o("p.csv")}, 0, {}, {"p.csv"}},
      {"8: BVH with a BOM", {"positions", c("bvh_bom.bvh"), "-o", o("p.csv")}, 0, {}, {"p.csv"}},
      {"8: ASF with a BOM",
       {"positions", c("tiny.amc"), "--skeleton", c("asf_bom.asf"), "-o", o("p.csv")},
       0,
       {},
       {"p.csv"}},
      {"8: AMC with a BOM",
       {"convert", c("amc_bom.amc"), "--skeleton", c("tiny.asf"), "-o", o("c.bvh")},
       0,
       {},
       {"c.bvh"}},
      {"8: non-UTF-8 joint name, info",
       {"info", "--json", c("bvh_non_utf8_name.bvh")},
       kAcceptedOrRefused,
       {"bvh_non_utf8_name.bvh:"}},
      {"8: non-UTF-8 joint name, exaggerate --report",
       {"exaggerate", c("bvh_non_utf8_name.bvh"), "--amount", "0.001", "--sigma", "1f", "-o",
        o("e.bvh"), "--report", o("e.json")},
       kAcceptedOrRefused,
       {"bvh_non_utf8_name.bvh:"},
       {"e.bvh", "e.json"}},
      {"8: non-UTF-8 ASF bone name, info",
       {"info", "--json", c("amc_non_utf8_name.amc"), "--skeleton", c("asf_non_utf8_name.asf")},
       kAcceptedOrRefused,
       {"_non_utf8_name."}},
      // JSON text is UTF-8 (RFC 8259): a scene that is not is no scene.
      {"8: non-UTF-8 character name",
       {"compose", c("scene_non_utf8_name.json"), "-o", o("s")},
       2,
       {"scene_non_utf8_name.json"}},
      {"8: non-UTF-8 joint name in a targets file",
       {"stretch", walk, "--targets-json", c("targets_non_utf8_joint.json"), "-o", o("s.csv")},
       2,
       {"targets_non_utf8_joint.json"}},
  };
  for (const Case& k : cases) check(k);
}

// Item 9: names a CSV reader would split or a spreadsheet would run, in every CSV trajex writes.
TEST_F(Hostile, CsvNamesAreQuotedAndDefused) {
  Result r = run({"filter", c("bvh_csv_names.bvh"), "--mode", "cartoon", "--sigma", "1f", "-o",
                  o("f.csv"), "--response", o("r.csv"), "--bone-lengths", o("b.csv")});
  ASSERT_EQ(r.code, 0) << r.err;
  r = run({"compose", c("scene_csv_names.json"), "-o", o("scene")});
  ASSERT_EQ(r.code, 0) << r.err;
  fs::create_directories(dir / "takes");
  fs::copy_file(c("walk8.bvh"), dir / "takes" / "=cmd.bvh");
  fs::copy_file(c("walk8.bvh"), dir / "takes" / "a,b\"c.bvh");
  r = run({"batch", "--input", (dir / "takes").string(), "--op", "positions", "-o", o("batch")});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::set<std::string> nameColumns = {"joint", "bone", "character", "take"};
  for (const std::string file :
       {"f.csv", "r.csv", "b.csv", "scene/positions.csv", "batch/summary.csv"}) {
    const auto rows = parseCsv(slurp(out / file));
    ASSERT_GT(rows.size(), 1u) << file;
    std::set<std::string> seen;
    for (std::size_t col = 0; col < rows[0].size(); ++col) {
      if (!nameColumns.contains(rows[0][col])) continue;
      for (std::size_t i = 1; i < rows.size(); ++i) {
        ASSERT_EQ(rows[i].size(), rows[0].size()) << file << " row " << i;
        const std::string& name = rows[i][col];
        seen.insert(name);
        EXPECT_TRUE(name.empty() || std::string("=+-@").find(name[0]) == std::string::npos)
            << file << " row " << i << ": " << name;
      }
    }
    // Each file names at least one of the joints, characters or takes split by a comma and
    // one a spreadsheet would run, both read back as written.
    bool quoted = false, defused = false;
    for (const auto& n : seen) {
      quoted |= n.find("a,b\"c") != std::string::npos;
      defused |= n.rfind("'=cmd", 0) == 0 || n.rfind("'+sum", 0) == 0 || n.rfind("'-neg", 0) == 0 ||
                 n.rfind("'@at", 0) == 0;
    }
    EXPECT_TRUE(quoted) << file << " has no name a,b\"c";
    EXPECT_TRUE(defused) << file << " has no defused name";
    EXPECT_FALSE(holdsNonFinite(slurp(out / file))) << file;
  }
  EXPECT_EQ(changes(inputs, snapshot(corpus)), "");
}

// Items 3 and 2: a scene's character named like an input beside it, written with -o the scene's
// folder, must not replace that input.
TEST_F(Hostile, SceneCharacterNamedLikeItsInput) {
  const Result r = run({"compose", c("scene_name_is_input.json"), "-o", corpus.string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("/characters/0/name"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("walk8.bvh"), std::string::npos) << r.err;
  EXPECT_EQ(changes(inputs, snapshot(corpus)), "");
}

// Items 7 and 8: option values out of range, NaN and infinity are refused naming the option;
// none becomes a default or a NaN output.
TEST_F(Hostile, OptionValuesOutOfRange) {
  const std::string csv = o("x.csv"), bvh = o("x.bvh");
  const std::vector<Case> cases = {
      {"7: σ below the kernel's resolution, cartoon",
       {"filter", walk, "--mode", "cartoon", "--sigma", "0.01f", "-o", csv},
       2,
       {"--sigma"}},
      {"7: σ below the kernel's resolution, seconds",
       {"filter", walk, "--mode", "cartoon", "--sigma", "0.0001s", "-o", csv},
       2,
       {"--sigma"}},
      {"7: σ below the kernel's resolution, seed --response",
       {"filter", walk, "--mode", "seed", "--sigma", "0.01f", "-o", csv, "--response", o("r.csv")},
       2,
       {"--sigma"}},
      {"6: σ longer than the take",
       {"filter", walk, "--mode", "seed", "--sigma", "1000000f", "-o", csv},
       2,
       {"--sigma"}},
      {"6: σ longer than the take, exaggerate",
       {"exaggerate", walk, "--amount", "0.01", "--sigma", "100s", "-o", bvh},
       2,
       {"--sigma"}},
      {"6: --amount 1e300",
       {"filter", walk, "--mode", "cartoon", "--sigma", "1f", "--amount", "1e300", "-o", csv},
       2,
       {"--amount"}},
      {"8: --amount nan",
       {"filter", walk, "--mode", "cartoon", "--sigma", "1f", "--amount", "nan", "-o", csv},
       2,
       {"--amount"}},
      {"8: --amount inf, exaggerate",
       {"exaggerate", walk, "--amount", "inf", "--sigma", "1f", "-o", bvh},
       2,
       {"--amount"}},
      {"8: --amount nan, exaggerate",
       {"exaggerate", walk, "--amount", "nan", "--sigma", "1f", "-o", bvh},
       2,
       {"--amount"}},
      {"7: --stretch 1e300",
       {"stretch", walk, "--stretch", "1e300", "--joints", "LeftWrist", "-o", csv},
       2,
       {"--stretch"}},
      {"7: --stretch nan",
       {"stretch", walk, "--stretch", "nan", "--joints", "LeftWrist", "-o", csv},
       2,
       {"--stretch"}},
      // K = 0 cannot be reached by rotating the path; it is the option's mistake, not a joint's.
      {"8: --stretch 0 names the option, not a joint index",
       {"stretch", walk, "--stretch", "0", "--joints", "LeftWrist", "-o", csv},
       2,
       {"--stretch", "other than 0"},
       {},
       "joint 20"},
      {"7: a target at 1e308",
       {"stretch", walk, "--target", "LeftWrist=1e308,0,0", "-o", csv},
       2,
       {"--target"}},
      {"8: a target at 1e308, exaggerate",
       {"exaggerate", walk, "--target", "RightWrist=0,1e308,0", "-o", bvh},
       2,
       {"--target"}},
      {"8: --age -1", {"retarget", walk, "--to", "child", "--age", "-1", "-o", bvh}, 2, {"--age:"}},
      {"8: --age nan",
       {"retarget", walk, "--to", "child", "--age", "nan", "-o", bvh},
       2,
       {"--age:"}},
      {"8: --height nan",
       {"retarget", walk, "--to", "child", "--height", "nan", "-o", bvh},
       2,
       {"--height:"}},
      {"8: --velocity-ratio nan",
       {"retarget", walk, "--to", "child", "--age", "6", "--method", "velocity", "--velocity-ratio",
        "nan", "-o", bvh},
       2,
       {"--velocity-ratio"}},
      {"8: --tolerance 0s",
       {"segment-eval", "--truth", c("labels_walk.csv"), "--trial", "walk", "--pred", segments,
        "--tolerance", "0s"},
       2,
       {"--tolerance"},
       {},
       "filter width"},
      {"8: --tolerance nan",
       {"segment-eval", "--truth", c("labels_walk.csv"), "--trial", "walk", "--pred", segments,
        "--tolerance", "nan"},
       2,
       {"--tolerance"},
       {},
       "filter width"},
      {"8: --tolerance abc",
       {"segment-eval", "--truth", c("labels_walk.csv"), "--trial", "walk", "--pred", segments,
        "--tolerance", "abc"},
       2,
       {"--tolerance"},
       {},
       "filter width"},
      {"4: batch --amount nan, once before any take",
       {"batch", "--op", "exaggerate", "--amount", "nan", "--input",
        (corpus / "with space").string(), "-o", o("b")},
       2,
       {"--amount"}},
      {"4: batch --age nan",
       {"batch", "--op", "retarget", "--age", "nan", "--input", (corpus / "with space").string(),
        "-o", o("b")},
       2,
       {"--age:"}},
      // Without rendering built in, --op render itself is refused before any take.
      {"4: batch --size 0x0",
       {"batch", "--op", "render", "--size", "0x0", "--input", (corpus / "with space").string(),
        "-o", o("b")},
       2,
#ifdef TRAJEX_HAS_VIS
       {"--size"}},
#else
       {"--op"}},
#endif
      {"4: batch --sigma nan s",
       {"batch", "--op", "exaggerate", "--sigma", "nan s", "--input",
        (corpus / "with space").string(), "-o", o("b")},
       2,
       {"--sigma"}},
  };
  for (const Case& k : cases) check(k);
}

#ifdef TRAJEX_HAS_VIS
// render and plot check their options and files after they find an X server (ctest runs under
// xvfb-run, scripts/test); without one the cases are skipped, as the render tests are, except
// under CI.
TEST_F(Hostile, RenderAndPlotOptionsAndFiles) {
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) {
    if (trajex::test::runningInCi()) FAIL() << "no X display under CI";
    GTEST_SKIP() << "no X display: run under xvfb-run";
  }
  check(
      {"6: render --amount 1e300",
       {"render", walk, "--mode", "cartoon", "--amount", "1e300", "--frame", "1", "-o", o("x.png")},
       2,
       {"--amount"}});
  check(
      {"7: render with σ below the kernel's resolution",
       {"render", walk, "--mode", "cartoon", "--sigma", "0.01f", "--frame", "1", "-o", o("x.png")},
       2,
       {"--sigma"}});
  check({"6: /dev/zero as plot --segments",
         {"plot", walk, "--kind", "segments", "--segments", "/dev/zero", "-o", o("p.png")},
         2,
         {"/dev/zero", "is a character device"}});
}
#endif  // TRAJEX_HAS_VIS

// Items 2 and 1: an output may be no input (by any spelling, or a hard link) and no other
// output; outputs that are not regular files are refused, character devices written through.
TEST_F(Hostile, OutputsNeverReplaceInputsOrSpecialFiles) {
  const fs::path take = dir / "in" / "take.bvh";
  fs::create_directories(take.parent_path());
  fs::copy_file(c("walk8.bvh"), take);
  fs::create_hard_link(take, dir / "in" / "hard.bvh");
  fs::copy_file(c("targets_1e308.json"), dir / "in" / "tj.json");
  fs::create_directories(out / "folder.csv");
  const std::string tj = (dir / "in" / "tj.json").string();
  const std::vector<Case> cases = {
      {"2: -o a hard link of the input",
       {"convert", take.string(), "-o", (dir / "in" / "hard.bvh").string()},
       2,
       {"hard.bvh", "take.bvh"}},
      {"2: -o the input by another spelling",
       {"convert", take.string(), "-o", (dir / "in" / ".." / "in" / "take.bvh").string()},
       2,
       {"take.bvh"}},
      {"2: retarget -o the --to skeleton",
       {"retarget", walk, "--to", take.string(), "-o", take.string()},
       2,
       {"take.bvh"}},
      {"2: retarget --report the --to skeleton",
       {"retarget", walk, "--to", take.string(), "-o", o("r.bvh"), "--report", take.string()},
       2,
       {"--report"}},
      {"2: stretch --report the --targets-json",
       {"stretch", walk, "--targets-json", tj, "-o", o("s.csv"), "--report", tj},
       2,
       {"--report", "tj.json"}},
      {"2: two outputs by two spellings",
       {"filter", walk, "--mode", "seed", "--sigma", "1f", "-o", o("f.csv"), "--response",
        (out / "folder.csv" / ".." / "f.csv").string()},
       2,
       {"--response", "f.csv"}},
      {"2: -o and --bone-lengths the same file",
       {"filter", walk, "--mode", "cartoon", "--sigma", "1f", "-o", o("f.csv"), "--bone-lengths",
        o("f.csv")},
       2,
       {"--bone-lengths"}},
      {"1: a folder as -o", {"positions", walk, "-o", o("folder.csv")}, 2, {"folder.csv"}},
  };
  const auto before = snapshot(dir / "in");
  for (const Case& k : cases) {
    const Result r = run(k.args);
    EXPECT_EQ(r.code, 2) << k << "\n" << r.err;
    for (const auto& fragment : k.says)
      EXPECT_NE(r.err.find(fragment), std::string::npos) << k << "\n" << r.err;
    EXPECT_EQ(changes(before, snapshot(dir / "in")), "") << k;
    EXPECT_EQ(changes({}, snapshot(out)), "") << k;
    EXPECT_TRUE(fs::is_directory(out / "folder.csv")) << k;
  }
  // A socket is refused and stays a socket.
  const fs::path socketPath = out / "sock.csv";
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  ASSERT_LT(socketPath.string().size(), sizeof addr.sun_path);
  std::strcpy(addr.sun_path, socketPath.c_str());
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  Result r = run({"positions", walk, "-o", socketPath.string()});
  ::close(fd);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("sock.csv"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_socket(socketPath));
  // /dev/full is a character device: written through, and the failed write is reported.
  r = run({"convert", walk, "-o", "/dev/full"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("/dev/full"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
  // /dev/stdout is a link to the standard output, here /dev/null: written through, neither
  // refused for its missing extension nor renamed over.
  const std::string toNull = std::string(TRAJEX_CLI) + " positions " + shellQuote(c("walk8.bvh")) +
                             " -o /dev/stdout >/dev/null 2>" +
                             shellQuote((dir / "err.txt").string());
  const int status = std::system(toNull.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << slurp(dir / "err.txt");
  EXPECT_TRUE(fs::is_symlink("/dev/stdout"));
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

// Item 5: a link planted at the name an output's temporary file used to have (NAME.tmp-PID-0)
// is never followed.
TEST_F(Hostile, PlantedLinksAtTemporaryNamesAreNotFollowed) {
  const fs::path victim = dir / "victim.bvh";
  fs::copy_file(c("walk8.bvh"), victim);
  int go[2];
  ASSERT_EQ(::pipe(go), 0);
  const std::string output = o("converted.bvh");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Waits until the links for its own process id are planted.
    ::close(go[1]);
    char byte;
    if (::read(go[0], &byte, 1) != 1) ::_exit(127);
    ::execl(TRAJEX_CLI, TRAJEX_CLI, "convert", c("walk8.bvh").c_str(), "-o", output.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(go[0]);
  const std::string pid = std::to_string(child);
  for (const std::string& name : std::vector<std::string>{
           "converted.bvh.tmp-" + pid + "-0", "converted.bvh.tmp-" + pid + "-1",
           ".converted.bvh.tmp-" + pid + "-0", "converted.bvh.tmp", "converted.bvh~"})
    fs::create_symlink(victim, out / name);
  ASSERT_EQ(::write(go[1], "x", 1), 1);
  ::close(go[1]);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(slurp(victim), slurp(c("walk8.bvh"))) << "a planted link was followed";
  ASSERT_EQ(run({"convert", c("walk8.bvh"), "-o", (dir / "expected.bvh").string()}).code, 0);
  EXPECT_EQ(slurp(output), slurp(dir / "expected.bvh"));
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_TRUE(e.is_symlink() || e.path() == output) << e.path() << " left behind";
}

// Item 5: SIGINT, SIGTERM or SIGHUP while a large output is being written leaves neither the
// output nor its temporary file.
TEST_F(Hostile, InterruptedWritesLeaveNothing) {
  // A long take (the walk, 40 times over): its positions are ~70 MB of CSV, written for
  // long enough to be interrupted.
  const std::string text = slurp(walk);
  const std::size_t motion = text.find("MOTION\n");
  const std::size_t firstFrame = text.find('\n', text.find("Frame Time:")) + 1;
  const std::string frames = text.substr(firstFrame);
  const int frameCount = static_cast<int>(std::count(frames.begin(), frames.end(), '\n'));
  constexpr int kRepeats = 40;
  std::string longTake = text.substr(0, motion) +
                         "MOTION\nFrames: " + std::to_string(frameCount * kRepeats) +
                         "\nFrame Time: 0.008333333333333333\n";
  for (int i = 0; i < kRepeats; ++i) longTake += frames;
  const fs::path take = dir / "long.bvh";
  spit(take, longTake);
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
    const std::string output = o("positions.csv");
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      // The signals as a user's shell leaves them: delivered, not ignored.
      for (const int s : {SIGINT, SIGTERM, SIGHUP}) ::signal(s, SIG_DFL);
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, 1);
      ::dup2(null, 2);
      ::execl(TRAJEX_CLI, TRAJEX_CLI, "positions", take.c_str(), "-o", output.c_str(),
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    // Waits for the temporary file to appear and grow, then interrupts the write.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    bool writing = false;
    while (!writing && std::chrono::steady_clock::now() < deadline) {
      // (error codes: the temporary file may be renamed while the folder is listed)
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(out, ec))
        if (fs::file_size(e.path(), ec) > 0 && !ec) writing = true;
      if (!writing) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ::kill(child, signal);
    int status = 0;
    ::waitpid(child, &status, 0);
    EXPECT_TRUE(writing) << "no output was being written within 20 s";
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal)
        << "signal " << signal << ": trajex went on (exit " << WEXITSTATUS(status) << ")";
    EXPECT_EQ(changes({}, snapshot(out)), "") << "signal " << signal << " left a file";
    for (const auto& e : fs::directory_iterator(out)) fs::remove_all(e.path());
  }
}

// Item 6: inputs of every kind (takes, skeletons, scenes, targets, maps, labels, segments,
// manifests) are read only from regular files: a FIFO does not hang, /dev/zero does not fill the
// memory. (Cli.InputsAreRegularFiles covers a FIFO take and /dev/zero as scene, targets file,
// manifest and labels.)
TEST_F(Hostile, SidecarsAreRegularFiles) {
  for (const std::string name : {"f.asf", "f.amc", "f.bvh", "f.json", "f.csv", "f.txt"})
    ASSERT_EQ(::mkfifo((dir / name).c_str(), 0600), 0);
  ::symlink("/dev/zero", (dir / "zero.bvh").c_str());
  ::symlink("/dev/zero", (dir / "zero.asf").c_str());
  const auto f = [&](const std::string& name) { return (dir / name).string(); };
  const std::string batchInput = (corpus / "with space").string();
  const std::vector<Case> cases = {
      {"6: a FIFO skeleton",
       {"info", c("tiny.amc"), "--skeleton", f("f.asf")},
       2,
       {"f.asf", "is a FIFO"}},
      {"6: a FIFO AMC",
       {"info", f("f.amc"), "--skeleton", c("tiny.asf")},
       2,
       {"f.amc", "is a FIFO"}},
      {"6: a FIFO --to",
       {"retarget", walk, "--to", f("f.bvh"), "-o", o("r.bvh")},
       2,
       {"f.bvh", "is a FIFO"}},
      {"6: a FIFO --map",
       {"retarget", walk, "--to", c("walk8.bvh"), "--map", f("f.json"), "-o", o("r.bvh")},
       2,
       {"f.json", "is a FIFO"}},
      {"6: a FIFO --pred",
       {"segment-eval", "--truth", c("labels_walk.csv"), "--trial", "walk", "--pred", f("f.csv")},
       2,
       {"f.csv", "is a FIFO"}},
      {"6: a FIFO batch --labels",
       {"batch", "--op", "segment", "--labels", f("f.csv"), "--input", batchInput, "-o", o("b")},
       2,
       {"f.csv", "is a FIFO"}},
      {"6: /dev/zero as a take",
       {"convert", f("zero.bvh"), "-o", o("c.bvh")},
       2,
       {"zero.bvh", "is a character device"},
       {},
       "the file is empty"},
      {"8: /dev/zero by its own name",
       {"convert", "/dev/zero", "-o", o("c.bvh")},
       2,
       {"/dev/zero"},
       {},
       "the file is empty"},
      {"6: /dev/zero as a skeleton",
       {"info", c("tiny.amc"), "--skeleton", f("zero.asf")},
       2,
       {"zero.asf", "is a character device"}},
      {"6: /dev/zero as --to",
       {"retarget", walk, "--to", f("zero.bvh"), "-o", o("r.bvh")},
       2,
       {"zero.bvh", "is a character device"}},
      {"6: /dev/zero as --map",
       {"retarget", walk, "--to", c("walk8.bvh"), "--map", "/dev/zero", "-o", o("r.bvh")},
       2,
       {"/dev/zero", "is a character device"}},
      {"6: /dev/zero as --pred",
       {"segment-eval", "--truth", c("labels_walk.csv"), "--trial", "walk", "--pred", "/dev/zero"},
       2,
       {"/dev/zero", "is a character device"}},
      {"6: /dev/zero as batch --labels",
       {"batch", "--op", "segment", "--labels", "/dev/zero", "--input", batchInput, "-o", o("b")},
       2,
       {"/dev/zero", "is a character device"}},
  };
  for (const Case& k : cases) check(k);
}

// An ASF skeleton of `bones` bones, chained or all children of the root, and an AMC of two
// frames for it.
std::pair<std::string, std::string> generatedAsfAmc(int bones, bool chain) {
  std::string asf =
      ":version 1.10\n:name generated\n:units\n  mass 1.0\n  length 0.45\n  angle deg\n:root\n"
      "  order TX TY TZ RX RY RZ\n  axis XYZ\n  position 0 0 0\n  orientation 0 0 0\n:bonedata\n";
  for (int i = 0; i < bones; ++i)
    asf += "  begin\n    id " + std::to_string(i + 1) + "\n    name b" + std::to_string(i) +
           "\n    direction 0 1 0\n    length 1\n    axis 0 0 0 XYZ\n    dof rx\n"
           "    limits (-180.0 180.0)\n  end\n";
  asf += ":hierarchy\n  begin\n";
  if (chain) {
    asf += "    root b0\n";
    for (int i = 0; i + 1 < bones; ++i)
      asf += "    b" + std::to_string(i) + " b" + std::to_string(i + 1) + "\n";
  } else {
    asf += "    root";
    for (int i = 0; i < bones; ++i) asf += " b" + std::to_string(i);
    asf += "\n";
  }
  asf += "  end\n";
  std::string amc = ":FULLY-SPECIFIED\n:DEGREES\n";
  for (int frame = 1; frame <= 2; ++frame) {
    amc += std::to_string(frame) + "\nroot 0 0 0 0 0 0\n";
    for (int i = 0; i < bones; ++i)
      amc.append("b")
          .append(std::to_string(i))
          .append(" ")
          .append(std::to_string(frame))
          .append("\n");
  }
  return {asf, amc};
}

// A BVH chain of `depth` joints bending a little on every one of `frames` frames.
std::string generatedBvhChain(int depth, int frames) {
  std::string bvh =
      "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Yrotation Xrotation\n";
  for (int i = 1; i < depth; ++i)
    bvh += "JOINT j" + std::to_string(i) +
           "\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Yrotation "
           "Xrotation\n";
  bvh += "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (int i = 0; i < depth; ++i) bvh += "}\n";
  bvh += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.04\n";
  for (int f = 0; f < frames; ++f) {
    bvh += std::to_string(f) + " 0 0 0 0 0";
    for (int i = 1; i < depth; ++i)
      bvh.append(" ").append(std::to_string(5 * std::sin(0.3 * f + 0.01 * i))).append(" 0 0");
    bvh += "\n";
  }
  return bvh;
}

// Item 6: work and memory are bounded whatever the input: ASF has the same joint and depth
// limits as BVH, IK on a long chain is quick, a scene too large for the memory budget is
// refused before anything is written.
TEST_F(Hostile, BoundedWork) {
  auto [deepAsf, deepAmc] = generatedAsfAmc(50'000, true);
  spit(dir / "deep.asf", deepAsf);
  spit(dir / "deep.amc", deepAmc);
  auto [asf600, amc600] = generatedAsfAmc(600, true);
  spit(dir / "deep600.asf", asf600);
  spit(dir / "deep600.amc", amc600);
  auto [wideAsf, wideAmc] = generatedAsfAmc(10'001, false);
  spit(dir / "wide.asf", wideAsf);
  spit(dir / "wide.amc", wideAmc);
  spit(dir / "chain500.bvh", generatedBvhChain(500, 20));
  const auto f = [&](const std::string& name) { return (dir / name).string(); };
  // 10,000 characters of the 960-frame walk: about 7 GB of positions.
  std::string scene = R"({"characters": [)";
  for (int i = 0; i < 10'000; ++i)
    scene += std::string(i ? ", " : "") + R"({"name": "c)" + std::to_string(i) + R"(", "file": ")" +
             walk + R"("})";
  scene += "]}";
  spit(dir / "crowd.json", scene);
  const std::vector<Case> cases = {
      // 50,000 bones are over the joint limit before their depth is known.
      {"6: ASF chained 50,000 deep, convert",
       {"convert", f("deep.amc"), "--skeleton", f("deep.asf"), "-o", o("d.bvh")},
       2,
       {"deep.asf:", "10000"}},
      {"6: ASF chained 50,000 deep, info",
       {"info", f("deep.amc"), "--skeleton", f("deep.asf")},
       2,
       {"deep.asf:", "10000"}},
      {"6: ASF chained 600 deep, like BVH's depth limit",
       {"info", f("deep600.amc"), "--skeleton", f("deep600.asf")},
       2,
       {"deep600.asf:", "512"}},
      {"6: ASF of 10,001 bones, like BVH's joint limit",
       {"info", f("wide.amc"), "--skeleton", f("wide.asf")},
       2,
       {"wide.asf:", "10000"}},
      {"6: IK on a 500-deep chain of 20 frames",
       {"exaggerate", f("chain500.bvh"), "--amount", "0.01", "--sigma", "2f", "--threads", "1",
        "-o", o("chain.bvh")},
       0,
       {},
       {"chain.bvh"}},
      {"6: a scene of 10,000 characters",
       {"compose", f("crowd.json"), "-o", o("crowd")},
       2,
       {"crowd.json", "memory"}},
  };
  for (const Case& k : cases) check(k);
}

// Item 4: the batch never maps two takes to one output, whatever roots they come from, and
// writes valid JSON for paths that are not UTF-8.
TEST_F(Hostile, BatchInputsFromEverywhere) {
  // Two takes with the same relative path x/take.bvh under two roots outside the manifest's
  // folder.
  for (const std::string root : {"root1", "root2"}) {
    fs::create_directories(dir / root / "x");
    fs::copy_file(c("walk8.bvh"), dir / root / "x" / "take.bvh");
  }
  fs::create_directories(dir / "lists");
  spit(dir / "lists" / "two_roots.txt", (dir / "root1" / "x" / "take.bvh").string() + "\n" +
                                            (dir / "root2" / "x" / "take.bvh").string() + "\n");
  Result r = run({"batch", "--manifest", (dir / "lists" / "two_roots.txt").string(), "--op",
                  "positions", "-o", o("b")});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("root1/x/take.bvh"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("root2/x/take.bvh"), std::string::npos) << r.err;
  EXPECT_EQ(changes({}, snapshot(out)), "");
  fs::remove_all(out / "b");

  // The corpus manifest: one path with spaces, listed three ways, runs once.
  check({"4: a manifest with spaces and duplicates",
         {"batch", "--manifest", c("manifest_spaces_duplicates.txt"), "--op", "positions", "-o",
          o("m")},
         0,
         {},
         {"m/summary.csv", "m/summary.json", "m/with space/walk eight.csv",
          "m/with space/walk eight.trajex.json"}});
  r = run({"batch", "--manifest", c("manifest_spaces_duplicates.txt"), "--op", "positions", "-o",
           o("m")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(out / "m" / "summary.json"))["takes"], 1);
  fs::remove_all(out / "m");

  // A take whose file name is not UTF-8.
  fs::create_directories(dir / "latin1");
  fs::copy_file(c("walk8.bvh"), dir / "latin1" / "caf\xE9.bvh");
  check({"8: a take name that is not UTF-8",
         {"batch", "--input", (dir / "latin1").string(), "--op", "positions", "-o", o("l")},
         kAcceptedOrRefused,
         {"caf"},
         {"l/summary.csv", "l/summary.json", "l/caf\xE9.csv", "l/caf\xE9.trajex.json"}});
}

}  // namespace
