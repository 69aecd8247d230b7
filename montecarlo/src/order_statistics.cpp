#include "gpcddp/montecarlo/order_statistics.hpp"

#include <algorithm>
#include <boost/math/distributions/binomial.hpp>
#include <cmath>
#include <stdexcept>

namespace gpcddp::montecarlo {

RankInterval quantileRankInterval(long m, double p, double confidence) {
  // P(X_(l) <= q_p) = P(Bin(m, p) >= l) and P(q_p <= X_(u)) = P(Bin(m, p) <= u - 1), so
  // l - 1 is the largest j with P(Bin <= j) <= (1 - c)/2 and u - 1 the smallest j with
  // P(Bin <= j) >= (1 + c)/2. Searched from +-8 standard deviations of the mean.
  const boost::math::binomial_distribution<double> bin(static_cast<double>(m), p);
  const double tail = 0.5 * (1.0 - confidence);
  const double mean = static_cast<double>(m) * p, sd = std::sqrt(mean * (1.0 - p));
  auto cdf = [&](long j) { return boost::math::cdf(bin, static_cast<double>(j)); };
  long j = std::max(-1L, static_cast<long>(std::floor(mean - 8.0 * sd)) - 1);
  while (j + 1 < m && cdf(j + 1) <= tail) ++j;
  const long lower = j + 1;
  long k = std::min(m - 1, static_cast<long>(std::ceil(mean + 8.0 * sd)) + 1);
  while (k - 1 >= 0 && cdf(k - 1) >= 1.0 - tail) --k;
  const long upper = k + 1;
  return {std::clamp(lower, 1L, m), std::clamp(upper, 1L, m)};
}

QuantileEstimate sampleQuantile(std::vector<double>& samples, double p, double confidence) {
  if (samples.empty()) throw std::invalid_argument("sampleQuantile: no samples");
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("sampleQuantile: p must be in (0, 1)");
  if (!(confidence > 0.0 && confidence < 1.0))
    throw std::invalid_argument("sampleQuantile: confidence must be in (0, 1)");
  for (double v : samples)
    if (!std::isfinite(v)) throw std::invalid_argument("sampleQuantile: non-finite sample");
  const long m = static_cast<long>(samples.size());
  const long k = std::clamp(static_cast<long>(std::ceil(p * static_cast<double>(m) - 1e-9)), 1L, m);
  // The ranks depend only on (m, p, confidence): cache the last ones per thread.
  thread_local long cachedM = -1;
  thread_local double cachedP = -1.0, cachedConfidence = -1.0;
  thread_local RankInterval cachedRanks{1, 1};
  if (m != cachedM || p != cachedP || confidence != cachedConfidence) {
    cachedRanks = quantileRankInterval(m, p, confidence);
    cachedM = m;
    cachedP = p;
    cachedConfidence = confidence;
  }
  const RankInterval ranks = cachedRanks;
  auto select = [&](long rank) {
    std::nth_element(samples.begin(), samples.begin() + (rank - 1), samples.end());
    return samples[static_cast<std::size_t>(rank - 1)];
  };
  QuantileEstimate q;
  q.value = select(k);
  q.lower = select(ranks.lower);
  q.upper = select(ranks.upper);
  return q;
}

}  // namespace gpcddp::montecarlo
