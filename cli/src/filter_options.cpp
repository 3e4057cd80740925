#include "filter_options.h"

#include <fmt/format.h>

#include <charconv>
#include <set>

#include "trajex/core/error.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/trajectory_filter.h"

namespace trajex::cli {

namespace {
[[noreturn]] void bad(const std::string& option, const std::string& message) {
  throw core::InputError(option, 0, message);
}

double number(const std::string& option, std::string_view s) {
  double v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
    bad(option, "expected a number, found '" + std::string(s) + "'");
  return v;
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
}  // namespace

core::Sigma parseSigmaOption(const std::string& option, const std::string& text) {
  try {
    return core::Sigma::parse(text);
  } catch (const std::invalid_argument& e) {
    bad(option, e.what());
  }
}

core::Boundary parseBoundaryOption(const std::string& text) {
  try {
    return core::parseBoundary(text);
  } catch (const std::invalid_argument& e) {
    bad("--boundary", e.what());
  }
}

std::vector<core::FrameRange> parseFrameRanges(const std::string& text, int frameCount) {
  std::vector<core::FrameRange> out;
  for (const std::string& part : split(text, ',')) {
    const auto ab = split(part, ':');
    if (ab.size() != 2)
      bad("--frames", "expected a frame range a:b (0-based, inclusive), found '" + part + "'");
    int a = 0, b = 0;
    auto toInt = [&](const std::string& s, int& v) {
      auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec != std::errc() || p != s.data() + s.size() || s.empty())
        bad("--frames", "expected whole frame numbers in '" + part + "'");
    };
    toInt(ab[0], a);
    toInt(ab[1], b);
    if (a < 0 || b >= frameCount)
      bad("--frames",
          fmt::format("range {} is outside the take's frames 0..{}", part, frameCount - 1));
    if (b <= a)
      bad("--frames", fmt::format("range {} is empty; it needs at least two frames (a < b)", part));
    out.push_back({a, b});
  }
  return out;
}

int findJoint(const core::Skeleton& skeleton, const std::string& name) {
  if (auto j = skeleton.find(name)) return *j;
  std::string names;
  for (int j = 0; j < skeleton.jointCount(); ++j) names += (j ? ", " : "") + skeleton.name(j);
  bad(name, "unknown joint; the take's joints are: " + names);
}

core::EndPointTarget parseTarget(const core::Skeleton& skeleton, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) bad("--target", "expected JOINT=x,y,z, found '" + text + "'");
  const auto xyz = split(text.substr(eq + 1), ',');
  if (xyz.size() != 3) bad("--target", "expected three coordinates in '" + text + "'");
  core::EndPointTarget t;
  t.joint = findJoint(skeleton, text.substr(0, eq));
  for (int i = 0; i < 3; ++i) t.point[i] = number("--target", xyz[i]);
  return t;
}

std::vector<int> parseJointList(const core::Skeleton& skeleton, const std::string& text) {
  std::vector<int> out;
  std::set<int> seen;
  for (const std::string& name : split(text, ',')) {
    const int j = findJoint(skeleton, name);
    if (!seen.insert(j).second) bad("--joints", "joint '" + name + "' is listed twice");
    out.push_back(j);
  }
  return out;
}

std::vector<std::string> jointNames(const core::Skeleton& skeleton) {
  std::vector<std::string> names;
  for (int j = 0; j < skeleton.jointCount(); ++j) names.push_back(skeleton.name(j));
  return names;
}

void writeResponseCsv(const std::string& path, const core::io::Take& take,
                      const core::Trajectories& response) {
  std::string out = "frame,time,joint,rx,ry,rz,magnitude\n";
  const double dt = take.motion.frameTime();
  for (int f = 0; f < response.frameCount(); ++f)
    for (int j = 0; j < response.jointCount(); ++j) {
      const Eigen::Vector3d r = response.position(j, f);
      fmt::format_to(std::back_inserter(out), "{},{:.10g},{},{:.10g},{:.10g},{:.10g},{:.10g}\n", f,
                     f * dt, take.skeleton.name(j), r.x(), r.y(), r.z(), r.norm());
    }
  core::io::writeFileAtomically(path, out);
}

void writeBoneLengthCsv(const std::string& path, const core::io::Take& take,
                        const core::BoneLengthSignals& bones) {
  std::string out = "frame,time,bone,length,relative_change\n";
  const double dt = take.motion.frameTime();
  for (Eigen::Index f = 0; f < bones.length.rows(); ++f)
    for (std::size_t b = 0; b < bones.bones.size(); ++b) {
      const int j = bones.bones[b];
      fmt::format_to(std::back_inserter(out), "{},{:.10g},{}-{},{:.10g},{:.10g}\n", f,
                     static_cast<double>(f) * dt, take.skeleton.name(take.skeleton.parent(j)),
                     take.skeleton.name(j), bones.length(f, b), bones.relative(f, b));
    }
  core::io::writeFileAtomically(path, out);
}

}  // namespace trajex::cli
