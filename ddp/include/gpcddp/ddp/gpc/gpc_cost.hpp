#pragma once
// Expected tracking cost of the gPC system (paper, Section II-B.2):
//   E[l] = 1/2 (X - X^d)^T A^X (X - X^d) + 1/2 u^T R u,
// with X^d the desired state in the mean terms (zeros elsewhere) and either
//   A^X = A (x) diag(gamma_0, ..., gamma_K)          (the expectation of the deterministic cost),
//   or A^X = blockdiag(A_1..A_n), A_i = diag(a_i0, a_i1 gamma_1, ..., a_iK gamma_K)
// (per-moment weights a_ij, which also penalize the higher coefficients, i.e. the variance).

#include <memory>

#include "gpcddp/ddp/gpc/gpc_system.hpp"
#include "gpcddp/ddp/quadratic_tracking_cost.hpp"

namespace gpcddp::ddp {

/// Expands x^d (n x 1 or n x (N+1)) into X^d.
Eigen::MatrixXd expandDesiredTrajectory(const GpcSystem& system, const Eigen::MatrixXd& desired);

/// The expectation of the deterministic cost (A, A_f, R, x^d).
std::shared_ptr<QuadraticTrackingCost> makeExpectedCost(const GpcSystem& system,
                                                        const Eigen::MatrixXd& a,
                                                        const Eigen::MatrixXd& aFinal,
                                                        const Eigen::MatrixXd& r,
                                                        const Eigen::MatrixXd& desired);

/// Per-moment weights: weights and finalWeights are n x (K+1) (a_ij, a^f_ij).
std::shared_ptr<QuadraticTrackingCost> makeMomentWeightedCost(const GpcSystem& system,
                                                              const Eigen::MatrixXd& weights,
                                                              const Eigen::MatrixXd& finalWeights,
                                                              const Eigen::MatrixXd& r,
                                                              const Eigen::MatrixXd& desired);

}  // namespace gpcddp::ddp
