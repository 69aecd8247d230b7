#pragma once
// Gauss quadrature for the probability density of a polynomial family (Golub & Welsch, 1969).

#include <Eigen/Core>

#include "gpcddp/uq/polynomial_family.hpp"

namespace gpcddp::uq {

/// An n-point rule: sum_i weights[i] g(nodes[i]) ~ E[g(xi)], exact for polynomials of degree
/// <= 2n-1. Nodes ascending; weights positive and summing to 1 (probability density).
struct QuadratureRule {
  Eigen::VectorXd nodes;
  Eigen::VectorXd weights;

  Eigen::Index size() const { return nodes.size(); }
};

/// Golub–Welsch: the nodes are the eigenvalues of the symmetric tridiagonal Jacobi matrix J of
/// the family's monic recurrence, the weights the squared first components of J's normalized
/// eigenvectors. The eigenvector of eigenvalue x_i is known in closed form,
/// (phihat_0(x_i), ..., phihat_{n-1}(x_i)) / sqrt(sum_k phihat_k(x_i)^2) with phihat_k the
/// orthonormal polynomials, so w_i = 1 / sum_k phihat_k(x_i)^2: only eigenvalues are computed
/// (O(n^2) instead of O(n^3)), each is polished by Newton steps on phihat_n, and the tiny tail
/// weights keep full relative accuracy. Throws std::invalid_argument unless n >= 1.
QuadratureRule gaussQuadrature(const PolynomialFamily& family, int n);

}  // namespace gpcddp::uq
