#pragma once
// The median of a stream of values in bounded memory: exact (the values are kept) up to
// `exactCapacity` values, then the P-square estimate (Jain & Chlamtac 1985, from
// Boost.Accumulators) that has seen every value in order. The maximum is always exact.
#include <boost/accumulators/accumulators.hpp>
#include <boost/accumulators/statistics/max.hpp>
#include <boost/accumulators/statistics/median.hpp>
#include <boost/accumulators/statistics/stats.hpp>
#include <cstddef>
#include <vector>

namespace gpcddp::montecarlo {

class RunningMedian {
 public:
  explicit RunningMedian(std::size_t exactCapacity = std::size_t{1} << 20);
  void add(double value);
  std::size_t count() const { return count_; }
  /// Exact while count() <= exactCapacity, the P-square estimate beyond; 0 when empty.
  double median() const;
  bool exact() const { return count_ <= exactCapacity_; }
  /// 0 when empty.
  double max() const;

 private:
  using Estimator = boost::accumulators::accumulator_set<
      double, boost::accumulators::stats<boost::accumulators::tag::median(
                                             boost::accumulators::with_p_square_quantile),
                                         boost::accumulators::tag::max>>;
  std::size_t exactCapacity_;
  std::size_t count_ = 0;
  std::vector<double> values_;
  Estimator estimator_;
};

}  // namespace gpcddp::montecarlo
