#include "trajex/ops/load.h"

#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "trajex/core/error.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/io/trajectories_file.h"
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
  read.decoding = r.decoding;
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
// What makes two paths the same file once written: the existing file's device and inode (hard
// links included), else the canonical path (other spellings, links in the folders).
struct FileIdentity {
  std::string canonical;
  dev_t device = 0;
  ino_t inode = 0;
  bool exists = false;
};
FileIdentity identityOf(const std::string& path) {
  FileIdentity id;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    id.exists = true;
    id.device = st.st_dev;
    id.inode = st.st_ino;
  }
  std::error_code ec;
  id.canonical = fs::weakly_canonical(fs::absolute(path, ec), ec).string();
  return id;
}
// /dev/null, /dev/stdout, a terminal: written through whatever the name (AtomicFile).
bool isCharacterDevice(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}
}  // namespace

std::vector<Output> trajectoriesOutputs(const std::string& path, const std::string& option) {
  std::vector<Output> out;
  if (path.empty()) return out;
  for (const std::string& file : core::io::trajectoriesFiles(path))
    out.push_back(
        {file, out.empty() ? core::io::OutputKind::Trajectories : core::io::OutputKind::JointNames,
         out.empty() ? option : option + " (its joint names)"});
  return out;
}

void checkOutputs(const std::vector<Output>& outputs, const std::vector<std::string>& inputs) {
  // Each path is resolved once and looked up in maps, so a scene with thousands of characters
  // is checked in n log n.
  std::map<std::string, std::string> inputByPath;
  std::map<std::pair<dev_t, ino_t>, std::string> inputByFile;
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    const FileIdentity id = identityOf(input);
    inputByPath.emplace(id.canonical, input);
    if (id.exists) inputByFile.emplace(std::make_pair(id.device, id.inode), input);
  }
  std::map<std::string, const Output*> outputByPath;
  std::map<std::pair<dev_t, ino_t>, const Output*> outputByFile;
  for (const Output& o : outputs) {
    if (o.path.empty() || isCharacterDevice(o.path)) continue;
    (void)core::io::writerFor(o.path, o.kind, o.option);
    const FileIdentity id = identityOf(o.path);
    const auto file = std::make_pair(id.device, id.inode);
    const std::string* input = nullptr;
    if (auto it = inputByPath.find(id.canonical); it != inputByPath.end()) input = &it->second;
    if (auto it = inputByFile.find(file); id.exists && it != inputByFile.end()) input = &it->second;
    if (input)
      throw core::InputError(
          o.option, 0,
          "'" + o.path + "' is the input " + *input + "; refusing to overwrite an input file");
    const Output* earlier = nullptr;
    if (auto it = outputByPath.find(id.canonical); it != outputByPath.end()) earlier = it->second;
    if (auto it = outputByFile.find(file); id.exists && it != outputByFile.end())
      earlier = it->second;
    if (earlier)
      throw core::InputError(o.option, 0,
                             "'" + o.path + "' is also the output of " + earlier->option +
                                 "; give each output its own file");
    outputByPath.emplace(id.canonical, &o);
    if (id.exists) outputByFile.emplace(file, &o);
  }
}

}  // namespace trajex::ops
