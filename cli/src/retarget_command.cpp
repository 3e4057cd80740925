#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "common.h"
#include "trajex/core/error.h"
#include "trajex/core/io/asf_amc.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/retarget.h"

namespace trajex::cli {

namespace {
struct RetargetArgs {
  TakeOptions take;
  std::string to;
  double age = 0;
  double height = 0;
  std::string method = "sync";
  double velocityRatio = 0;
  double sourceHeight = 0;
  std::string map;
  std::string output;
  std::string report;
};

// {"source joint": "target joint", ...}
std::vector<std::pair<std::string, std::string>> readJointMap(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw core::InputError(path, 0, "cannot open the joint map");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::parse_error& e) {
    throw core::InputError(path, 0, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || j.empty())
    throw core::InputError(path, 0,
                           "expected an object of source joint names to target joint names");
  std::vector<std::pair<std::string, std::string>> map;
  for (const auto& [from, to] : j.items()) {
    if (!to.is_string())
      throw core::InputError(path, 0, "/" + from + ": expected a target joint name");
    map.emplace_back(from, to.get<std::string>());
  }
  return map;
}

// Onto another skeleton, read from a BVH or an ASF file.
int retargetToSkeletonFile(const RetargetArgs& a, const core::io::Take& take) {
  const std::string ext = std::filesystem::path(a.to).extension().string();
  core::Skeleton target;
  if (ext == ".asf" || ext == ".ASF")
    target = core::io::readAsf(a.to);
  else if (ext == ".bvh" || ext == ".BVH")
    target = core::io::readBvh(a.to).skeleton;
  else
    throw core::InputError(
        "--to", 0, "expected 'child' or a skeleton file (.bvh or .asf), found '" + a.to + "'");
  core::SkeletonRetargetResult r;
  try {
    core::RetargetOptions options;
    options.method = core::parseRetargetMethod(a.method);
    options.velocityRatio = a.velocityRatio;
    r = core::retargetToSkeleton(
        take.skeleton, take.motion, target,
        a.map.empty() ? std::vector<std::pair<std::string, std::string>>{} : readJointMap(a.map),
        options);
  } catch (const std::invalid_argument& e) {
    throw core::InputError(a.to, 0, e.what());
  }
  nlohmann::json pairs = nlohmann::json::object();
  for (const auto& [from, to] : r.report.pairs) pairs[from] = to;
  const nlohmann::json report = {
      {"file", take.motionPath},
      {"target_skeleton", a.to},
      {"joint_pairs", pairs},
      {"scale", r.report.scale},
      {"method", a.method},
      {"root_progress_gap_end", r.report.progressGapEnd},
      {"tracking_rms", r.report.trackingRms},
      {"foot_skate", r.report.footSkate},
      {"bone_length_error_after_ik_max_relative", r.report.boneLengthError}};
  core::io::writeBvh(a.output, r.skeleton, r.motion);
  if (!a.report.empty()) core::io::writeFileAtomically(a.report, report.dump(2) + "\n");
  fmt::print("wrote {} ({} joint pairs, scale {:.3f}, tracking RMS {:.3g})\n", a.output,
             r.report.pairs.size(), r.report.scale, r.report.trackingRms);
  return 0;
}
}  // namespace

Action addRetargetCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "retarget", "Retarget a take to a child's proportions (naive, velocity or sync)");
  auto a = std::make_shared<RetargetArgs>();
  addTakeOptions(*cmd, a->take);
  cmd->add_option("--to", a->to, "Target character: child, or a skeleton file (.bvh or .asf)")
      ->required();
  cmd->add_option("--map", a->map,
                  "Joint map JSON for a skeleton file: {\"source joint\": \"target joint\", ...}");
  auto* age = cmd->add_option("--age", a->age, "The child's age in years (2 to 18)");
  auto* height =
      cmd->add_option("--height", a->height, "The child's stature in metres (0.865 to 1.768)");
  age->excludes(height);
  cmd->add_option(
         "--method", a->method,
         "naive: copy rotations, scale travel by leg length; velocity: scale travel by the "
         "ratio of usual speeds; sync: exaggerate the child to keep pace (default)")
      ->check(CLI::IsMember({"naive", "velocity", "sync"}))
      ->capture_default_str();
  cmd->add_option("--velocity-ratio", a->velocityRatio,
                  "v_child / v_adult for --method velocity (default: Froude, the square root of "
                  "the leg ratio)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--source-height", a->sourceHeight,
                  "The source actor's stature in metres (default: measured)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("-o,--output", a->output, "BVH to write")->required();
  cmd->add_option("--report", a->report, "JSON report: proportions, foot skate, root progress gap");
  return [a] {
    const core::io::Take take = loadTake(a->take);
    checkOutputIsNotInput(a->output, take);
    if (!a->report.empty()) checkOutputIsNotInput(a->report, take);
    if (a->to != "child") return retargetToSkeletonFile(*a, take);
    if (a->age == 0 && a->height == 0)
      throw core::InputError("--to child", 0, "give the child's --age or --height");
    core::BodyProportions child;
    try {
      child =
          a->age > 0 ? core::childProportions(a->age) : core::childProportionsForStature(a->height);
    } catch (const std::invalid_argument& e) {
      throw core::InputError(a->age > 0 ? "--age" : "--height", 0, e.what());
    }
    core::RetargetOptions options;
    options.method = core::parseRetargetMethod(a->method);
    options.velocityRatio = a->velocityRatio;
    options.sourceStatureMetres = a->sourceHeight;
    core::RetargetResult r;
    try {
      r = core::retargetToProportions(take.skeleton, take.motion, child, options);
    } catch (const std::invalid_argument& e) {
      throw core::InputError(take.motionPath, 0, e.what());
    }
    const core::RetargetReport& p = r.report;
    const nlohmann::json report = {
        {"file", take.motionPath},
        {"method", a->method},
        {"child_age_years", child.ageYears},
        {"child_stature_m", p.targetStature},
        {"source_stature_m", p.sourceStature},
        {"leg_ratio", p.legRatio},
        {"velocity_ratio", p.velocityRatio},
        {"foot_skate", p.footSkate},
        {"source_foot_skate", p.sourceFootSkate},
        {"foot_skate_unit", "file units per second while in contact"},
        {"root_progress_gap_max", p.progressGapMax},
        {"root_progress_gap_end", p.progressGapEnd},
        {"bone_length_error_after_ik_max_relative", p.boneLengthError},
        {"sources",
         "proportions: Snyder et al. 1977, Fredriks et al. 2005, Drillis & Contini 1966; "
         "statures: CDC 2000; speed ratio: Froude scaling (Alexander 1984)"}};
    core::io::writeBvh(a->output, r.skeleton, r.motion);
    if (!a->report.empty()) core::io::writeFileAtomically(a->report, report.dump(2) + "\n");
    fmt::print(
        "wrote {} (child {:.2f} m, leg ratio {:.3f}, {}): foot skate {:.3g} (source {:.3g}), "
        "root progress gap at the end {:.3g}\n",
        a->output, p.targetStature, p.legRatio, a->method, p.footSkate, p.sourceFootSkate,
        p.progressGapEnd);
    return 0;
  };
}

}  // namespace trajex::cli
