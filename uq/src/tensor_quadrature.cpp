#include "gpcddp/uq/tensor_quadrature.hpp"

#include <stdexcept>

namespace gpcddp::uq {

TensorQuadrature::TensorQuadrature(const std::vector<PolynomialFamily>& families,
                                   const std::vector<int>& points)
    : points_(points) {
  description_ = "tensor-product Gauss (Golub-Welsch), per-dimension points in quadrature_points";
  if (families.empty() || families.size() != points.size())
    throw std::invalid_argument("TensorQuadrature: need one point count per family (d >= 1)");
  const int d = static_cast<int>(families.size());
  std::vector<QuadratureRule> rules;
  long total = 1;
  for (int k = 0; k < d; ++k) {
    rules.push_back(gaussQuadrature(families[k], points[k]));  // validates points[k] >= 1
    total *= points[k];
  }
  if (total > 50'000'000) throw std::invalid_argument("TensorQuadrature: more than 5e7 nodes");
  nodes_.resize(d, total);
  weights_.resize(total);
  std::vector<int> digit(d, 0);  // mixed-radix counter, first dimension fastest
  for (long q = 0; q < total; ++q) {
    double w = 1.0;
    for (int k = 0; k < d; ++k) {
      nodes_(k, q) = rules[k].nodes[digit[k]];
      w *= rules[k].weights[digit[k]];
    }
    weights_[q] = w;
    for (int k = 0; k < d && ++digit[k] == points[k]; ++k) digit[k] = 0;
  }
}

TensorQuadrature::TensorQuadrature(const std::vector<PolynomialFamily>& families,
                                   int pointsPerDimension)
    : TensorQuadrature(families, std::vector<int>(families.size(), pointsPerDimension)) {}

}  // namespace gpcddp::uq
