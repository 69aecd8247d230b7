#pragma once
// Constrained DDP: control-limited DDP (box-QP feedforward, feedback on the free subspace,
// Gauss–Newton expansion of the dynamics, adaptive regularization, Armijo line search on the
// merit) inside an augmented-Lagrangian outer loop with the PHR penalty for the inequality
// constraints (Aoyama et al. 2021, "Constrained Differential Dynamic Programming Revisited";
// Birgin & Martinez 2014 for the multiplier and penalty schedule).
//
// One solve is the sequence of steps the members below name:
//   linearize        derivatives of dynamics, cost and penalty along the nominal trajectory
//   stationarity     the exact projected gradient of the merit (adjoint recursion)
//   backwardPass     the Riccati recursion with the box QP at every knot
//   lineSearch       closed-loop rollouts with step alpha until the merit decreases enough
//   updateMultipliers  lambda <- max(0, lambda + mu g); raise mu where g did not shrink
// and terminates by measured first-order tests (SolverOptions, SolverResult::status).
//
// All workspaces are sized in the constructor; solve() does not allocate (verified by a test).
// A solver is not thread-safe; use one per thread.

#include <cmath>
#include <functional>
#include <memory>

#include "gpcddp/ddp/problem.hpp"
#include "gpcddp/ddp/solver_options.hpp"
#include "gpcddp/ddp/solver_result.hpp"

namespace gpcddp::ddp {

class ConstrainedDdpSolver {
 public:
  using Callback = std::function<void(const IterationInfo&)>;

  /// Validates the problem and allocates every workspace.
  ConstrainedDdpSolver(OptimalControlProblem problem, SolverOptions options = {});
  ~ConstrainedDdpSolver();

  /// Solves from x0 with the initial controls (m x N, clamped into the box). Multipliers start at
  /// zero and penalties at options.penaltyInit unless warmStartMultipliers() set them.
  const SolverResult& solve(const ConstVectorRef& x0, const ConstMatrixRef& initialControls);

  /// Multipliers and penalties (rows x (N+1)) to start the next solve with (receding horizon).
  void warmStartMultipliers(const ConstMatrixRef& multipliers, const ConstMatrixRef& penalties);

  /// The largest violation max(g, 0) of the trajectory rolled out from x0 with the controls
  /// (m x N, clamped into the box) under the problem's constraints, with the constants the
  /// constraints derive from that trajectory (e.g. s(p)); infinity for a non-finite rollout.
  /// Lets a receding-horizon controller check a candidate plan. Does not allocate.
  double violationOf(const ConstVectorRef& x0, const ConstMatrixRef& controls);
  /// The trajectory (n x (N+1)) of the last violationOf() call, valid until the next solve.
  const MatrixXd& candidateStates() const;

  void setCallback(Callback callback) { callback_ = std::move(callback); }
  const SolverResult& result() const { return result_; }
  const OptimalControlProblem& problem() const { return problem_; }
  SolverOptions& options() { return options_; }

 private:
  struct Workspace;
  struct Merit {
    double cost = 0.0;
    double penalty = 0.0;
    double total() const { return cost + penalty; }
    /// What the stationarity and stall tests are relative to: 1 + |cost|. Not the merit: the
    /// PHR penalty holds the constant -lambda^2 / (2 mu) of every inactive row, which with the
    /// large multipliers a receding horizon carries out of a violation made |merit| 10^4 times
    /// the cost, and every iterate "stationary" (a quadrotor then converged in 0 iterations
    /// on full thrust, climbing away from its goal).
    double scale() const { return 1.0 + std::abs(cost); }
  };
  enum class InnerOutcome { Stationary, Stalled, InnerBudget, Budget, NumericalFailure };
  /// The first-order test of an initial nominal, confirmed by the model: see
  /// firstIterateStationary.
  enum class Confirmation { Stationary, NotStationary, NoBackwardPass };

  // Trajectories and their merit.
  bool rollout(const ConstVectorRef& x0, double alpha, bool closedLoop);
  Merit evaluateMerit(bool trial);
  double maxViolation(bool trial) const;
  /// refresh: the constraints' onNominalTrajectory (Initial: a solve's first nominal) or
  /// onNominalStep (Step: an accepted step) on the accepted trajectory, or none.
  enum class Refresh { None, Initial, Step };
  void acceptTrial(Refresh refresh);
  // The steps of an iteration.
  bool linearize(bool withDynamics);
  double stationarity();
  bool backwardPass(bool secondOrder);
  /// The backward pass at the current regularization: with the dynamics' second-order terms
  /// where enabled, and where that expansion is not convex in u, by Gauss–Newton.
  bool backwardPassWithFallback();
  /// backwardPassWithFallback, raising the regularization until it succeeds or reaches its
  /// maximum (false then).
  bool regularizedBackwardPass();
  /// Whether a nominal that no accepted step has reached (the solve's initial one) and whose
  /// projected gradient passed the test relative to 1 + |cost| is stationary: the test relative
  /// to the cost is met by any gradient where the cost is huge (a goal 10^4 m away: cost ~ d^2,
  /// gradient ~ d, and a first iterate "converged" in 0 iterations), so the decrease that a
  /// backward pass on the tangent cone of the control box predicts for its full step must be
  /// within the same tolerance of 1 + |cost| too (zero at a first-order point).
  Confirmation firstIterateStationary(double tolerance);
  double lineSearch(const ConstVectorRef& x0, Merit& trialMerit);
  InnerOutcome solveSubproblem(const ConstVectorRef& x0, int outer, double tolerance);
  /// Returns false when the violated rows' penalties are all at their maximum.
  bool updateMultipliers(int outer);
  void increaseRegularization();
  void decreaseRegularization();
  /// Keeps the nominal for the anytime rule if it is within SolverOptions::anytimeTolerance.
  void rememberAnytime();
  const SolverResult& finish(SolverStatus status);

  OptimalControlProblem problem_;
  SolverOptions options_;
  std::unique_ptr<Workspace> ws_;
  SolverResult result_;
  Callback callback_;
};

}  // namespace gpcddp::ddp
