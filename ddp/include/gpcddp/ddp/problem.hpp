#pragma once
// A finite-horizon optimal control problem
//   min_U  sum_{k<N} l(x_k, u_k) + phi(x_N)
//   s.t.   x_{k+1} = f(x_k, u_k),  x_0 given,  u_min <= u_k <= u_max,  g(x_k, u_k) <= 0.

#include <memory>
#include <vector>

#include "gpcddp/ddp/constraint.hpp"
#include "gpcddp/ddp/cost.hpp"
#include "gpcddp/ddp/dynamics_model.hpp"

namespace gpcddp::ddp {

struct OptimalControlProblem {
  std::shared_ptr<const DynamicsModel> dynamics;
  std::shared_ptr<const Cost> cost;
  std::vector<std::shared_ptr<Constraint>> constraints;
  VectorXd controlLower;  ///< size m; -infinity allowed
  VectorXd controlUpper;  ///< size m; +infinity allowed
  int horizon = 0;        ///< N >= 1

  int stateSize() const { return dynamics->stateSize(); }
  int controlSize() const { return dynamics->controlSize(); }
  /// Total number of constraint rows (all constraints stacked).
  int constraintRows() const;
  /// Throws std::invalid_argument naming what is wrong (null parts, sizes, N < 1, lower > upper).
  void validate() const;
};

}  // namespace gpcddp::ddp
