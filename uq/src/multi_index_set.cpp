#include "gpcddp/uq/multi_index_set.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace gpcddp::uq {
namespace {

// Appends every multi-index of exactly `remaining` total degree over positions k..d-1, the
// earlier positions already fixed in `current`, first exponent descending.
void appendWithDegree(int k, int remaining, std::vector<int>& current,
                      std::vector<std::vector<int>>& out) {
  const int d = static_cast<int>(current.size());
  if (k == d - 1) {
    current[k] = remaining;
    out.push_back(current);
    return;
  }
  for (int e = remaining; e >= 0; --e) {
    current[k] = e;
    appendWithDegree(k + 1, remaining - e, current, out);
  }
}

}  // namespace

std::int64_t MultiIndexSet::totalDegreeCount(int dimension, int degree) {
  if (dimension < 1 || degree < 0)
    throw std::invalid_argument("totalDegreeCount: need dimension >= 1 and degree >= 0");
  // binom(r + d, d) by the multiplicative formula; each partial product is itself a binomial.
  std::int64_t count = 1;
  for (int k = 1; k <= dimension; ++k) count = count * (degree + k) / k;
  return count;
}

MultiIndexSet MultiIndexSet::totalDegree(int dimension, int degree) {
  if (dimension < 1)
    throw std::invalid_argument("MultiIndexSet: dimension " + std::to_string(dimension) +
                                " is out of range: must be >= 1");
  if (degree < 0)
    throw std::invalid_argument("MultiIndexSet: degree " + std::to_string(degree) +
                                " is out of range: must be >= 0");
  std::vector<std::vector<int>> all;
  std::vector<int> current(dimension, 0);
  for (int t = 0; t <= degree; ++t) appendWithDegree(0, t, current, all);
  IndexMatrix indices(static_cast<Eigen::Index>(all.size()), dimension);
  for (std::size_t j = 0; j < all.size(); ++j)
    for (int k = 0; k < dimension; ++k) indices(static_cast<Eigen::Index>(j), k) = all[j][k];
  return {std::move(indices), degree};
}

}  // namespace gpcddp::uq
