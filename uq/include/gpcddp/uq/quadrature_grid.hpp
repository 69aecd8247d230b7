#pragma once
// A multivariate quadrature rule over the germs' product density: nodes (d x Q, one node a
// column) and weights (Q, summing to 1). Tensor-product rules (tensor_quadrature.hpp) have
// positive weights; Smolyak sparse grids (sparse_quadrature.hpp) may have negative ones. The
// Galerkin projection and the gPC dynamics take either.

#include <Eigen/Core>
#include <string>

namespace gpcddp::uq {

class QuadratureGrid {
 public:
  int dimension() const { return static_cast<int>(nodes_.rows()); }
  int size() const { return static_cast<int>(nodes_.cols()); }
  /// d x Q: column q is node xi_q.
  const Eigen::MatrixXd& nodes() const { return nodes_; }
  /// Q weights, summing to 1.
  const Eigen::VectorXd& weights() const { return weights_; }
  /// How the rule was built, for output files (e.g. "tensor-product Gauss (Golub-Welsch)").
  const std::string& description() const { return description_; }

 protected:
  QuadratureGrid() = default;
  Eigen::MatrixXd nodes_;
  Eigen::VectorXd weights_;
  std::string description_;
};

}  // namespace gpcddp::uq
