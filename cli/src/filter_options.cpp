#include "filter_options.h"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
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

void addFitOptions(CLI::App& cmd, FitArgs& a, const std::string& boundaryDefault) {
  a.boundary = boundaryDefault;
  auto* target = cmd.add_option("--target", a.targets,
                                "End point of a joint, JOINT=x,y,z in file units (repeat)");
  auto* factor = cmd.add_option("--stretch", a.factor,
                                "End points at start + K × (end − start) for the joints");
  auto* json =
      cmd.add_option("--targets-json", a.targetsJson,
                     "End points from a JSON file: {\"targets\": {\"JOINT\": [x, y, z], ...}}");
  target->excludes(factor);
  json->excludes(factor);
  cmd.add_option("--joints", a.joints, "Joints for --stretch, comma separated (default: all)")
      ->needs(factor);
  cmd.add_option("--frames", a.frames,
                 "Frame ranges a:b (0-based, inclusive), comma separated (default: all)");
  cmd.add_option("--sigma-range", a.sigmaRange,
                 "The two filter widths, e.g. 0.4f,1.0f (the paper's, in frames)")
      ->capture_default_str();
  cmd.add_option("--boundary", a.boundary,
                 "Samples beyond the range ends: hold, reflect, mirror, linear")
      ->capture_default_str();
  cmd.add_option("--extrapolation", a.extrapolation,
                 "How far the σ weight may go beyond [0, 1] before the fallback")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
}

core::FitResult runFit(const core::io::Take& take, const core::Trajectories& positions,
                       const FitArgs& a, core::FitOptions& options) {
  const auto comma = a.sigmaRange.find(',');
  if (comma == std::string::npos) bad("--sigma-range", "expected two widths such as 0.4f,1.0f");
  options.sigma1 = parseSigmaOption("--sigma-range", a.sigmaRange.substr(0, comma));
  options.sigma2 = parseSigmaOption("--sigma-range", a.sigmaRange.substr(comma + 1));
  options.boundary = parseBoundaryOption(a.boundary);
  options.extrapolation = a.extrapolation;
  const int frames = take.motion.frameCount();
  if (frames < 2) bad(take.motionPath, "the take has a single frame; nothing to stretch");
  const std::vector<core::FrameRange> ranges = a.frames.empty()
                                                   ? std::vector<core::FrameRange>{{0, frames - 1}}
                                                   : parseFrameRanges(a.frames, frames);
  const double fps = take.motion.fps();
  try {
    if (!a.targets.empty() || !a.targetsJson.empty()) {
      if (ranges.size() != 1)
        bad("--target", "end-point targets apply to one frame range; use --stretch for several");
      std::vector<core::EndPointTarget> targets;
      std::set<int> seen;
      auto add = [&](const core::EndPointTarget& t, const std::string& where) {
        if (!seen.insert(t.joint).second)
          bad(where, "joint '" + take.skeleton.name(t.joint) + "' has two targets");
        targets.push_back(t);
      };
      for (const std::string& t : a.targets) add(parseTarget(take.skeleton, t), "--target");
      if (!a.targetsJson.empty()) {
        std::ifstream in(a.targetsJson);
        if (!in) bad(a.targetsJson, "cannot open the targets file");
        nlohmann::json j;
        try {
          in >> j;
        } catch (const nlohmann::json::parse_error& e) {
          bad(a.targetsJson, std::string("not valid JSON: ") + e.what());
        }
        if (!j.is_object() || !j.contains("targets") || !j["targets"].is_object())
          bad(a.targetsJson, "expected {\"targets\": {\"JOINT\": [x, y, z], ...}}");
        for (const auto& [name, point] : j["targets"].items()) {
          if (!point.is_array() || point.size() != 3 || !point[0].is_number() ||
              !point[1].is_number() || !point[2].is_number())
            bad(a.targetsJson, "/targets/" + name + ": expected three numbers [x, y, z]");
          core::EndPointTarget t;
          t.joint = findJoint(take.skeleton, name);
          for (int i = 0; i < 3; ++i) t.point[i] = point[i].get<double>();
          add(t, a.targetsJson);
        }
      }
      if (targets.empty()) bad(a.targetsJson, "no targets in the file");
      return core::fitEndPoints(positions, fps, ranges.front(), targets, options);
    }
    const std::vector<int> joints =
        a.joints.empty() ? std::vector<int>{} : parseJointList(take.skeleton, a.joints);
    return core::stretch(positions, fps, ranges, joints, a.factor, options);
  } catch (const std::invalid_argument& e) {
    bad(take.motionPath, e.what());
  }
}

nlohmann::json fitReport(const core::io::Take& take, const core::Trajectories& positions,
                         const core::FitResult& result, const core::FitOptions& options) {
  auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
  nlohmann::json segments = nlohmann::json::array();
  const double fps = take.motion.fps();
  for (const core::SegmentFit& s : result.segments) {
    nlohmann::json seg = {{"first_frame", s.range.first},
                          {"last_frame", s.range.last},
                          {"body_sigma_weight", s.bodyWeight},
                          {"joints", nlohmann::json::array()}};
    for (const core::JointFit& j : s.joints) {
      const core::EndPointLine line = core::measureEndPointLine(
          positions, fps, j.joint, s.range, options.sigma1, options.sigma2, 7, options.boundary);
      seg["joints"].push_back(
          {{"joint", take.skeleton.name(j.joint)},
           {"target", vec(j.target)},
           {"method", core::fitMethodName(j.method)},
           {"sigma_weight", j.weight},
           {"rotation_deg", j.rotationDeg},
           {"rotation_axis", vec(j.rotationAxis)},
           {"scale", j.scale},
           {"end_point_error", j.endError},
           {"gains_along_chord", {j.gain1, j.gain2}},
           {"end_point_line_max_distance_over_chord", line.maxDistanceOverChord}});
    }
    segments.push_back(seg);
  }
  return segments;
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
