#pragma once
// Galerkin projection by quadrature: F_j = sum_q w_q F(xi_q) Phi_j(xi_q) / gamma_j.

#include <Eigen/Core>
#include <functional>

#include "gpcddp/uq/polynomial_basis.hpp"
#include "gpcddp/uq/tensor_quadrature.hpp"

namespace gpcddp::uq {

/// The basis tabulated on a quadrature rule, reused by every projection on that rule.
class GalerkinProjector {
 public:
  GalerkinProjector(const PolynomialBasis& basis, const QuadratureGrid& rule);

  int basisSize() const { return static_cast<int>(phi_.cols()); }
  int nodeCount() const { return static_cast<int>(phi_.rows()); }
  /// Q x (K+1): Phi_j(xi_q).
  const Eigen::MatrixXd& phiAtNodes() const { return phi_; }
  /// Q x (K+1): w_q Phi_j(xi_q) / gamma_j, so that coefficients = values * projector().
  const Eigen::MatrixXd& projector() const { return projector_; }
  const Eigen::MatrixXd& nodes() const { return nodes_; }
  const Eigen::VectorXd& weights() const { return weights_; }

  /// values: n x Q (column q is F(xi_q)); returns the n x (K+1) coefficient matrix.
  Eigen::MatrixXd project(const Eigen::Ref<const Eigen::MatrixXd>& values) const;

 private:
  Eigen::MatrixXd nodes_;
  Eigen::VectorXd weights_;
  Eigen::MatrixXd phi_;
  Eigen::MatrixXd projector_;
};

/// F: xi (size d) -> out (size outputSize). Returns outputSize x (K+1) coefficients; row i holds
/// the expansion of component i.
using VectorFunction = std::function<void(const Eigen::Ref<const Eigen::VectorXd>& xi,
                                          Eigen::Ref<Eigen::VectorXd> out)>;
Eigen::MatrixXd project(const VectorFunction& f, int outputSize, const PolynomialBasis& basis,
                        const QuadratureGrid& rule);

/// Value of the expansion at xi: coefficients (n x (K+1)) times Phi(xi).
Eigen::VectorXd evaluateExpansion(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                  const PolynomialBasis& basis,
                                  const Eigen::Ref<const Eigen::VectorXd>& xi);

}  // namespace gpcddp::uq
