#include "trajex/core/io/reader.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "text.h"

namespace trajex::core::io {

namespace fs = std::filesystem;

namespace {

std::string extensionOf(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string head(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string h(4096, '\0');
  in.read(h.data(), static_cast<std::streamsize>(h.size()));
  h.resize(static_cast<std::size_t>(in.gcount()));
  return h;
}

}  // namespace

std::string findSkeletonFor(const std::string& amcPath) {
  fs::path folder = fs::path(amcPath).parent_path();
  if (folder.empty()) folder = ".";
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file()) continue;
    std::string ext = extensionOf(entry.path().string());
    if (ext == ".asf") found.push_back(entry.path().string());
  }
  std::sort(found.begin(), found.end());
  if (found.size() == 1) return found.front();
  if (found.empty())
    throw InputError(amcPath, 0,
                     "an AMC file needs its skeleton: no .asf file in " + folder.string() +
                         "; give one with --skeleton");
  std::string list;
  for (const auto& f : found) list += (list.empty() ? "" : ", ") + f;
  throw InputError(amcPath, 0,
                   "several .asf files beside the AMC (" + list + "); choose one with --skeleton");
}

Take readTake(const std::string& path, const ReadOptions& options) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, 0, "no such file");
  if (fs::is_directory(path, ec))
    throw InputError(path, 0, "is a folder, expected a BVH or AMC file");
  const std::string ext = extensionOf(path);
  bool bvh = ext == ".bvh";
  bool amc = ext == ".amc";
  if (ext == ".asf")
    throw InputError(path, 0,
                     "an ASF file holds only a skeleton; open its AMC motion file "
                     "(with --skeleton " +
                         path + ")");
  if (!bvh && !amc) {
    const std::string h = head(path);
    bvh = looksLikeBvh(h);
    amc = !bvh && looksLikeAmc(h);
  }
  if (bvh) {
    if (!options.skeletonPath.empty())
      throw InputError(path, 0, "--skeleton is for AMC files; a BVH file has its own skeleton");
    return readBvh(path);
  }
  if (amc) {
    const std::string asf =
        options.skeletonPath.empty() ? findSkeletonFor(path) : options.skeletonPath;
    return readAsfAmc(asf, path, options.amcFps);
  }
  throw InputError(path, 0, "unknown format: expected a .bvh file or an .amc file with its .asf");
}

}  // namespace trajex::core::io
