#pragma once
// Campaigns over MPI ranks (target gpcddp::montecarlo_mpi, built with GPCDDP_WITH_MPI).
//
// MpiSession initializes MPI when the program was started by an MPI launcher (mpirun, mpiexec,
// srun: their environment variables say so) and finalizes it at the end; started alone the
// program runs as one process without touching MPI.
//
// MpiScheduler distributes a campaign's realizations: rank 0 owns the results and every rank,
// rank 0 included, simulates work units of a few realizations on its threads, taking the next
// unit as soon as it is free (closed-loop realizations differ in cost). Rank 0 serves the
// requests from a thread of its own and folds the units into its statistics in realization
// order, so a run gives the same numbers for any number of ranks (each realization's random
// streams depend only on the seed and its index). Rank 0 takes unit 0 itself, so realization 0
// (which a policy may record) runs there.
//
// Stops: a stop flag set on any rank (a signal) stops every rank: the rank tells rank 0, which
// answers every further request with the stop; each rank finishes its current unit and throws
// from run() (the caller's Interrupted path removes its temporary output), rank 0 once every
// rank has stopped. A failure (an exception) on any rank stops the others the same way and is
// rethrown on rank 0 with that rank's message.

#include <atomic>
#include <memory>

#include "gpcddp/montecarlo/realization_scheduler.hpp"

namespace gpcddp::montecarlo {

class MpiSession {
 public:
  /// Calls MPI_Init_thread (MPI_THREAD_SERIALIZED) when launched by mpirun / mpiexec / srun
  /// (OMPI_COMM_WORLD_SIZE, PMIX_RANK, PMI_SIZE or PMI_RANK set) and MPI is not initialized yet.
  /// Throws std::runtime_error if the MPI library cannot give that thread level.
  MpiSession(int* argc, char*** argv);
  ~MpiSession();  ///< MPI_Finalize, if this session initialized MPI
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const { return active_; }
  int rank() const { return rank_; }  ///< 0 without MPI
  int size() const { return size_; }  ///< 1 without MPI
  /// The largest of every rank's value (a collective call; the value itself without MPI).
  int maxOverRanks(int value) const;
  /// Ends every rank's process with `code` (MPI_Abort): for a rank that leaves while the others
  /// may still wait for it. Does not return when MPI is active.
  void abortAll(int code) const;

 private:
  bool active_ = false, initializedHere_ = false;
  int rank_ = 0, size_ = 1;
};

class MpiScheduler final : public RealizationScheduler {
 public:
  /// Over MPI_COMM_WORLD of an active session. unit: realizations per work unit (>= 1). stop:
  /// the process's stop flag, polled (0: go on; a signal number: stop) and set when another
  /// rank stops; the caller's simulate should throw when it becomes non-zero. Throws
  /// std::invalid_argument for an inactive session or unit < 1.
  MpiScheduler(const MpiSession& session, int unit, std::atomic<int>* stop);
  ~MpiScheduler() override;

  /// As RealizationScheduler::run, on every rank together (a collective call: every rank calls
  /// it with the same realizations). Throws StoppedByRank where a stop ended the run before all
  /// realizations were simulated (every rank; the stop flag then holds the signal), and
  /// std::runtime_error naming the rank where a rank failed.
  void run(int realizations, const SimulateChunk& simulate, const ConsumeChunk& consume,
           const std::function<void(int)>& remoteDone = {}) override;
  bool ownsResults() const override { return rank_ == 0; }

  /// Realizations per work unit for a campaign of R realizations over K ranks: small enough for
  /// a balanced load and a prompt stop (about 8 units per rank, at most 32 realizations each).
  static int unitFor(int realizations, int ranks);

 private:
  struct Coordinator;
  void runOwner(int realizations, const SimulateChunk& simulate, const ConsumeChunk& consume,
                const std::function<void(int)>& remoteDone);
  void runWorker(int realizations, const SimulateChunk& simulate);
  int rank_, size_, unit_;
  int runs_ = 0;  ///< this run's number in the process (alike on every rank): tags its messages
  std::atomic<int>* stop_;
};

}  // namespace gpcddp::montecarlo
