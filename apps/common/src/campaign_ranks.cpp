#include "gpcddp/apps/campaign_ranks.hpp"

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

#include "gpcddp/apps/experiment.hpp"
#include "gpcddp/apps/stop_signals.hpp"
#include "gpcddp/apps/usage_error.hpp"

#ifdef GPCDDP_HAVE_MPI
#include "gpcddp/montecarlo/mpi_scheduler.hpp"
#endif

namespace gpcddp::apps {

#ifdef GPCDDP_HAVE_MPI
struct CampaignRanks::Session {
  Session(int* argc, char*** argv) : mpi(argc, argv) {}
  montecarlo::MpiSession mpi;
};

CampaignRanks::CampaignRanks(int* argc, char*** argv)
    : session_(std::make_unique<Session>(argc, argv)) {}
CampaignRanks::~CampaignRanks() = default;
int CampaignRanks::rank() const {
  return session_->mpi.rank();
}
int CampaignRanks::size() const {
  return session_->mpi.size();
}
std::unique_ptr<montecarlo::RealizationScheduler> CampaignRanks::scheduler(
    int realizations, std::atomic<int>* stop) const {
  if (session_->mpi.size() <= 1) return nullptr;
  return std::make_unique<montecarlo::MpiScheduler>(
      session_->mpi, montecarlo::MpiScheduler::unitFor(realizations, session_->mpi.size()), stop);
}
int CampaignRanks::maxStopOverRanks(int local) const {
  return session_->mpi.maxOverRanks(local);
}
void CampaignRanks::abandon(int status, const std::string& message) const {
  if (session_->mpi.size() <= 1) return;
  if (session_->mpi.rank() != 0) {
    std::this_thread::sleep_for(std::chrono::seconds(3));
    if (!message.empty()) std::cerr << message << "\n";
  }
  session_->mpi.abortAll(status);
}
#else
struct CampaignRanks::Session {};

// Several copies of a program built without MPI would each run the whole campaign and write the
// same file: refused.
CampaignRanks::CampaignRanks(int*, char***) {
  for (const char* size : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(size); v != nullptr && std::atoi(v) > 1)
      throw UsageError(std::string("started as one of ") + v +
                       " MPI ranks, but built without MPI (GPCDDP_WITH_MPI=OFF): run it alone, "
                       "or build with MPI");
}
CampaignRanks::~CampaignRanks() = default;
int CampaignRanks::rank() const {
  return 0;
}
int CampaignRanks::size() const {
  return 1;
}
std::unique_ptr<montecarlo::RealizationScheduler> CampaignRanks::scheduler(
    int, std::atomic<int>*) const {
  return nullptr;
}
int CampaignRanks::maxStopOverRanks(int local) const {
  return local;
}
void CampaignRanks::abandon(int, const std::string&) const {}
#endif

void CampaignRanks::stopIfAnyRankStopped(std::atomic<int>& stop) const {
  if (const int signal = maxStopOverRanks(stop.load()); signal != 0) {
    int expected = 0;
    stop.compare_exchange_strong(expected, signal);
    throw Interrupted("interrupted");
  }
}

int runCampaignProgram(const std::string& program, int* argc, char*** argv,
                       const std::function<int(const CampaignRanks&)>& body) {
  std::unique_ptr<CampaignRanks> ranks;
  std::string rankError;  // a usage error found on a rank other than 0
  const int status = runGuarded(program, [&] {
    ranks = std::make_unique<CampaignRanks>(argc, argv);
    try {
      return body(*ranks);
    } catch (const Interrupted&) {
      const int signal = installStopSignals().load();
      if (ranks->owner())
        std::cerr << program << ": interrupted (" << stopSignalName(signal)
                  << "): stopped, no output written\n";
      return 128 + signal;
    } catch (const UsageError& e) {
      if (ranks->owner()) throw;
      // Every rank usually finds the same, and rank 0 says it; said here only if this rank
      // alone found it (then rank 0 is still running when abandon() gets to it).
      rankError =
          program + ": error (rank " + std::to_string(ranks->rank()) + "): " + printable(e.what());
      return kUsageExitCode;
    }
  });
  // A rank leaving with a failure must not leave the others waiting for it (a stdout failure
  // comes after the last exchange: nobody waits).
  if (status != 0 && status != kStdoutFailedExitCode && ranks) ranks->abandon(status, rankError);
  return status;
}

}  // namespace gpcddp::apps
