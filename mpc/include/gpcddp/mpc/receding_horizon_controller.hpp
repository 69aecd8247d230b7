#pragma once
// A receding-horizon controller over any constrained DDP problem (paper, Section III-C, in
// general form). Each cycle:
//   1. reset: the problem's initial state from the measured state (a ResetPolicy: the identity
//      for a deterministic model; for the gPC-expanded one, mean := measurement and higher
//      coefficients := 0);
//   2. solve over the problem's horizon H, warm-started from the previous cycle's plan shifted
//      by one knot (controls always; AL multipliers and, optionally, penalties), with a larger
//      budget when there is no previous plan; if that plan ends outside the tolerance, solve
//      again cold, from the safe control with fresh multipliers (restartInfeasible): a warm
//      start carried out of a violation keeps the next solves near it (e.g. a quadrotor's
//      thrust cut for the first knots of every plan while it falls), where a cold solve finds a
//      feasible plan;
//   3. choose what to apply (plan_selection.hpp: the solve's plan if its predicted constraints
//      hold, else the previous plan shifted, the safe control, or the least violating one);
//   4. return its first control, and shift every warm start by one knot in place (the solve's
//      last column repeated as the next initial guess; the applied plan's end filled with the
//      safe control), as aligator's cycleProblem rotates its stages.
// Problems whose cost or constraints change between cycles (a moving target) are changed by the
// caller between calls to control(): the controller holds the problem's parts by shared pointer.

#include <Eigen/Core>
#include <functional>

#include "gpcddp/ddp/constrained_ddp_solver.hpp"
#include "gpcddp/mpc/plan_selection.hpp"

namespace gpcddp::mpc {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// The problem's initial state from the measured state: writes `initial` (sized as the
/// problem's state). Called once per cycle.
using ResetPolicy = std::function<void(const VectorXd& measured, VectorXd& initial)>;

/// initial := measured (a deterministic model's state is what is measured).
ResetPolicy identityReset();

struct RecedingHorizonOptions {
  /// Iteration budget of a solve with no previous plan to start from (the first cycle without
  /// an initial plan); the others run on the solver options' maxIterations.
  int firstMaxIterations = 200;
  /// Start each solve from the previous one's AL multipliers, shifted by one knot.
  bool warmStartMultipliers = true;
  /// With warmStartMultipliers: carry the penalties too (else they restart at penaltyInit).
  bool warmStartPenalties = false;
  /// The largest predicted violation of a plan the cycle applies (plan_selection.hpp), at
  /// least the solver's constraintTolerance (the default 0 means just that). A problem whose
  /// constraints are tightened by a back-off margin (radii grown, bounds narrowed) accepts up to
  /// that margin: every plan applied then keeps the untightened constraints.
  double acceptanceTolerance = 0.0;
  /// Choose what to apply (plan_selection.hpp); false applies every solve's plan, feasible or
  /// not (the paper's receding horizon: no fallback), its outcome recorded all the same.
  bool selectPlans = true;
  /// A warm-started solve whose plan ends outside the acceptance tolerance is followed by a
  /// second solve on the same budget from the safe control with cold multipliers and
  /// penalties. If the second plan is within the tolerance it is the cycle's (applied, and the
  /// next cycle starts from it); else the cycle goes on as without it (the next cycle starts
  /// from the first solve, whose plan is the first fallback candidate), the second plan only
  /// applied if it violates least of all. With selectPlans false there is no second solve. A wall-time budget (the solver options'
  /// maxWallTime) covers both solves: the second gets what the first left, none if nothing.
  bool restartInfeasible = true;
};

/// Status bits of a controller's cycles so far (RecedingHorizonController::status()).
enum ControllerStatusBits : int {
  kUnsafeCycle = 1,  ///< some cycle had no feasible candidate (CycleOutcome::LeastViolation)
};

/// What a cycle carries to the next one, each shifted by one knot in place: the solve's
/// controls, multipliers and penalties (the next solve starts from them: after a fallback the
/// optimization continues where the budget stopped it), and the plan that was applied (the next
/// cycle's fallback candidate). The applied plan keeps count of the knots a solve planned: each
/// shift uses one up, and the knots past them are the safe control, so that a fallback never
/// applies a plan beyond its horizon (nor repeats its last control there).
class WarmStart {
 public:
  /// controls: the first solve's initial controls (m x H), also its previous plan (all H knots
  /// planned); rows: constraint rows; safe: the safe control held over the horizon (m x H).
  WarmStart(const MatrixXd& controls, int rows, const MatrixXd& safe);
  /// Sets the solver's multipliers (if enabled and available) before a solve, with the carried
  /// penalties or (withPenalties false) the solver's initial penalty.
  void applyMultipliers(ddp::ConstrainedDdpSolver& solver, bool enabled, bool withPenalties);
  /// After a cycle: the plan applied, how many of its leading knots a solve planned, and the
  /// result of its solve (copied without allocation).
  void shiftFrom(const MatrixXd& applied, int plannedKnots, const ddp::SolverResult& result) {
    shiftFrom(applied, plannedKnots, result.controls, result.multipliers, result.penalties);
  }
  /// The same from a solve's controls (m x H), multipliers and penalties (rows x (H+1)).
  void shiftFrom(const MatrixXd& applied, int plannedKnots, const MatrixXd& controls,
                 const MatrixXd& multipliers, const MatrixXd& penalties);
  /// The multipliers and penalties of a solve from the first cycle's own state (a plan made
  /// before the start), unshifted: the first solve then starts where that one ended.
  void takeMultipliers(const ddp::SolverResult& result);
  const MatrixXd& controls() const { return controls_; }  ///< the next solve's initial controls
  /// The plan applied last, shifted: its first appliedKnots() columns planned, the rest the
  /// safe control.
  const MatrixXd& applied() const { return applied_; }
  int appliedKnots() const { return appliedKnots_; }
  const MatrixXd& safe() const { return safe_; }  ///< the safe control over the horizon

