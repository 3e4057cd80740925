#include "fit_options.h"

#include <fmt/format.h>

#include "common.h"
#include "trajex/core/error.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/csv.h"
#include "trajex/ops/options.h"

namespace trajex::cli {

void addFitOptions(CLI::App& cmd, FitArgs& a) {
  auto* target = cmd.add_option("--target", a.targets,
                                "End point of a joint, JOINT=x,y,z in file units (repeat)");
  auto* factor = cmd.add_option("--stretch", a.factor,
                                "End points at start + K × (end − start) for the joints")
                     ->check(finiteNumber());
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
                 "Two filter widths to interpolate between, e.g. 0.4f,1.0f (the paper's); "
                 "default: two chosen per joint to bracket its target");
  addChoiceOption<core::Boundary>(cmd, "--boundary", a.boundary, "Samples beyond the range ends:")
      ->capture_default_str();
  cmd.add_option("--extrapolation", a.extrapolation,
                 "How far the σ weight may go beyond [0, 1] before the fallback")
      ->check(numberFrom(0.0, 100.0))
      ->capture_default_str();
  addChoiceOption<core::AfterEdit>(cmd, "--after", a.after, "Frames after each range:")
      ->capture_default_str();
  cmd.add_option("--blend", a.blend, "How long the return to the input takes, e.g. 0.3s")
      ->capture_default_str();
  cmd.add_option("--ease-in", a.easeIn,
                 "How long the edit takes to ease in at each range's start, e.g. 0.1s")
      ->capture_default_str();
}

namespace {
// A duration that may be zero ("0s": no ease / an immediate return).
double parseDuration(const std::string& text, const std::string& option) {
  const std::string trimmed = text.substr(0, text.find_last_not_of(' ') + 1);
  if (trimmed == "0" || trimmed == "0s") return 0;
  return ops::parseSeconds(text, option);
}
}  // namespace

ops::FitRequest fitRequest(const FitArgs& a) {
  ops::FitRequest r;
  if (!a.sigmaRange.empty()) {
    const auto comma = a.sigmaRange.find(',');
    if (comma == std::string::npos)
      throw core::InputError("--sigma-range", 0, "expected two widths such as 0.4f,1.0f");
    r.options.sigmaRange =
        core::SigmaRange{ops::parseSigma(a.sigmaRange.substr(0, comma), "--sigma-range"),
                         ops::parseSigma(a.sigmaRange.substr(comma + 1), "--sigma-range")};
  }
  r.options.boundary = core::parseChoice<core::Boundary>(a.boundary, "--boundary");
  r.options.extrapolation = a.extrapolation;
  r.options.after = core::parseChoice<core::AfterEdit>(a.after, "--after");
  r.options.blendS = parseDuration(a.blend, "--blend");
  r.options.easeInS = parseDuration(a.easeIn, "--ease-in");
  if (!a.frames.empty()) r.ranges = ops::parseFrameRanges(a.frames, "--frames");
  for (const std::string& t : a.targets) r.targets.push_back(ops::parseTarget(t, "--target"));
  if (!a.targetsJson.empty())
    for (const ops::NamedTarget& t : ops::readTargetsFile(a.targetsJson)) r.targets.push_back(t);
  r.stretch = a.factor;
  r.joints = ops::splitList(a.joints);
  return r;
}

void addFilterOptions(CLI::App& cmd, FilterArgs& a, const std::string& modeHelp,
                      bool withBoundary) {
  addChoiceOption<core::FilterMode>(cmd, "--mode", a.mode, modeHelp);
  cmd.add_option("--sigma", a.sigma, "Filter width with its unit: 0.1s (seconds) or 12f (frames)")
      ->capture_default_str();
  cmd.add_option("--amount", a.amount, "Cartoon amplitude A in s² (default σ², a +74 % peak boost)")
      ->check(finiteNumber());
  if (withBoundary)
    addChoiceOption<core::Boundary>(cmd, "--boundary", a.boundary, "Samples beyond the ends:")
        ->capture_default_str();
}

ops::FilterRequest filterRequest(const FilterArgs& a, core::FilterMode defaultMode) {
  ops::FilterRequest r;
  r.mode = a.mode.empty() ? defaultMode : core::parseChoice<core::FilterMode>(a.mode, "--mode");
  r.params.sigma = ops::parseSigma(a.sigma, "--sigma");
  r.params.amount = a.amount;
  r.params.boundary = core::parseChoice<core::Boundary>(a.boundary, "--boundary");
  return r;
}

void writeResponseCsv(const std::string& path, const core::io::Take& take,
                      const core::Trajectories& response, int firstFrame) {
  std::string out = "frame,time,joint,rx,ry,rz,magnitude\n";
  const double dt = take.motion.frameTime();
  for (int f = 0; f < response.frameCount(); ++f)
    for (int j = 0; j < response.jointCount(); ++j) {
      const Eigen::Vector3d r = response.position(j, f);
      const int frame = firstFrame + f;
      fmt::format_to(std::back_inserter(out), "{},{:.10g},{},{:.10g},{:.10g},{:.10g},{:.10g}\n",
                     frame, frame * dt, core::io::csvField(take.skeleton.name(j)), r.x(), r.y(),
                     r.z(), r.norm());
    }
  core::io::writeFileAtomically(path, out);
}

void writeBoneLengthCsv(const std::string& path, const core::io::Take& take,
                        const core::BoneLengthSignals& bones, int firstFrame) {
  std::string out = "frame,time,bone,length,relative_change\n";
  const double dt = take.motion.frameTime();
  for (Eigen::Index f = 0; f < bones.length.rows(); ++f)
    for (std::size_t b = 0; b < bones.bones.size(); ++b) {
      const int j = bones.bones[b];
      const Eigen::Index frame = firstFrame + f;
      fmt::format_to(std::back_inserter(out), "{},{:.10g},{},{:.10g},{:.10g}\n", frame,
                     static_cast<double>(frame) * dt,
                     core::io::csvField(take.skeleton.name(take.skeleton.parent(j)) + "-" +
                                        take.skeleton.name(j)),
                     bones.length(f, b), bones.relative(f, b));
    }
  core::io::writeFileAtomically(path, out);
}

}  // namespace trajex::cli
