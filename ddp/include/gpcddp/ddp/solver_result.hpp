#pragma once
// What a constrained DDP solve returns.

#include <string>
#include <vector>

#include "gpcddp/ddp/dynamics_model.hpp"

namespace gpcddp::ddp {

enum class SolverStatus {
  /// Both first-order tests met: stationarity and violation within their tolerances.
  Converged,
  /// No further progress: no step reduced the merit even at the largest regularization, or the
  /// reductions stayed at the rounding floor, before the first-order tests were met.
  Stalled,
  /// The iteration budget was spent before both tests were met (e.g. a real-time budget).
  MaxIterations,
  /// Constraints still violated with the violated rows' penalties at their maximum and no
  /// decrease of the violation.
  Infeasible,
  /// A model, cost or constraint returned a non-finite number.
  NumericalFailure
};

std::string toString(SolverStatus status);

/// Per-iteration report passed to the optional callback.
struct IterationInfo {
  int iteration = 0;  ///< total DDP iterations so far
  int outerIteration = 0;
  double cost = 0.0;   ///< objective without penalty
  double merit = 0.0;  ///< objective with the augmented-Lagrangian penalty
  double maxViolation = 0.0;
  double regularization = 0.0;
  double stepSize = 0.0;  ///< accepted line-search step (0 if rejected)
  double expectedReduction = 0.0;
  double stationarity = 0.0;  ///< ||P grad_U L||_inf at the (new) nominal
};

/// Where a solve's wall time went (seconds, summed over the solve), for profiling and the
/// component benchmarks. Per-knot figures: divide by the count and by N (or N + 1).
struct SolverTiming {
  double derivatives = 0.0;   ///< dynamics, cost and constraint derivatives along the nominal
  double backwardPass = 0.0;  ///< every backward pass, including those repeated for regularization
  double forwardPass = 0.0;   ///< line-search rollouts with their merit evaluations
  int derivativeEvaluations = 0;  ///< along the whole trajectory (knots 0..N each)
  int backwardPasses = 0;
  int rollouts = 0;
  /// Sums another solve's timing into this one (e.g. over the steps of a receding horizon).
  SolverTiming& operator+=(const SolverTiming& other) {
    derivatives += other.derivatives;
    backwardPass += other.backwardPass;
    forwardPass += other.forwardPass;
    derivativeEvaluations += other.derivativeEvaluations;
    backwardPasses += other.backwardPasses;
    rollouts += other.rollouts;
    return *this;
  }
};

struct SolverResult {
  SolverStatus status = SolverStatus::MaxIterations;
  MatrixXd states;              ///< n x (N+1)
  MatrixXd controls;            ///< m x N
  std::vector<MatrixXd> gains;  ///< N feedback gains K_k (m x n), zero rows where clamped
  MatrixXd feedforward;         ///< m x N feedforward terms of the last backward pass
  MatrixXd multipliers;         ///< constraint rows x (N+1), lambda >= 0 (0 where unused)
  MatrixXd penalties;           ///< constraint rows x (N+1), mu > 0
  int iterations = 0;           ///< inner (DDP) iterations, summed over the outer iterations
  int outerIterations = 0;      ///< augmented-Lagrangian subproblems solved
  /// ||P grad_U L||_inf: the largest component of the merit's gradient with respect to the
  /// controls, projected onto the control box (components pushing against an active bound are
  /// 0), at the returned trajectory with the returned multipliers; exact (adjoint recursion).
  double stationarity = 0.0;
  /// stationarity / (1 + |cost|): the quantity compared with stationarityTolerance.
  double relativeStationarity = 0.0;
  std::vector<double> costHistory;  ///< objective after each DDP iteration
  double cost = 0.0;                ///< objective at the solution (without penalty)
  double maxViolation = 0.0;        ///< max over knots and rows of max(g, 0)
  double merit = 0.0;               ///< cost plus the augmented-Lagrangian penalty
  double wallTime = 0.0;            ///< seconds
  SolverTiming timing;
};

}  // namespace gpcddp::ddp
