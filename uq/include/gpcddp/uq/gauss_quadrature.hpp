#pragma once
// Gauss quadrature for the probability density of a polynomial family, at any n.

#include <Eigen/Core>

#include "gpcddp/uq/polynomial_family.hpp"

namespace gpcddp::uq {

/// An n-point rule: sum_i weights[i] g(nodes[i]) ~ E[g(xi)], exact for polynomials of degree
/// <= 2n-1. Nodes ascending, in the family's own variable (Hermite: the standard normal's x;
/// Legendre and Jacobi: [-1, 1]; Laguerre: the gamma variable, x >= 0); weights positive and
/// summing to 1 (probability density), except that a weight whose value is below the smallest
/// normal double (std::numeric_limits<double>::min(), 2.2e-308: the far tails of Hermite rules
/// from n = 370 and Laguerre rules from n = 186) is returned as exactly 0 rather than as an
/// inaccurate subnormal.
struct QuadratureRule {
  Eigen::VectorXd nodes;
  Eigen::VectorXd weights;

  Eigen::Index size() const { return nodes.size(); }
};

/// The Gauss rule of the family's probability density for any n >= 1. The nodes are the
/// eigenvalues of the symmetric tridiagonal Jacobi matrix J and w_i = 1 / sum_{k<n}
/// phihat_k(x_i)^2 (phihat_k the orthonormal polynomials), which is the squared first component
/// of J's normalized eigenvector (Golub & Welsch, 1969) without computing eigenvectors. Each node
/// is computed as its distance to the nearer end of the support (Jacobi: 1 - |x|; Laguerre: x)
/// by Newton on a factored form of J shifted to that end, and each weight in log scale, so that
/// nodes near the ends and tiny weights keep their relative accuracy: tested against 50-digit
/// references up to n = 10000 at ~1e-13 relative in the weights and 1e-15 in the nodes
/// (absolute below 1e-3). Initial guesses come from marching the roots with the polynomials'
/// differential equation (eigenvalues of J for n < 65). O(n^2) time, O(n) memory (timings in
/// docs/performance.md). See docs/algorithms.md ("Gauss rules at any n").
/// Throws std::invalid_argument unless n >= 1, and std::runtime_error, naming the family and n,
/// where a rule cannot be computed in double precision (parameters near the double range, e.g.
/// alpha = 1e300); the result is never non-finite.
QuadratureRule gaussQuadrature(const PolynomialFamily& family, int n);

}  // namespace gpcddp::uq
