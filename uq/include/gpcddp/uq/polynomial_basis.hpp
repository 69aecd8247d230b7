#pragma once
// Multivariate gPC basis Phi_j(xi) = prod_k phi^(k)_{i_jk}(xi_k) over a total-degree set, one
// polynomial family per dimension (mixed Hermite / Legendre / ... allowed).
// Norms gamma_j = <Phi_j, Phi_j> = prod_k <phi^(k)_{i_jk}^2> under the product density.

#include <Eigen/Core>
#include <vector>

#include "gpcddp/uq/multi_index_set.hpp"
#include "gpcddp/uq/polynomial_family.hpp"

namespace gpcddp::uq {

class PolynomialBasis {
 public:
  /// Largest d * (r + 1) supported (evaluation works in a fixed stack buffer of this size).
  static constexpr int kMaxTableSize = 512;

  /// Throws std::invalid_argument if families is empty, degree < 0, or d (r+1) > kMaxTableSize.
  PolynomialBasis(std::vector<PolynomialFamily> families, int degree);

  int dimension() const { return static_cast<int>(families_.size()); }
  int degree() const { return indices_.degree(); }
  /// K + 1.
  int size() const { return indices_.size(); }
  const MultiIndexSet& multiIndices() const { return indices_; }
  const std::vector<PolynomialFamily>& families() const { return families_; }
  /// gamma_j, j = 0..K (gamma_0 = 1).
  const Eigen::VectorXd& norms() const { return norms_; }

  /// Phi_0(xi) .. Phi_K(xi); phi must have size K+1. Does not allocate.
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& xi, Eigen::Ref<Eigen::VectorXd> phi) const;
  Eigen::VectorXd evaluate(const Eigen::Ref<const Eigen::VectorXd>& xi) const;

 private:
  std::vector<PolynomialFamily> families_;
  MultiIndexSet indices_;
  Eigen::VectorXd norms_;
};

}  // namespace gpcddp::uq
