#include "trajex/ops/retarget.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "trajex/core/error.h"
#include "trajex/core/io/asf_amc.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/io/formats.h"
#include "trajex/core/io/text_file.h"
#include "trajex/scene/json_text.h"

namespace trajex::ops {

namespace {

// {"source joint": "target joint", ...}
std::vector<std::pair<std::string, std::string>> readJointMap(const std::string& path) {
  const std::string text = core::io::readTextFile(path, core::io::kMaxSidecarBytes, "a joint map");
  const nlohmann::json j = scene::parseJsonText(text, path);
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

core::Skeleton readSkeletonFile(const std::string& path) {
  const std::string ext = core::io::extensionOf(path);
  if (ext == ".asf") return core::io::readAsf(path);
  if (ext == ".bvh") return core::io::readBvh(path).skeleton;
  throw core::InputError(
      "--to", 0, "expected 'child' or a skeleton file (.bvh or .asf), found '" + path + "'");
}

}  // namespace

core::BodyProportions childProportions(double age, double height) {
  // 0 means "not given"; any other value is checked, so a negative or NaN age names --age.
  if ((age != 0) == (height != 0))
    throw core::InputError("--to child", 0, "give the child's --age or --height (one of them)");
  if (age != 0) {
    if (!(age >= 2 && age <= 99))
      throw core::InputError("--age", 0, "expected an age from 2 to 99 years");
    return core::childProportions(age);
  }
  if (!(height >= 0.865 && height <= 1.768))
    throw core::InputError("--height", 0, "expected a stature from 0.865 to 1.768 m");
  return core::childProportionsForStature(height);
}

RetargetResult retarget(const core::io::Take& take, const RetargetRequest& request) {
  if (request.velocityRatio < 0 || !std::isfinite(request.velocityRatio))
    throw core::InputError("--velocity-ratio", 0, "expected a positive number");
  if (request.sourceHeight < 0 || !std::isfinite(request.sourceHeight))
    throw core::InputError("--source-height", 0, "expected a positive number of metres");
  core::RetargetOptions options;
  options.method = request.method;
  options.velocityRatio = request.velocityRatio;
  options.sourceStatureMetres = request.sourceHeight;
  if (request.previewFrames) options.solveOnly = {*request.previewFrames};
  RetargetResult out;
  out.report.file = take.motionPath;
  out.report.method = request.method;
  if (request.toSkeleton()) {
    const core::Skeleton target = readSkeletonFile(request.skeletonFile);
    const auto map = request.mapFile.empty() ? std::vector<std::pair<std::string, std::string>>{}
                                             : readJointMap(request.mapFile);
    core::SkeletonRetargetResult r;
    try {
      r = core::retargetToSkeleton(take.skeleton, take.motion, target, map, options);
    } catch (const core::InputError& e) {
      throw e.within(request.skeletonFile);
    }
    out.skeleton = std::move(r.skeleton);
    out.motion = std::move(r.motion);
    out.report.toChild = false;
    out.report.targetSkeleton = request.skeletonFile;
    out.report.skeleton = r.report;
    out.report.metresPerUnit = out.skeleton.lengthUnit().metresPerUnit;
    return out;
  }
  if (!request.mapFile.empty())
    throw core::InputError("--map", 0, "a joint map is for retargeting onto a skeleton file");
  const core::BodyProportions child = childProportions(request.age, request.height);
  core::RetargetResult r;
  try {
    r = core::retargetToProportions(take.skeleton, take.motion, child, options);
  } catch (const core::InputError& e) {
    throw e.within(take.motionPath);
  }
  out.skeleton = std::move(r.skeleton);
  out.motion = std::move(r.motion);
  out.report.childAge = child.ageYears;
  out.report.child = r.report;
  out.report.metresPerUnit = out.skeleton.lengthUnit().metresPerUnit;
  return out;
}

}  // namespace trajex::ops
