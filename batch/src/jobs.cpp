// Which takes a batch runs: a folder tree or a manifest.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "trajex/batch/batch.h"
#include "trajex/core/error.h"
#include "trajex/core/io/formats.h"
#include "trajex/core/io/text_file.h"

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
  std::istringstream in(core::io::readTextFile(path, core::io::kMaxSidecarBytes, "a manifest"));
  const fs::path base = fs::path(path).parent_path();
  std::vector<Job> jobs;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    line = line.substr(first, line.find_last_not_of(" \t") - first + 1);
    // A line is the take's whole path, spaces and all, optionally followed by its skeleton: the
    // last field when it names an .asf and what stands before it names a take.
    std::vector<std::string> tokens{line};
    const auto gap = line.find_last_of(" \t");
    if (gap != std::string::npos && core::io::extensionOf(line.substr(gap + 1)) == ".asf") {
      const std::string head = line.substr(0, line.find_last_not_of(" \t", gap) + 1);
      if (isTake(head)) tokens = {head, line.substr(gap + 1)};
    }
    if (!isTake(tokens[0]))
      throw core::InputError(path, number,
                             "expected `TAKE [SKELETON.asf]` with a take (" +
                                 core::io::takeFilePatterns() + "), found '" + line + "'");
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
  // A take listed twice runs once (and must not be told apart from itself below).
  std::set<std::pair<std::string, std::string>> listed;
  std::erase_if(jobs, [&](const Job& j) {
    std::error_code ec;
    return !listed
                .emplace(fs::weakly_canonical(j.input, ec).string(),
                         j.skeleton.empty() ? "" : fs::weakly_canonical(j.skeleton, ec).string())
                .second;
  });
  disambiguate(jobs);
  return jobs;
}

namespace {
// The path as it will be, resolved through the links that exist (for comparisons).
fs::path resolved(const std::string& path) {
  std::error_code ec;
  return fs::weakly_canonical(fs::absolute(path, ec), ec);
}
bool inside(const fs::path& child, const fs::path& parent) {
  auto c = child.begin(), p = parent.begin();
  for (; p != parent.end() && !p->empty(); ++p, ++c)
    if (c == child.end() || *c != *p) return false;
  return true;
}
}  // namespace

void checkJobs(std::vector<Job>& jobs, const OpOptions& options, const std::string& outDir,
               const std::string& inputRoot) {
  const fs::path out = resolved(outDir);
  if (!inputRoot.empty()) {
    const fs::path in = resolved(inputRoot);
    if (inside(out, in))
      throw core::InputError("--output", 0,
                             "'" + outDir + "' is " + (out == in ? "" : "inside ") +
                                 "the input folder " + inputRoot +
                                 "; outputs go to a folder of their own");
  }
  std::set<std::pair<fs::path, fs::path>> seen;
  std::erase_if(jobs, [&](const Job& j) {
    return !seen.emplace(resolved(j.input), j.skeleton.empty() ? fs::path() : resolved(j.skeleton))
                .second;
  });
  std::map<fs::path, std::string> writers;  // output → take that writes it
  for (const char* reserved : {"summary.csv", "summary.json"})
    writers.emplace(out / reserved, std::string("the batch summary"));
  std::set<fs::path> inputs;
  for (const Job& j : jobs) {
    inputs.insert(resolved(j.input));
    if (!j.skeleton.empty()) inputs.insert(resolved(j.skeleton));
  }
  for (const Job& j : jobs) {
    std::vector<std::string> paths = outputPaths(j, options, outDir);
    paths.push_back(recordPath(j, outDir));
    for (const std::string& p : paths) {
      const fs::path r = resolved(p);
      if (inputs.count(r))
        throw core::InputError(j.input, j.line,
                               "its output " + p + " is one of the inputs; choose another -o");
      const auto [it, fresh] = writers.emplace(r, j.input);
      if (!fresh)
        throw core::InputError(
            j.input, j.line,
            "its output " + p + " is also written by " + it->second + "; rename one of the takes");
    }
  }
}

bool launchedWithSeveralRanks() {
  // OpenMPI's mpirun, then PMI launchers such as Slurm's srun.
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "SLURM_NTASKS"})
    if (const char* v = std::getenv(name); v && std::atoi(v) > 1) return true;
  return false;
}

}  // namespace trajex::batch
