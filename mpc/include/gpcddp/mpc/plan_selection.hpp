#pragma once
// What a receding-horizon cycle applies. The solve's plan when its predicted constraints hold
// (to the cycle's acceptance tolerance: RecedingHorizonOptions); otherwise a safe alternative, in
// this order:
//   an earlier solve's plan of the same cycle (the warm-started solve that a cold restart
//   replaced), if it is feasible;
//   the previous cycle's plan shifted by one knot, if it is feasible for the new prediction
//   (only the knots that plan really planned: the rest of its horizon is the safe control, and a
//   plan with no planned knot left is no candidate: it is never extended by repeating its last
//   control);
//   the safe control (e.g. the robot's standstill) held over the horizon, if it is feasible;
//   else the candidate with the least predicted violation (the only case that is a failure).
// Each cycle's choice is recorded as a CycleOutcome (the HDF5 dataset
// /<method>/realizations/cycle_outcome).

#include <Eigen/Core>
#include <array>

#include "gpcddp/ddp/constrained_ddp_solver.hpp"

namespace gpcddp::mpc {

enum class CycleOutcome : int {
  Converged = 0,         ///< the solve converged; its plan applied
  FeasibleAtBudget = 1,  ///< the solve ended at its budget (or stalled), its plan feasible
  PreviousPlan = 2,      ///< the solve's plan infeasible; the previous plan, shifted, feasible
  SafeControl = 3,       ///< neither; the safe control held over the horizon feasible
  LeastViolation = 4     ///< no candidate feasible: the least violating one applied
};

/// The number of CycleOutcome values.
inline constexpr int kCycleOutcomes = 5;

/// Short names for tables and files ("converged", "feasible_at_budget", ...).
const char* toString(CycleOutcome outcome);

/// A cycle that did not apply its own solve's plan (PreviousPlan, SafeControl, LeastViolation).
inline bool isFallback(CycleOutcome outcome) {
  return outcome == CycleOutcome::PreviousPlan || outcome == CycleOutcome::SafeControl ||
         outcome == CycleOutcome::LeastViolation;
}

/// A solve whose plan a cycle may apply: finite, its predicted violation within the tolerance.
inline bool withinTolerance(const ddp::SolverResult& result, double tolerance) {
  return result.status != ddp::SolverStatus::NumericalFailure && result.maxViolation <= tolerance;
}

/// The share of fallback cycles (isFallback) among counts per CycleOutcome code; 0 without cycles.
double fallbackShare(const std::array<long, kCycleOutcomes>& counts);

/// The longest run of consecutive fallback cycles in a sequence of CycleOutcome codes.
int longestFallbackRun(const Eigen::Ref<const Eigen::VectorXi>& outcomes);

class PlanSelector {
 public:
  /// Storage for plans of `horizon` knots of m controls and n (expanded) states.
  PlanSelector(int stateSize, int controlSize, int horizon);

  /// After solver.solve(x0, ...): chooses what to apply (see above) and keeps its controls and
  /// predicted states. previous: the previous cycle's plan shifted by one knot, its columns from
  /// previousKnots on the safe control (nullptr on the first cycle, or when no planned knot is
  /// left); safe: the safe control held over the horizon (m x H). The solver's
  /// trajectory-dependent constants (s(p)) are left at those of the chosen plan.
  /// earlier (optional): another plan of this cycle (m x H, all knots planned), e.g. a
  /// warm-started solve's that a second solve replaced; a candidate before the previous plan.
  CycleOutcome select(ddp::ConstrainedDdpSolver& solver, const Eigen::VectorXd& x0,
                      const Eigen::MatrixXd* previous, int previousKnots,
                      const Eigen::MatrixXd& safe, double tolerance,
                      const Eigen::MatrixXd* earlier = nullptr);

  /// Without selection (the paper's receding horizon): applies the solve's plan whatever its
  /// violation; the outcome says what select() would have called it, LeastViolation for a plan
  /// outside the tolerance (and for a failed solve, whose last iterate is applied).
  CycleOutcome takeSolve(const ddp::ConstrainedDdpSolver& solver, double tolerance);

  const Eigen::MatrixXd& controls() const { return controls_; }  ///< m x H
  const Eigen::MatrixXd& states() const { return states_; }      ///< n x (H+1)
  double violation() const { return violation_; }                ///< predicted, of the chosen plan
  /// The leading knots of controls() that a solve planned (H for the solve's plan and the safe
  /// control, previousKnots for the previous plan); the rest is the safe control.
  int plannedKnots() const { return plannedKnots_; }

 private:
  Eigen::MatrixXd controls_, states_;
  double violation_ = 0.0;
  int plannedKnots_ = 0;
};

}  // namespace gpcddp::mpc
