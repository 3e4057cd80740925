#include "trajex/core/io/reader.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "text.h"
#include "trajex/core/joint_names.h"

namespace trajex::core::io {

namespace fs = std::filesystem;

namespace {

std::string head(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string h(4096, '\0');
  in.read(h.data(), static_cast<std::streamsize>(h.size()));
  h.resize(static_cast<std::size_t>(in.gcount()));
  return h;
}

}  // namespace

std::string extensionOf(const std::string& path) {
  return foldCase(fs::path(path).extension().string());
}

const ReaderRow* readerForExtension(const std::string& path) {
  const std::string ext = extensionOf(path);
  for (const ReaderRow& r : kReaders)
    if (r.extension == ext) return &r;
  return nullptr;
}

bool isTakeFile(const std::string& path) {
  return readerForExtension(path) != nullptr;
}

std::string takeFilePatterns() {
  std::string out;
  for (const ReaderRow& r : kReaders) out.append(out.empty() ? "*" : " *").append(r.extension);
  return out;
}

std::string extensionsOf(OutputKind kind) {
  std::vector<std::string> exts;
  for (const WriterRow& w : kWriters)
    if (w.kind == kind) exts.emplace_back(w.extension);
  return joinChoices(exts);
}

const WriterRow& writerFor(const std::string& path, OutputKind kind, const std::string& option) {
  const std::string ext = extensionOf(path);
  for (const WriterRow& w : kWriters)
    if (w.kind == kind && w.extension == ext) return w;
  throw InputError(
      option, 0,
      "'" + path + "': trajex writes this output as " + extensionsOf(kind) +
          (ext.empty() ? std::string(", and the name has no extension") : ", not as " + ext));
}

bool sniffBvh(std::string_view h) {
  return looksLikeBvh(h);
}
bool sniffAmc(std::string_view h) {
  return !looksLikeBvh(h) && looksLikeAmc(h);
}

Take readBvhTake(const std::string& path, const ReadOptions& options) {
  if (!options.skeletonPath.empty())
    throw InputError(path, 0, "--skeleton is for AMC files; a BVH file has its own skeleton");
  return readBvh(path, options.decoding);
}

Take readAmcTake(const std::string& path, const ReadOptions& options) {
  const std::string asf =
      options.skeletonPath.empty() ? findSkeletonFor(path) : options.skeletonPath;
  return readAsfAmc(asf, path, options.amcFps, options.decoding);
}

std::string findSkeletonFor(const std::string& amcPath) {
  fs::path folder = fs::path(amcPath).parent_path();
  if (folder.empty()) folder = ".";
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file()) continue;
    if (extensionOf(entry.path().string()) == ".asf") found.push_back(entry.path().string());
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
    throw InputError(path, 0, "is a folder, expected a take (" + takeFilePatterns() + ")");
  if (extensionOf(path) == ".asf")
    throw InputError(path, 0,
                     "an ASF file holds only a skeleton; open its AMC motion file "
                     "(with --skeleton " +
                         path + ")");
  const ReaderRow* reader = readerForExtension(path);
  if (!reader) {
    const std::string h = head(path);
    for (const ReaderRow& r : kReaders)
      if (r.sniff(h)) {
        reader = &r;
        break;
      }
  }
  if (!reader)
    throw InputError(
        path, 0,
        "unknown format: expected a take (" + takeFilePatterns() + "; an .amc with its .asf)");
  return reader->read(path, options);
}

}  // namespace trajex::core::io
