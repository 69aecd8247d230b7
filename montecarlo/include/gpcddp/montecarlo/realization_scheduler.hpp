#pragma once
// Who simulates which realizations of a campaign, and where their results go. A campaign
// simulates realizations 0..R-1 in chunks; the owner of the results folds them into its
// statistics in realization order, so the numbers never depend on who simulated what.
// LocalScheduler runs every chunk in this process, one after the other (each chunk in parallel
// on its threads); MpiScheduler (mpi_scheduler.hpp, built with GPCDDP_WITH_MPI) hands chunks to
// MPI ranks as they become free and gathers the results on rank 0.

#include <functional>
#include <stdexcept>
#include <vector>

#include "gpcddp/montecarlo/sample_validation.hpp"

namespace gpcddp::montecarlo {

/// Simulates realizations first .. first + count - 1 on this process (e.g. simulateRange).
using SimulateChunk = std::function<std::vector<Realization>(int first, int count)>;
/// Receives realizations first .. first + chunk.size() - 1, in realization order.
using ConsumeChunk = std::function<void(int first, std::vector<Realization>& chunk)>;

class RealizationScheduler {
 public:
  virtual ~RealizationScheduler() = default;
  /// Runs realizations 0 .. realizations - 1: simulate is called here for the chunks this
  /// process is given, consume on the results' owner only, for every chunk in order.
  /// Realization 0 is always simulated by the owner (a policy may record it). remoteDone
  /// (optional, on the owner) is told how many realizations another process simulated, as they
  /// arrive (a progress bar). Exceptions of simulate and consume propagate (after the other
  /// processes were told to stop).
  virtual void run(int realizations, const SimulateChunk& simulate, const ConsumeChunk& consume,
                   const std::function<void(int)>& remoteDone = {}) = 0;
  /// Whether consume runs in this process (a single process, or MPI rank 0).
  virtual bool ownsResults() const = 0;
};

/// Thrown by a distributed run on every process when a stop signal on one of them ended it
/// (the process's stop flag then holds the signal).
class StoppedByRank : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Every chunk in this process, in order.
class LocalScheduler final : public RealizationScheduler {
 public:
  /// chunk: realizations per chunk, >= 1 (std::invalid_argument otherwise).
  explicit LocalScheduler(int chunk);
  void run(int realizations, const SimulateChunk& simulate, const ConsumeChunk& consume,
           const std::function<void(int)>& remoteDone = {}) override;
  bool ownsResults() const override { return true; }

 private:
  int chunk_;
};

}  // namespace gpcddp::montecarlo
