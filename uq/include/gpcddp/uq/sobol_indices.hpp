#pragma once
// Sobol' sensitivity indices of a gPC expansion x_i(xi) = sum_j x_ij Phi_j(xi) (Sudret 2008),
// read off the coefficients: with independent germs the basis is orthogonal, so the variance
// splits over the multi-indices, VAR[x_i] = sum_{j >= 1} x_ij^2 gamma_j, and
//   first-order  S_ik = (sum over j whose multi-index is non-zero in dimension k only) / VAR,
//   total        T_ik = (sum over j whose multi-index is non-zero in dimension k)      / VAR,
// the variance share of germ k alone and of germ k with any interaction. 0 <= S_ik <= T_ik <= 1,
// sum_k S_ik <= 1 <= sum_k T_ik (equalities for an additive x_i). An output with no variance (a
// deterministic state, e.g. right after an MPC reset) gets 0 in every index: no germ moves it;
// a standard deviation of at most kSobolRoundingSpread |mean| counts as none (the projection of a
// constant leaves higher coefficients of order 1e-17 times it; ddp::GpcSystem's rule).
// Exact for the expansion; they approximate the indices of the true function as the expansion
// approximates it.

#include <Eigen/Core>

#include "gpcddp/uq/polynomial_basis.hpp"

namespace gpcddp::uq {

inline constexpr double kSobolRoundingSpread = 1e-12;

struct SobolIndices {
  Eigen::MatrixXd first;  ///< outputs x d: S_ik
  Eigen::MatrixXd total;  ///< outputs x d: T_ik
};

/// coefficients: outputs x (K+1) in the basis' order. Throws std::invalid_argument when the
/// column count is not the basis size or a coefficient is not finite.
SobolIndices sobolIndices(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                          const PolynomialBasis& basis);

}  // namespace gpcddp::uq
