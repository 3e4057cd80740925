// Which takes a batch runs: a folder tree or a manifest.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "trajex/batch/batch.h"
#include "trajex/core/error.h"
#include "trajex/core/io/formats.h"

namespace trajex::batch {

namespace fs = std::filesystem;

namespace {

bool isTake(const fs::path& p) {
  return core::io::isTakeFile(p.string());
}

// Output paths drop the extension (walk.bvh → walk.csv); two takes that would then collide
// (walk.bvh and walk.amc side by side) keep theirs.
void disambiguate(std::vector<Job>& jobs) {
  std::map<std::string, int> seen;
  for (const Job& j : jobs) ++seen[j.relative];
  for (Job& j : jobs)
    if (seen[j.relative] > 1) {
      // (append, not operator+: GCC 12 warns falsely on concatenated temporaries)
      const std::string ext = core::io::extensionOf(j.input);
      j.relative.append("_").append(ext, 1, std::string::npos);
    }
}

}  // namespace

std::vector<Job> discoverJobs(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw core::InputError(dir, 0, "expected a folder of takes");
  std::vector<Job> jobs;
  for (auto it =
           fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file(ec) || !isTake(it->path())) continue;
    Job job;
    job.input = it->path().string();
    job.relative = it->path().lexically_relative(dir).replace_extension().generic_string();
    jobs.push_back(std::move(job));
  }
  if (ec) throw core::InputError(dir, 0, "cannot list the folder: " + ec.message());
  std::sort(jobs.begin(), jobs.end(), [](const Job& a, const Job& b) { return a.input < b.input; });
  disambiguate(jobs);
  return jobs;
}

std::vector<Job> readManifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw core::InputError(path, 0, "cannot open the manifest");
  const fs::path base = fs::path(path).parent_path();
  std::vector<Job> jobs;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::vector<std::string> tokens;
    for (std::string t; fields >> t;) tokens.push_back(t);
    if (tokens.empty()) continue;
    if (tokens.size() > 2)
      throw core::InputError(
          path, number,
          "expected `TAKE [SKELETON.asf]`, found " + std::to_string(tokens.size()) + " fields");
    if (!isTake(tokens[0]))
      throw core::InputError(
          path, number,
          "expected a take (" + core::io::takeFilePatterns() + "), found '" + tokens[0] + "'");
    if (tokens.size() == 2 && core::io::extensionOf(tokens[1]) != ".asf")
      throw core::InputError(path, number, "expected an .asf skeleton, found '" + tokens[1] + "'");
    auto resolve = [&](const std::string& t) {
      const fs::path p(t);
      return (p.is_absolute() ? p : base / p).lexically_normal();
    };
    Job job;
    const fs::path take = resolve(tokens[0]);
    job.input = take.string();
    if (tokens.size() == 2) job.skeleton = resolve(tokens[1]).string();
    // Mirror the manifest's own layout; takes outside its folder go by their last two parts.
    fs::path relative = take.lexically_relative(base.empty() ? fs::path(".") : base);
    if (relative.empty() || *relative.begin() == "..")
      relative = take.parent_path().filename() / take.filename();
    job.relative = relative.replace_extension().generic_string();
    job.line = number;
    jobs.push_back(std::move(job));
  }
  if (jobs.empty()) throw core::InputError(path, 0, "the manifest lists no takes");
  disambiguate(jobs);
  return jobs;
}

}  // namespace trajex::batch
