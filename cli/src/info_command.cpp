#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "common.h"
#include "trajex/core/error.h"
#include "trajex/core/io/formats.h"
#include "trajex/ops/report_json.h"

namespace trajex::cli {

namespace {

std::string channelList(const core::Joint& joint) {
  std::string s;
  for (core::Channel c : joint.channels) {
    if (!s.empty()) s += ' ';
    s += core::channelName(c);
  }
  return s;
}

nlohmann::json infoJson(const core::io::Take& take) {
  const core::Skeleton& s = take.skeleton;
  nlohmann::json names = nlohmann::json::array();
  nlohmann::json hierarchy = nlohmann::json::array();
  for (int j = 0; j < s.jointCount(); ++j) {
    names.push_back(s.name(j));
    nlohmann::json joint = {
        {"name", s.name(j)},
        {"parent", s.parent(j) < 0 ? nlohmann::json(nullptr) : nlohmann::json(s.name(s.parent(j)))},
        {"offset", {s.joint(j).offset.x(), s.joint(j).offset.y(), s.joint(j).offset.z()}},
        {"channels", nlohmann::json::array()}};
    for (core::Channel c : s.joint(j).channels) joint["channels"].push_back(core::channelName(c));
    if (s.joint(j).endSite) {
      const auto& e = *s.joint(j).endSite;
      joint["end_site"] = {e.x(), e.y(), e.z()};
    }
    hierarchy.push_back(joint);
  }
  return {
      {"file", take.motionPath},
      {"skeleton_file", take.skeletonPath},
      {"format", core::choiceName(take.format)},
      {"joints", s.jointCount()},
      {"end_sites", s.endSiteCount()},
      {"frames", take.motion.frameCount()},
      {"fps", take.motion.fps()},
      {"frame_time_s", take.motion.frameTime()},
      {"duration_s", take.motion.duration()},
      {"channels", s.channelCount()},
      {"joint_names", names},
      {"units",
       {{"length", s.lengthUnit().description},
        {"metres_per_unit", s.lengthUnit().metresPerUnit},
        {"length_known", s.lengthUnit().known},
        {"angle", s.angleUnit() == core::AngleUnit::Degrees ? "degrees" : "radians"}}},
      {"hierarchy", hierarchy},
  };
}

void printText(const core::io::Take& take) {
  const core::Skeleton& s = take.skeleton;
  const core::Motion& m = take.motion;
  fmt::print("file:      {}\n", take.motionPath);
  if (take.format == core::io::Format::AsfAmc) fmt::print("skeleton:  {}\n", take.skeletonPath);
  fmt::print("format:    {} ({})\n", core::choiceName(take.format),
             core::choiceRow(take.format).help);
  fmt::print("joints:    {} ({} end sites)\n", s.jointCount(), s.endSiteCount());
  fmt::print("frames:    {} (0-based: 0..{})\n", m.frameCount(), m.frameCount() - 1);
  fmt::print("fps:       {:.4g} (frame time {:.7g} s)\n", m.fps(), m.frameTime());
  fmt::print("duration:  {:.3f} s\n", m.duration());
  fmt::print("channels:  {}\n", s.channelCount());
  fmt::print("units:     length {} = {:.6g} m per unit; angles in {}\n", s.lengthUnit().description,
             s.lengthUnit().metresPerUnit,
             s.angleUnit() == core::AngleUnit::Degrees ? "degrees" : "radians");
  fmt::print("hierarchy:\n");
  std::vector<int> depth(s.jointCount(), 0);
  for (int j = 0; j < s.jointCount(); ++j) {
    if (s.parent(j) >= 0) depth[j] = depth[s.parent(j)] + 1;
    fmt::print("  {:{}}{}  [{}]{}\n", "", 2 * depth[j], s.name(j), channelList(s.joint(j)),
               s.joint(j).endSite ? " + end site" : "");
  }
}

// The format registry: what trajex reads and writes.
void printFormats() {
  fmt::print("readers (chosen by extension, else by the file's first bytes):\n");
  for (const core::io::ReaderRow& r : core::io::kReaders)
    fmt::print("  {:<14} {:<6} {}\n", r.name, r.extension, r.help);
  fmt::print("writers (chosen by the output's extension):\n");
  for (const core::io::WriterRow& w : core::io::kWriters)
    fmt::print("  {:<14} {:<6} {}\n", w.name, w.extension, w.help);
}

nlohmann::json formatsJson() {
  nlohmann::json readers = nlohmann::json::array(), writers = nlohmann::json::array();
  for (const core::io::ReaderRow& r : core::io::kReaders)
    readers.push_back({{"name", r.name}, {"extension", r.extension}, {"description", r.help}});
  for (const core::io::WriterRow& w : core::io::kWriters)
    writers.push_back({{"name", w.name}, {"extension", w.extension}, {"description", w.help}});
  return {{"readers", readers}, {"writers", writers}};
}

}  // namespace

Action addInfoCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "info", "Joints, frames, frame rate, duration, channels and units of a take");
  auto options = std::make_shared<ops::LoadRequest>();
  auto json = std::make_shared<bool>(false);
  auto formats = std::make_shared<bool>(false);
  addTakeOptions(*cmd, *options);
  // FILE is not needed to list the formats.
  cmd->get_option("FILE")->required(false);
  cmd->add_flag("--formats", *formats, "List the formats trajex reads and writes");
  cmd->add_flag("--json", *json, "Print JSON instead of text");
  return [options, json, formats] {
    if (*formats) {
      if (*json)
        fmt::print("{}", ops::dump(formatsJson()));
      else
        printFormats();
      return 0;
    }
    if (options->file.empty()) throw core::InputError("info", 0, "give a take FILE (or --formats)");
    // What info prints needs the skeleton, the timing and the channels, none of the rotations.
    ops::LoadRequest request = *options;
    request.decoding = core::Decoding::ChannelsOnly;
    const core::io::Take take = ops::load(request);
    if (*json)
      fmt::print("{}", ops::dump(infoJson(take)));
    else
      printText(take);
    return 0;
  };
}

}  // namespace trajex::cli
