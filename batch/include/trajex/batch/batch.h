#pragma once

// Batch processing of motion libraries: the list of takes (a folder tree or a manifest), one
// operation run per take with its outputs mirrored under an output folder and written
// atomically, a record beside each output (content hash of the input and the options) so a
// resumed run redoes only what is missing or stale, and a summary of every take.
//
// Runs on one machine with TBB (takes in parallel, one take in memory per worker) or, under
// mpirun, across ranks (mpi_runner.h): either way a take's outputs depend only on the take and
// the options, so both give identical files.

#include <cmath>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "trajex/core/choices.h"
#include "trajex/core/log_kernel.h"
#include "trajex/core/output_units.h"
#include "trajex/core/retarget.h"
#include "trajex/segmentation/segment_take.h"

namespace trajex::batch {

struct Job {
  std::string input;     // the take: .bvh or .amc
  std::string skeleton;  // the .asf of an AMC take (empty: the one beside it)
  std::string relative;  // its path under the output folder, without extension
  int line = 0;          // manifest line, for errors (0 from a folder)
};

// Every .bvh and .amc under `dir`, sorted by path. Throws core::InputError when it is no folder.
std::vector<Job> discoverJobs(const std::string& dir);
// One take per line: `PATH [SKELETON.asf]`, relative to the manifest's folder; blank lines and
// `#` comments skipped. Throws core::InputError naming the line for a malformed one.
std::vector<Job> readManifest(const std::string& path);

enum class Op { Positions, Exaggerate, Retarget, Segment, Render };
struct OpRow {
  Op value;
  std::string_view name;
  std::string_view help;
  std::string_view extension;  // of its output beside each take's record (takes: the default)
};
inline constexpr OpRow kOps[] = {
    {Op::Positions, "positions", "world joint positions as CSV", ".csv"},
    {Op::Exaggerate, "exaggerate", "cartoon filter, then IK (BVH, or glTF: --take-format)", ".bvh"},
    {Op::Retarget, "retarget", "retarget to a child (BVH, or glTF: --take-format)", ".bvh"},
    {Op::Segment, "segment", "cut into segments (CSV)", ".segments.csv"},
    {Op::Render, "render", "one frame as a PNG", ".png"},
};

// The options of every operation; each uses its own.
struct OpOptions {
  Op op = Op::Positions;
  double fps = 120;  // of AMC takes
  // exaggerate and retarget: the extension of the take they write, naming its writer (.bvh,
  // .glb or .gltf: the writers of core::io::OutputKind::Take)
  std::string takeExtension = ".bvh";
  // positions, exaggerate, retarget: the length unit of the CSV or BVH written
  core::OutputUnits units = core::OutputUnits::File;
  // exaggerate
  core::Sigma sigma{0.1, core::SigmaUnit::Seconds};
  double amount = std::numeric_limits<double>::quiet_NaN();  // default σ²
  bool keepFeet = true;
  int ikThreads = 1;
  // retarget
  double age = 6, height = 0;
  core::RetargetMethod method = core::RetargetMethod::Sync;
  // segment
  segmentation::SegmentMethod segmentMethod = segmentation::SegmentMethod::Log;
  std::string labels;  // label CSV like cmu86_segments.csv: F1 for takes named as its trials
  double toleranceS = 1.0;
  // render
  int frame = -1;  // −1: the middle frame
  std::string size = "640x360";
};
// The options that decide an operation's outputs, as one line (recorded and hashed).
std::string canonicalOptions(const OpOptions& options);

struct TakeResult {
  std::string take;  // Job::relative
  bool ok = false;
  bool reused = false;  // outputs kept from an earlier run (--resume)
  std::string error;
  int frames = 0;
  double durationS = 0;                                 // of the take
  double elapsedS = 0;                                  // to process it
  std::vector<std::pair<std::string, double>> figures;  // the operation's key numbers
};

// Output files of a job under `outDir`, the first being the main one; the record is
// `<relative>.trajex.json`.
std::vector<std::string> outputPaths(const Job& job, const OpOptions& options,
                                     const std::string& outDir);
std::string recordPath(const Job& job, const std::string& outDir);

// Runs one take: loads it, runs the operation, writes its outputs and record. Never throws for a
// bad take: the error is in the result. With `resume`, a take whose record matches the input's
// content and the options and whose outputs exist is not redone.
TakeResult runTake(const Job& job, const OpOptions& options, const std::string& outDir,
                   bool resume);

// SHA-256 of a file's bytes as hex (OpenSSL).
std::string fileSha256(const std::string& path);

// summary.csv and summary.json under outDir, rows sorted by take.
void writeSummary(const std::string& outDir, const OpOptions& options,
                  std::vector<TakeResult> results);
// A result as one JSON line and back (records and MPI messages).
std::string resultToJson(const TakeResult& result);
TakeResult resultFromJson(const std::string& json);

// Progress on a terminal: done/total, takes per second and ETA on one rewritten stderr line;
// silent when stderr is not a terminal.
class Progress {
 public:
  explicit Progress(int total);
  void done(const TakeResult& result);
  void finish();

 private:
  int total_, done_ = 0, failed_ = 0;
  double start_;
  bool terminal_;
};

// True when this process was started by mpirun/srun with more than one rank (read from the
// launcher's environment, before MPI is initialised; see mpi_runner.h).
bool launchedWithSeveralRanks();

// All jobs on this machine, `threads` takes at a time (TBB).
std::vector<TakeResult> runLocal(const std::vector<Job>& jobs, const OpOptions& options,
                                 const std::string& outDir, bool resume, int threads);

// Before any take runs: the same take listed twice runs once; no two takes write one file, none
// writes summary.csv or summary.json, no output is an input, and the output folder is neither
// the input folder (`inputRoot`, empty for a manifest) nor inside it. InputError otherwise.
void checkJobs(std::vector<Job>& jobs, const OpOptions& options, const std::string& outDir,
               const std::string& inputRoot);

// Every option checked once, before any take runs: an InputError naming the option.
void validateOptions(const OpOptions& options);

}  // namespace trajex::batch

namespace trajex::core {
template <>
struct Choices<batch::Op> {
  static constexpr std::string_view what = "batch operation";
  static std::span<const batch::OpRow> rows() { return batch::kOps; }
};
}  // namespace trajex::core
