#pragma once
// Central finite differences for Jacobian checks (the independent truth for analytic derivatives).
#include <Eigen/Core>

namespace gpcddp::testing {

/// J(:, j) = (f(x + h e_j) - f(x - h e_j)) / (2 h), f: R^n -> R^p given as a callable
/// void(const Eigen::VectorXd&, Eigen::VectorXd&).
template <class F>
Eigen::MatrixXd centralDifference(F&& f, const Eigen::VectorXd& x, int outputSize, double h) {
  Eigen::MatrixXd jac(outputSize, x.size());
  Eigen::VectorXd plus(outputSize), minus(outputSize), xp = x, xm = x;
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double step = h * std::max(1.0, std::abs(x[j]));
    xp[j] = x[j] + step;
    xm[j] = x[j] - step;
    f(xp, plus);
    f(xm, minus);
    jac.col(j) = (plus - minus) / (2.0 * step);
    xp[j] = xm[j] = x[j];
  }
  return jac;
}

}  // namespace gpcddp::testing
