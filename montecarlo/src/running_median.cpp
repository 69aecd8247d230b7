#include "gpcddp/montecarlo/running_median.hpp"

#include <algorithm>

namespace gpcddp::montecarlo {

RunningMedian::RunningMedian(std::size_t exactCapacity) : exactCapacity_(exactCapacity) {}

void RunningMedian::add(double value) {
  ++count_;
  estimator_(value);
  if (count_ <= exactCapacity_) {
    values_.push_back(value);
  } else if (!values_.empty()) {
    values_.clear();
    values_.shrink_to_fit();  // from here on the estimate: release the memory
  }
}

double RunningMedian::median() const {
  if (count_ == 0) return 0.0;
  if (!exact()) return boost::accumulators::median(estimator_);
  std::vector<double> v = values_;
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  double m = *mid;
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), mid));
  return m;
}

double RunningMedian::max() const {
  return count_ == 0 ? 0.0 : boost::accumulators::max(estimator_);
}

}  // namespace gpcddp::montecarlo
