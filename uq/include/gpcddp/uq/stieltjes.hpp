#pragma once
// Recurrence coefficients of any probability measure by the discretized Stieltjes procedure
// (Gautschi 1982, 2004): the measure is replaced by a discrete one, sum_i w_i delta(x - x_i),
// fine enough that its first moments are the measure's to rounding, and the orthonormal
// polynomials are built on it as vectors of their node values: alpha_k = <x q_k, q_k>,
// q~ = (x - alpha_k) q_k - sqrt(beta_k) q_{k-1}, sqrt(beta_{k+1}) = |q~| (Lanczos form, each new
// vector reorthogonalized against the earlier ones, which keeps it stable where the plain
// Stieltjes recursion loses orthogonality). The coefficients of terms < M / 2 are those of the
// discrete measure exactly; the distributions of random_variable.hpp discretize with rules of
// M >= 400 nodes (docs/algorithms.md gives the accuracy per distribution).

#include <Eigen/Core>

#include "gpcddp/uq/polynomial_family.hpp"

namespace gpcddp::uq {

/// Monic recurrence (terms coefficients) of the discrete measure: nodes x, weights w >= 0
/// (normalized to sum 1 here), support [lower, upper]. Throws std::invalid_argument for
/// mismatched sizes, a negative or non-finite weight, a zero total, or terms outside
/// 1 .. (number of nodes with positive weight).
MonicRecurrence discretizedRecurrence(const Eigen::VectorXd& x, const Eigen::VectorXd& w, int terms,
                                      double lower, double upper);

}  // namespace gpcddp::uq
