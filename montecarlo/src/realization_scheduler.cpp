#include "gpcddp/montecarlo/realization_scheduler.hpp"

#include <algorithm>
#include <stdexcept>

namespace gpcddp::montecarlo {

LocalScheduler::LocalScheduler(int chunk) : chunk_(chunk) {
  if (chunk < 1) throw std::invalid_argument("LocalScheduler: chunk must be >= 1");
}

void LocalScheduler::run(int realizations, const SimulateChunk& simulate,
                         const ConsumeChunk& consume, const std::function<void(int)>&) {
  for (int first = 0; first < realizations; first += chunk_) {
    std::vector<Realization> chunk = simulate(first, std::min(chunk_, realizations - first));
    consume(first, chunk);
  }
}

}  // namespace gpcddp::montecarlo
