#pragma once
// The processes of a program run: one, or the MPI ranks of mpirun / srun when built with
// GPCDDP_WITH_MPI (montecarlo/mpi_scheduler.hpp). Rank 0 owns the results: it writes the output
// file and prints; every rank simulates realizations.

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "gpcddp/montecarlo/realization_scheduler.hpp"

namespace gpcddp::apps {

class CampaignRanks {
 public:
  /// Joins MPI when launched by an MPI launcher (and built with MPI); call first in main.
  CampaignRanks(int* argc, char*** argv);
  ~CampaignRanks();
  CampaignRanks(const CampaignRanks&) = delete;
  CampaignRanks& operator=(const CampaignRanks&) = delete;

  int rank() const;
  int size() const;
  bool owner() const { return rank() == 0; }
  /// The scheduler of a campaign of R realizations over the ranks; null for one process (the
  /// default LocalScheduler of runExperiment). stop: the process's stop flag.
  std::unique_ptr<montecarlo::RealizationScheduler> scheduler(int realizations,
                                                              std::atomic<int>* stop) const;
  /// The largest stop flag over the ranks (every rank calls it): a signal that reached any rank
  /// after its last realization still stops them all before the output is written. Non-zero:
  /// sets `stop` here (if still 0) and throws Interrupted.
  void stopIfAnyRankStopped(std::atomic<int>& stop) const;
  /// For a rank that ends with a non-zero status while others may still wait for it (a stop or an
  /// error outside a campaign's coordinated stop): with several ranks, ends the job with that
  /// status (MPI_Abort; ranks other than 0 first wait 3 s, so that rank 0 can remove its
  /// temporary file in a coordinated stop, then print `message` if not empty). One process: no-op.
  void abandon(int status, const std::string& message = {}) const;

 private:
  int maxStopOverRanks(int local) const;
  struct Session;  // the MPI session where built with MPI (campaign_ranks.cpp)
  std::unique_ptr<Session> session_;
};

/// The main of a program whose campaigns may run over MPI ranks: joins the ranks, runs body under
/// runGuarded, turns Interrupted into 128 + the signal (rank 0 says so) and a usage error found
/// only on another rank into its exit status, and abandons the job (CampaignRanks::abandon) when
/// a rank ends with a non-zero status.
int runCampaignProgram(const std::string& program, int* argc, char*** argv,
                       const std::function<int(const CampaignRanks&)>& body);

}  // namespace gpcddp::apps
