#pragma once
// Tensor-product Gauss quadrature over d independent germs, one 1-D rule per dimension.

#include <Eigen/Core>
#include <vector>

#include "gpcddp/uq/gauss_quadrature.hpp"
#include "gpcddp/uq/polynomial_family.hpp"

namespace gpcddp::uq {

class TensorQuadrature {
 public:
  /// Rule with points[k] Gauss nodes in dimension k (families.size() == points.size(), all >= 1).
  TensorQuadrature(const std::vector<PolynomialFamily>& families, const std::vector<int>& points);
  /// Same number of points in every dimension.
  TensorQuadrature(const std::vector<PolynomialFamily>& families, int pointsPerDimension);

  int dimension() const { return static_cast<int>(nodes_.rows()); }
  /// Q = prod_k points[k].
  int size() const { return static_cast<int>(nodes_.cols()); }
  /// d x Q: column q is node xi_q; the first dimension varies fastest.
  const Eigen::MatrixXd& nodes() const { return nodes_; }
  /// Q product weights, summing to 1.
  const Eigen::VectorXd& weights() const { return weights_; }
  const std::vector<int>& pointsPerDimension() const { return points_; }

 private:
  std::vector<int> points_;
  Eigen::MatrixXd nodes_;
  Eigen::VectorXd weights_;
};

}  // namespace gpcddp::uq
