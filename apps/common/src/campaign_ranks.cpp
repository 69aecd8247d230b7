#include "gpcddp/apps/campaign_ranks.hpp"

#ifdef GPCDDP_HAVE_MPI
#include "gpcddp/montecarlo/mpi_scheduler.hpp"
#endif

namespace gpcddp::apps {

#ifdef GPCDDP_HAVE_MPI
CampaignRanks::CampaignRanks(int* argc, char*** argv)
    : session_(std::make_unique<montecarlo::MpiSession>(argc, argv)) {}
CampaignRanks::~CampaignRanks() = default;
int CampaignRanks::rank() const {
  return session_->rank();
}
int CampaignRanks::size() const {
  return session_->size();
}
std::unique_ptr<montecarlo::RealizationScheduler> CampaignRanks::scheduler(
    int realizations, std::atomic<int>* stop) const {
  if (session_->size() <= 1) return nullptr;
  return std::make_unique<montecarlo::MpiScheduler>(
      *session_, montecarlo::MpiScheduler::unitFor(realizations, session_->size()), stop);
}
int CampaignRanks::agreedStop(int local) const {
  return session_->maxOverRanks(local);
}
#else
CampaignRanks::CampaignRanks(int*, char***) {}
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
int CampaignRanks::agreedStop(int local) const {
  return local;
}
#endif

}  // namespace gpcddp::apps
