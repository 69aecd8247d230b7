#pragma once
// Sample quantiles as exact order statistics, with distribution-free confidence intervals.

#include <vector>

namespace gpcddp::montecarlo {

struct QuantileEstimate {
  double value = 0.0;  ///< X_(k), k = ceil(p M) (1-based): the smallest x with F_M(x) >= p
  double lower = 0.0;  ///< X_(l): P(X_(l) <= q_p <= X_(u)) >= confidence, by the binomial law
  double upper = 0.0;  ///< X_(u)
};

/// Reorders `samples` (partially sorted on return). Throws std::invalid_argument if samples is
/// empty or p, confidence are not in (0, 1). Non-finite samples are rejected.
QuantileEstimate sampleQuantile(std::vector<double>& samples, double p, double confidence = 0.95);

/// The 1-based ranks (l, u) of the distribution-free interval for the p-quantile from M samples.
struct RankInterval {
  long lower, upper;
};
RankInterval quantileRankInterval(long m, double p, double confidence);

}  // namespace gpcddp::montecarlo
