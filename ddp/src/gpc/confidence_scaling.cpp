#include "gpcddp/ddp/gpc/confidence_scaling.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <stdexcept>

namespace gpcddp::ddp {

double GaussianScaling::chiSquareQuantile(double probability, int dim) {
  if (!(probability > 0.0 && probability < 1.0))
    throw std::invalid_argument("chance constraint probability p must be in (0, 1)");
  if (dim < 1) throw std::invalid_argument("chi-square dimension must be >= 1");
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dim), probability);
}

void GaussianScaling::compute(const GpcSystem&, const std::vector<int>& positions,
                              const ConstMatrixRef&, double probability, VectorRef s) {
  s.setConstant(chiSquareQuantile(probability, static_cast<int>(positions.size())));
}

}  // namespace gpcddp::ddp
