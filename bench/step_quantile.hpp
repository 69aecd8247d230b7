#pragma once
// The q-quantile (q in [0, 1]) of a benchmark's step times, linear between order statistics.
#include <algorithm>
#include <cmath>
#include <vector>

namespace gpcddp::bench {

inline double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace gpcddp::bench
