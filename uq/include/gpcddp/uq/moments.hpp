#pragma once
// Analytic statistics of a gPC expansion x_i(xi) = sum_j x_ij Phi_j(xi) (paper, Section II-A):
//   E[x_i] = x_i0,  VAR[x_i] = sum_{j>=1} x_ij^2 gamma_j,  COV[x_i, x_g] = sum_{j>=1} x_ij x_gj gamma_j.

#include <Eigen/Core>

namespace gpcddp::uq {

/// coefficients: n x (K+1), norms: K+1 (gamma_j). Mean: column 0.
Eigen::VectorXd expansionMean(const Eigen::Ref<const Eigen::MatrixXd>& coefficients);
Eigen::VectorXd expansionVariance(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                  const Eigen::Ref<const Eigen::VectorXd>& norms);
/// n x n, symmetric positive semidefinite by construction.
Eigen::MatrixXd expansionCovariance(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                    const Eigen::Ref<const Eigen::VectorXd>& norms);

}  // namespace gpcddp::uq