 private:
  MatrixXd controls_, applied_, safe_, multipliers_, penalties_, initialPenalties_;
  int appliedKnots_;
  bool hasMultipliers_ = false;
};

/// Column k + 1 -> k for every k, the last column kept (a warm start shifted by one knot).
void shiftColumnsInPlace(MatrixXd& m);

class RecedingHorizonController {
 public:
  /// problem: over the prediction horizon H (problem.horizon); options: every cycle's solve.
  /// initialControls (m x H): the first solve's start when there is no initialPlan;
  /// safeControls (m x H): the plan selection's safe candidate (e.g. standing still, hovering).
  /// initialPlan (optional): a solve made from the first state before the loop started; the
  /// first cycle starts from its controls and multipliers, on the regular budget.
  /// Throws std::invalid_argument for a null reset, controls not m x H or not finite, safe
  /// controls outside the problem's bounds, or an iteration budget below 1.
  RecedingHorizonController(ddp::OptimalControlProblem problem, const ddp::SolverOptions& options,
                            ResetPolicy reset, const MatrixXd& initialControls,
                            const MatrixXd& safeControls, const RecedingHorizonOptions& cycle = {},
                            const ddp::SolverResult* initialPlan = nullptr);

  /// One cycle at the measured state (steps 1-4 above); returns the control to apply (m).
  const VectorXd& control(const VectorXd& measured);

  /// The last cycle's solve, its outcome, and the plan applied (m x H, states n x (H+1)).
  const ddp::SolverResult& lastResult() const { return solver_.result(); }
  CycleOutcome outcome() const { return outcome_; }
  const MatrixXd& plan() const { return selector_.controls(); }
  const MatrixXd& predictedStates() const { return selector_.states(); }
  /// The last reset's initial state.
  const VectorXd& initialState() const { return initial_; }
  /// ControllerStatusBits of the cycles so far.
  int status() const { return status_; }
  int cycles() const { return cycles_; }
  /// Cycles whose warm-started solve ended infeasible and were solved again cold.
  int restarts() const { return restarts_; }
  /// The DDP iterations of the last cycle, over both solves of a restarted one.
  int cycleIterations() const { return cycleIterations_; }
  /// Fallback cycles (isFallback) in a row up to the last one, and the longest such run so far.
  int consecutiveFallbacks() const { return consecutiveFallbacks_; }
  int longestFallbackRun() const { return longestFallbackRun_; }
  ddp::ConstrainedDdpSolver& solver() { return solver_; }
  const ddp::ConstrainedDdpSolver& solver() const { return solver_; }
  /// What the next cycle starts from.
  const WarmStart& warmStart() const { return warm_; }

 private:
  ddp::ConstrainedDdpSolver solver_;
  ResetPolicy reset_;
  RecedingHorizonOptions cycle_;
  int regularMaxIterations_;
  WarmStart warm_;
  PlanSelector selector_;
  VectorXd initial_, u_;
  // The warm-started solve of a restarted cycle: its plan, multipliers and penalties.
  MatrixXd warmPlan_, warmMultipliers_, warmPenalties_;
  bool warmFromPlan_;
  CycleOutcome outcome_ = CycleOutcome::Converged;
  int status_ = 0, cycles_ = 0, consecutiveFallbacks_ = 0, longestFallbackRun_ = 0, restarts_ = 0;
  int cycleIterations_ = 0;

  // Step 2's second solve; returns whether it was made (warmPlan_ then holds the first plan).
  bool restartIfInfeasible(bool previous, double tolerance);
};

}  // namespace gpcddp::mpc
