#pragma once
// Constrained DDP: control-limited DDP (box QP feedforward, feedback on the free subspace,
// Gauss–Newton expansion, adaptive regularization, backtracking line search) inside an
// augmented-Lagrangian outer loop with the PHR penalty for the inequality constraints
// (Aoyama et al. 2021, "Constrained Differential Dynamic Programming Revisited").
//
// All workspaces are sized in the constructor; solve() does not allocate (verified by a test).
// A solver is not thread-safe; use one per thread.

#include <functional>
#include <memory>
#include <vector>

#include "gpcddp/ddp/box_qp.hpp"
#include "gpcddp/ddp/problem.hpp"
#include "gpcddp/ddp/solver_options.hpp"
#include "gpcddp/ddp/solver_result.hpp"

namespace gpcddp::ddp {

/// PHR penalty of one inequality row g <= 0: P = (max(0, lambda + mu g)^2 - lambda^2) / (2 mu).
struct PhrPenalty {
  static double value(double lambda, double mu, double g);
  static double gradient(double lambda, double mu, double g);   ///< dP/dg = max(0, lambda + mu g)
  static double curvature(double lambda, double mu, double g);  ///< d2P/dg2 = mu or 0
};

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

  void setCallback(Callback callback) { callback_ = std::move(callback); }
  const SolverResult& result() const { return result_; }
  const OptimalControlProblem& problem() const { return problem_; }
  SolverOptions& options() { return options_; }

 private:
  struct Workspace;
  OptimalControlProblem problem_;
  SolverOptions options_;
  std::unique_ptr<Workspace> ws_;
  SolverResult result_;
  Callback callback_;
};

}  // namespace gpcddp::ddp
