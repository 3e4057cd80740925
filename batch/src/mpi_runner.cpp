#include "trajex/batch/mpi_runner.h"

#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

namespace trajex::batch {

namespace {
constexpr int kTagReady = 1;  // worker → root: a result (or nothing yet), give me work
constexpr int kTagWork = 2;   // root → worker: a job index, or −1 to stop
}  // namespace

MpiOutcome runMpi(const std::vector<Job>& jobs, const OpOptions& options, const std::string& outDir,
                  bool resume) {
  MPI_Init(nullptr, nullptr);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MpiOutcome outcome;
  outcome.root = rank == 0;
  outcome.ranks = size;
  if (size == 1) {
    outcome.results = runLocal(jobs, options, outDir, resume, options.ikThreads);
    MPI_Finalize();
    return outcome;
  }
  if (rank == 0) {
    outcome.results.resize(jobs.size());
    Progress progress(static_cast<int>(jobs.size()));
    int next = 0, working = size - 1;
    while (working > 0) {
      // Poll gently: a blocking probe spins a core in OpenMPI, and rank 0 often shares a
      // machine with workers.
      MPI_Status status;
      for (int ready = 0;;) {
        MPI_Iprobe(MPI_ANY_SOURCE, kTagReady, MPI_COMM_WORLD, &ready, &status);
        if (ready) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      int length = 0;
      MPI_Get_count(&status, MPI_CHAR, &length);
      std::string message(static_cast<std::size_t>(length), '\0');
      MPI_Recv(message.data(), length, MPI_CHAR, status.MPI_SOURCE, kTagReady, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      if (!message.empty()) {
        // "index json"
        const auto space = message.find(' ');
        const int index = std::stoi(message.substr(0, space));
        outcome.results[static_cast<std::size_t>(index)] =
            resultFromJson(message.substr(space + 1));
        progress.done(outcome.results[static_cast<std::size_t>(index)]);
      }
      int job = next < static_cast<int>(jobs.size()) ? next++ : -1;
      MPI_Send(&job, 1, MPI_INT, status.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
      if (job < 0) --working;
    }
    progress.finish();
  } else {
    std::string message;  // nothing yet
    for (;;) {
      MPI_Send(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, kTagReady,
               MPI_COMM_WORLD);
      int job = -1;
      MPI_Recv(&job, 1, MPI_INT, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (job < 0) break;
      const TakeResult r = runTake(jobs[static_cast<std::size_t>(job)], options, outDir, resume);
      message = std::to_string(job) + " " + resultToJson(r);
    }
  }
  MPI_Finalize();
  return outcome;
}

}  // namespace trajex::batch
