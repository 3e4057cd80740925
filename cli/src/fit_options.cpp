#include "fit_options.h"

#include <fmt/format.h>

#include "common.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/csv.h"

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
      ->check(numberFrom(ops::kExtrapolationBounds))
      ->capture_default_str();
  addChoiceOption<core::AfterEdit>(cmd, "--after", a.after, "Frames after each range:")
      ->capture_default_str();
  cmd.add_option("--blend", a.blend, "How long the return to the input takes, e.g. 0.3s")
      ->capture_default_str();
  cmd.add_option("--ease-in", a.easeIn,
                 "How long the edit takes to ease in at each range's start, e.g. 0.1s")
      ->capture_default_str();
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
