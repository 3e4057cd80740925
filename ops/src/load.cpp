#include "trajex/ops/load.h"

#include <sys/stat.h>

#include <cmath>
#include <filesystem>

#include "trajex/core/error.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/limits.h"

namespace trajex::ops {

namespace fs = std::filesystem;

core::io::Take load(const LoadRequest& r) {
  if (!std::isfinite(r.fps) || r.fps <= 0 || r.fps > 1e5)
    throw core::InputError("--fps", 0, "expected a frame rate above 0 and at most 100000");
  core::io::ReadOptions read;
  read.skeletonPath = r.skeleton;
  read.amcFps = r.fps;
  core::io::Take take = core::io::readTake(r.file, read);
  core::checkMemory(workingSetBytes(take), "working on " + take.motionPath);
  return take;
}

double workingSetBytes(const core::io::Take& take) {
  constexpr double kTrajectoryCopies = 8;
  const double joints = take.skeleton.jointCount();
  const double perFrame = take.skeleton.channelCount() * sizeof(double) +
                          joints * (sizeof(Eigen::Quaterniond) + sizeof(Eigen::Vector3d)) +
                          joints * kTrajectoryCopies * 3 * sizeof(double);
  return perFrame * take.motion.frameCount();
}

core::Trajectories positions(const core::io::Take& take) {
  return core::jointPositions(take.skeleton, take.motion);
}

std::vector<std::string> jointNames(const core::Skeleton& skeleton) {
  std::vector<std::string> names;
  names.reserve(skeleton.jointCount());
  for (int j = 0; j < skeleton.jointCount(); ++j) names.push_back(skeleton.name(j));
  return names;
}

std::string safeFileName(const std::string& name) {
  std::string out;
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    const bool bad = u < 0x20 || u == 0x7f || c == '/' || c == '\\' || c == ':' || c == '*' ||
                     c == '?' || c == '"' || c == '<' || c == '>' || c == '|';
    out += bad ? '_' : c;
  }
  if (out.empty() || out.front() == '.') out.insert(out.begin(), '_');
  // File names have a length limit; keep the start, which is what people read.
  if (out.size() > 200) out.resize(200);
  return out;
}

std::vector<std::string> inputsOf(const core::io::Take& take) {
  std::vector<std::string> out{take.motionPath};
  if (!take.skeletonPath.empty() && take.skeletonPath != take.motionPath)
    out.push_back(take.skeletonPath);
  return out;
}

namespace {
// Two paths name the same existing file (hard links included).
bool sameFile(const std::string& a, const std::string& b) {
  struct stat sa {
  }, sb{};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}
// Two output paths that will be the same file once written.
bool sameTarget(const std::string& a, const std::string& b) {
  if (sameFile(a, b)) return true;
  std::error_code ec;
  const fs::path pa = fs::weakly_canonical(fs::absolute(a, ec), ec);
  const fs::path pb = fs::weakly_canonical(fs::absolute(b, ec), ec);
  return pa == pb;
}
// /dev/null, /dev/stdout, a terminal: written through whatever the name (AtomicFile).
bool isCharacterDevice(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}
}  // namespace

void checkOutputs(const std::vector<Output>& outputs, const std::vector<std::string>& inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const Output& o = outputs[i];
    if (o.path.empty() || isCharacterDevice(o.path)) continue;
    (void)core::io::writerFor(o.path, o.kind, o.option);
    for (const std::string& input : inputs)
      if (!input.empty() && sameTarget(o.path, input))
        throw core::InputError(
            o.option, 0,
            "'" + o.path + "' is the input " + input + "; refusing to overwrite an input file");
    for (std::size_t k = 0; k < i; ++k)
      if (!outputs[k].path.empty() && !isCharacterDevice(outputs[k].path) &&
          sameTarget(o.path, outputs[k].path))
        throw core::InputError(o.option, 0,
                               "'" + o.path + "' is also the output of " + outputs[k].option +
                                   "; give each output its own file");
  }
}

}  // namespace trajex::ops
