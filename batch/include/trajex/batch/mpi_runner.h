#pragma once

// Running a batch across machines with MPI (OpenMPI from Debian): under
// `mpirun -np N trajex batch …`, rank 0 hands out one take at a time to whichever rank asks
// (so one slow take holds up nobody else's share), ranks 1..N−1 process them and write their
// outputs to the shared output folder, and rank 0 collects every result for the summary. A
// rank that dies takes its take in flight with it; `--resume` redoes it.

#include <vector>

#include "trajex/batch/batch.h"

namespace trajex::batch {

struct MpiOutcome {
  bool root = true;
  int ranks = 1;
  std::vector<TakeResult> results;  // on rank 0
};
// Initialises MPI, runs the jobs across ranks and finalises MPI. Each rank holds one take at a
// time; options.ikThreads is its thread count for the work inside that take.
MpiOutcome runMpi(const std::vector<Job>& jobs, const OpOptions& options, const std::string& outDir,
                  bool resume);

}  // namespace trajex::batch
