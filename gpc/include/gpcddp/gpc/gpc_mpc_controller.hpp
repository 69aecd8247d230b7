#pragma once
// gPC MPC CDDP (paper, Section III-C): the receding horizon over a GpcProblem, on
// mpc::RecedingHorizonController (its warm-started solves, plan selection and shifted warm
// starts). Each cycle resets the expanded initial state to the measured state, the gPC reset
// X0 = GpcSystem::initialCoefficients(measured): the measurement in the mean terms, every higher
// coefficient 0, except the first-order terms of the system's initial-state germs (measurement
// noise, measurement_noise.hpp), so that the prediction's spread at knot 0 is the measurement's.
// Then it solves over H and returns the first control of the plan it applies.
//
// The caller measures (and adds noise), steps the plant and moves the target between cycles
// (setTarget); nothing here draws random numbers except the s(p) source it was given.
//
// A problem tightened by a back-off margin (GpcProblemSettings::margin) accepts plans within it:
// set RecedingHorizonOptions::acceptanceTolerance (and, for an anytime solve,
// SolverOptions::anytimeTolerance) to the margin.

#include <Eigen/Core>

#include "gpcddp/ddp/solver_options.hpp"
#include "gpcddp/ddp/solver_result.hpp"
#include "gpcddp/gpc/gpc_problem.hpp"
#include "gpcddp/mpc/receding_horizon_controller.hpp"

namespace gpcddp::gpc {

/// A cycle's solver options: the defaults with the trajectory constants (s(p)) refreshed once
/// per solve, as the paper evaluates s(p) once per time step.
ddp::SolverOptions recedingHorizonSolverOptions();

/// The plan before the start (as a controller is switched on with a plan): one solve of
/// `problem` from the deterministic state x0 (n) from `controls` (m x H), on `solver` with
/// maxIterations := maxIterations and s(p) refreshed at every accepted step (EveryStep, relaxed
/// by the problem's scalingRelaxation), so that the plan's s(p) is its own trajectory's and the
/// first cycle, refreshing once on that trajectory, starts from converged multipliers. Pass the
/// result as the controller's initialPlan. The problem is one of its own, not the controller's
/// (a Monte Carlo s(p) source keeps a reuse history); several controllers from the same state
/// (realizations) share one plan.
ddp::SolverResult planBeforeStart(GpcProblem& problem, const VectorXd& x0, const MatrixXd& controls,
                                  ddp::SolverOptions solver, int maxIterations);

class GpcMpcController {
 public:
  /// problem: over the prediction horizon H, owned by the controller from here on;
  /// solver: every cycle's solve (recedingHorizonSolverOptions() and a budget);
  /// initialControls (m x H): the first solve's start when there is no initialPlan;
  /// safeControls (m x H): the plan selection's fallback (e.g. standing still, hovering);
  /// cycle: mpc::RecedingHorizonOptions; initialPlan (optional): planBeforeStart's result, the
  /// first cycle's warm start (controls and multipliers). Throws std::invalid_argument as
  /// mpc::RecedingHorizonController does.
  GpcMpcController(GpcProblem problem, const ddp::SolverOptions& solver,
                   const MatrixXd& initialControls, const MatrixXd& safeControls,
                   const mpc::RecedingHorizonOptions& cycle = {},
                   const ddp::SolverResult* initialPlan = nullptr);
  GpcMpcController(const GpcMpcController&) = delete;
  GpcMpcController& operator=(const GpcMpcController&) = delete;

  /// One cycle at the measured state (n, the model's units): the gPC reset, the solve, the plan
  /// selection; returns the control to apply (m).
  const VectorXd& control(const VectorXd& measured) { return loop_.control(measured); }
  /// The desired state of the next cycles (n), e.g. a point along a guide path.
  void setTarget(const VectorXd& x) { problem_.setTarget(x); }

  /// The last cycle's solve, its outcome, and the applied plan's controls (m x H) and predicted
  /// expanded states (n(K+1) x (H+1); GpcSystem::mean, covariance give the moments per knot).
  const ddp::SolverResult& lastResult() const { return loop_.lastResult(); }
  mpc::CycleOutcome outcome() const { return loop_.outcome(); }
  const MatrixXd& plan() const { return loop_.plan(); }
  const MatrixXd& predictedStates() const { return loop_.predictedStates(); }
  /// mpc::ControllerStatusBits of the cycles so far.
  int status() const { return loop_.status(); }

  const GpcProblem& problem() const { return problem_; }
  const ddp::GpcSystem& system() const { return problem_.system(); }
  /// The receding horizon itself (cycle counts, restarts, warm start, solver).
  mpc::RecedingHorizonController& loop() { return loop_; }
  const mpc::RecedingHorizonController& loop() const { return loop_; }

 private:
  GpcProblem problem_;
  mpc::RecedingHorizonController loop_;
};

}  // namespace gpcddp::gpc
