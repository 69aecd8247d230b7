#pragma once
// Tensor-product Gauss quadrature over d independent germs, one 1-D rule per dimension.

#include <Eigen/Core>
#include <vector>

#include "gpcddp/uq/gauss_quadrature.hpp"
#include "gpcddp/uq/polynomial_family.hpp"
#include "gpcddp/uq/quadrature_grid.hpp"

namespace gpcddp::uq {

class TensorQuadrature : public QuadratureGrid {
 public:
  /// Rule with points[k] Gauss nodes in dimension k (families.size() == points.size(), all >= 1).
  TensorQuadrature(const std::vector<PolynomialFamily>& families, const std::vector<int>& points);
  /// Same number of points in every dimension.
  TensorQuadrature(const std::vector<PolynomialFamily>& families, int pointsPerDimension);

  // Q = prod_k points[k] nodes, the first dimension varying fastest.
  const std::vector<int>& pointsPerDimension() const { return points_; }

 private:
  std::vector<int> points_;
};

}  // namespace gpcddp::uq
