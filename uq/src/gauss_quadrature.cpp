#include "gpcddp/uq/gauss_quadrature.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gpcddp::uq {
namespace {

// Orthonormal polynomials of the probability density (phihat_0 = 1) by the symmetric recurrence
// sqrt(b_{k+1}) phihat_{k+1} = (x - a_k) phihat_k - sqrt(b_k) phihat_{k-1}.
struct OrthonormalAtPoint {
  double value = 0.0;       // phihat_n(x)
  double derivative = 0.0;  // phihat_n'(x)
  double sumOfSquares = 0;  // sum_{k<n} phihat_k(x)^2
};

OrthonormalAtPoint orthonormalAt(const Eigen::VectorXd& diag, const Eigen::VectorXd& offdiag,
                                 double x) {
  const Eigen::Index n = diag.size();
  double p = 1.0, pPrev = 0.0, d = 0.0, dPrev = 0.0, sum = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    sum += p * p;
    const double bk = k > 0 ? offdiag[k - 1] : 0.0;
    const double next = ((x - diag[k]) * p - bk * pPrev) / offdiag[k];
    const double nextD = (p + (x - diag[k]) * d - bk * dPrev) / offdiag[k];
    pPrev = p;
    p = next;
    dPrev = d;
    d = nextD;
  }
  return {p, d, sum};
}

}  // namespace

QuadratureRule gaussQuadrature(const PolynomialFamily& family, int n) {
  if (n < 1) throw std::invalid_argument("gaussQuadrature: order " + std::to_string(n) +
                                         " is out of range: must be >= 1");
  // diag[k] = a_k (k = 0..n-1); offdiag[k] = sqrt(b_{k+1}) (k = 0..n-1; the last one is only used
  // to normalize phihat_n in the Newton polish).
  Eigen::VectorXd diag(n), offdiag(n);
  for (int k = 0; k < n; ++k) {
    diag[k] = family.monicDiagonal(k);
    offdiag[k] = std::sqrt(family.monicOffDiagonalSquared(k + 1));
  }

  QuadratureRule rule;
  if (n == 1) {
    rule.nodes = diag;
    rule.weights = Eigen::VectorXd::Ones(1);
    return rule;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver;
  Eigen::VectorXd sub = offdiag.head(n - 1);
  // Eigenvalues only: the eigenvector of node x_i is known in closed form (phihat_k(x_i)).
  solver.computeFromTridiagonal(diag, sub, Eigen::EigenvaluesOnly);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("gaussQuadrature: tridiagonal eigensolver did not converge");
  rule.nodes = solver.eigenvalues();  // ascending

  rule.weights.resize(n);
  for (int i = 0; i < n; ++i) {
    double x = rule.nodes[i];
    for (int iter = 0; iter < 3; ++iter) {
      const OrthonormalAtPoint at = orthonormalAt(diag, offdiag, x);
      if (at.derivative == 0.0) break;
      const double step = at.value / at.derivative;
      if (!std::isfinite(step)) break;
      x -= step;
      if (std::abs(step) <= 1e-16 * std::max(1.0, std::abs(x))) break;
    }
    rule.nodes[i] = x;
    rule.weights[i] = 1.0 / orthonormalAt(diag, offdiag, x).sumOfSquares;
  }
  // The exact weights sum to 1; remove the rounding drift so that E[1] = 1 to the last bit.
  rule.weights /= rule.weights.sum();
  return rule;
}

}  // namespace gpcddp::uq
