#include "trajex/ops/options.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "trajex/core/error.h"
#include "trajex/core/io/text_file.h"
#include "trajex/scene/json_text.h"

namespace trajex::ops {

namespace {
[[noreturn]] void bad(const std::string& option, const std::string& message) {
  throw core::InputError(option, 0, message);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

double number(const std::string& option, std::string_view s) {
  double v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
    bad(option, "expected a number, found '" + std::string(s) + "'");
  return v;
}
}  // namespace

core::Sigma parseSigma(const std::string& text, const std::string& option) {
  try {
    return core::Sigma::parse(text);
  } catch (const core::InputError& e) {
    throw e.within(option);
  }
}

double parseSeconds(const std::string& text, const std::string& option) {
  // The width parser knows the spellings of numbers and units; its messages speak of filter
  // widths, so durations get their own.
  core::Sigma s;
  try {
    s = core::Sigma::parse(text);
  } catch (const core::InputError&) {
    bad(option, "expected a duration in seconds such as 1s or 0.5s, found '" + text + "'");
  }
  if (s.unit != core::SigmaUnit::Seconds)
    bad(option, "expected a duration in seconds such as 1s or 0.5s, found '" + text + "'");
  return s.value;
}

std::vector<core::FrameRange> parseFrameRanges(const std::string& text, const std::string& option) {
  std::vector<core::FrameRange> out;
  for (const std::string& part : split(text, ',')) {
    const auto ab = split(part, ':');
    if (ab.size() != 2)
      bad(option, "expected a frame range a:b (0-based, inclusive), found '" + part + "'");
    int v[2] = {0, 0};
    for (int i = 0; i < 2; ++i) {
      const std::string& s = ab[i];
      auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v[i]);
      if (ec != std::errc() || p != s.data() + s.size() || s.empty())
        bad(option, "expected whole frame numbers in '" + part + "'");
    }
    out.push_back({v[0], v[1]});
  }
  return out;
}

void checkFrameRanges(const std::vector<core::FrameRange>& ranges, int frameCount,
                      const std::string& option) {
  for (const core::FrameRange& r : ranges) {
    const std::string text = std::to_string(r.first) + ":" + std::to_string(r.last);
    if (r.first < 0 || r.last >= frameCount)
      bad(option,
          "range " + text + " is outside the take's frames 0.." + std::to_string(frameCount - 1));
    if (r.last <= r.first)
      bad(option, "range " + text + " is empty; it needs at least two frames (a < b)");
  }
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  for (std::string& s : split(text, ','))
    if (!s.empty()) out.push_back(std::move(s));
  return out;
}

int findJoint(const core::Skeleton& skeleton, const std::string& name, const std::string& option) {
  if (auto j = skeleton.find(name)) return *j;
  std::string names;
  for (int j = 0; j < skeleton.jointCount(); ++j) names += (j ? ", " : "") + skeleton.name(j);
  bad(option, "'" + name + "': unknown joint; the take's joints are: " + names);
}

std::vector<int> findJoints(const core::Skeleton& skeleton, const std::vector<std::string>& names,
                            const std::string& option) {
  std::vector<int> out;
  std::set<int> seen;
  for (const std::string& name : names) {
    const int j = findJoint(skeleton, name, option);
    if (!seen.insert(j).second) bad(option, "joint '" + name + "' is listed twice");
    out.push_back(j);
  }
  return out;
}

NamedTarget parseTarget(const std::string& text, const std::string& option) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) bad(option, "expected JOINT=x,y,z, found '" + text + "'");
  const auto xyz = split(text.substr(eq + 1), ',');
  if (xyz.size() != 3) bad(option, "expected three coordinates in '" + text + "'");
  NamedTarget t;
  t.joint = text.substr(0, eq);
  for (int i = 0; i < 3; ++i) t.point[i] = number(option, xyz[i]);
  return t;
}

std::vector<NamedTarget> readTargetsFile(const std::string& path) {
  return parseTargets(core::io::readTextFile(path, core::io::kMaxSidecarBytes, "a targets file"),
                      path);
}

std::vector<NamedTarget> parseTargets(const std::string& text, const std::string& path) {
  nlohmann::json j = scene::parseJsonText(text, path);
  if (!j.is_object() || !j.contains("targets") || !j["targets"].is_object())
    bad(path, "expected {\"targets\": {\"JOINT\": [x, y, z], ...}}");
  std::vector<NamedTarget> out;
  for (const auto& [name, point] : j["targets"].items()) {
    if (!point.is_array() || point.size() != 3 || !point[0].is_number() || !point[1].is_number() ||
        !point[2].is_number())
      bad(path, "/targets/" + name + ": expected three numbers [x, y, z]");
    NamedTarget t;
    t.joint = name;
    t.where = path + ": /targets/" + name;
    for (int i = 0; i < 3; ++i) t.point[i] = point[i].get<double>();
    if (!t.point.allFinite()) bad(path, "/targets/" + name + ": expected finite numbers");
    out.push_back(t);
  }
  if (out.empty()) bad(path, "no targets in the file");
  return out;
}

double finiteNumber(double value, const std::string& option) {
  if (!std::isfinite(value)) bad(option, "expected a finite number");
  return value;
}

}  // namespace trajex::ops
