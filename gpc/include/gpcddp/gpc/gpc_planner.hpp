#pragma once
// gPC CDDP over a horizon (paper, Section III-B): a GpcProblem and its constrained DDP solver,
// for an open-loop plan (every solve after the first restarts from the controls it is given;
// the solver's workspaces are allocated once, here).

#include "gpcddp/ddp/constrained_ddp_solver.hpp"
#include "gpcddp/gpc/gpc_problem.hpp"

namespace gpcddp::gpc {

class GpcPlanner {
 public:
  /// options: every solve's (ddp::SolverOptions; for an open-loop plan with a Monte Carlo s(p),
  /// refreshConstants EveryStep with a scalingRelaxation below 1 in the problem's settings).
  explicit GpcPlanner(GpcProblem problem, const ddp::SolverOptions& options = {});

  /// Solves from the expanded initial state X0 (n(K+1)) with the initial controls (m x N).
  const ddp::SolverResult& solve(const VectorXd& X0, const MatrixXd& controls) {
    return solver_.solve(X0, controls);
  }
  /// The same from a deterministic state x0 (n): X0 = system().initialCoefficients(x0), i.e.
  /// x0 in the mean terms plus the system's uncertain initial states.
  const ddp::SolverResult& solveFrom(const VectorXd& x0, const MatrixXd& controls) {
    return solver_.solve(problem_.system().initialCoefficients(x0), controls);
  }
  void setTarget(const VectorXd& x) { problem_.setTarget(x); }

  GpcProblem& problem() { return problem_; }
  const GpcProblem& problem() const { return problem_; }
  const ddp::GpcSystem& system() const { return problem_.system(); }
  /// The obstacles' chance constraints and their s(p) source (null without obstacles).
  const std::shared_ptr<ddp::GpcChanceConstraints>& constraints() const {
    return problem_.constraints();
  }
  const std::shared_ptr<ddp::ConfidenceScaling>& scaling() const { return problem_.scaling(); }
  ddp::ConstrainedDdpSolver& solver() { return solver_; }
  const ddp::ConstrainedDdpSolver& solver() const { return solver_; }
  const ddp::SolverResult& result() const { return solver_.result(); }
  int horizon() const { return problem_.horizon(); }

 private:
  GpcProblem problem_;
  ddp::ConstrainedDdpSolver solver_;
};

}  // namespace gpcddp::gpc
