#pragma once
// Exact (Clopper–Pearson) confidence interval for a binomial proportion, from Boost.Math's beta
// quantiles: lower = B^{-1}(alpha/2; x, n-x+1) (0 if x = 0), upper = B^{-1}(1-alpha/2; x+1, n-x)
// (1 if x = n), alpha = 1 - confidence.

namespace gpcddp::montecarlo {

struct ProportionInterval {
  double estimate = 0.0;  ///< x / n
  double lower = 0.0;
  double upper = 1.0;
};

/// Throws std::invalid_argument unless 0 <= successes <= trials, trials >= 1, 0 < confidence < 1.
ProportionInterval clopperPearson(long successes, long trials, double confidence = 0.95);

}  // namespace gpcddp::montecarlo
