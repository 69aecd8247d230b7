#include "gpcddp/mpc/receding_horizon_controller.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace gpcddp::mpc {

ResetPolicy identityReset() {
  return [](const VectorXd& measured, VectorXd& initial) { initial = measured; };
}

void shiftColumnsInPlace(MatrixXd& m) {
  for (Eigen::Index j = 0; j + 1 < m.cols(); ++j) m.col(j) = m.col(j + 1);
}

WarmStart::WarmStart(const MatrixXd& controls, int rows, const MatrixXd& safe)
    : controls_(controls),
      applied_(controls),
      safe_(safe),
      multipliers_(MatrixXd::Zero(rows, controls.cols() + 1)),
      penalties_(MatrixXd::Zero(rows, controls.cols() + 1)),
      initialPenalties_(MatrixXd::Zero(rows, controls.cols() + 1)),
      appliedKnots_(static_cast<int>(controls.cols())) {}

void WarmStart::applyMultipliers(ddp::ConstrainedDdpSolver& solver, bool enabled,
                                 bool withPenalties) {
  if (!enabled || !hasMultipliers_ || multipliers_.rows() == 0) return;
  if (withPenalties) {
    solver.warmStartMultipliers(multipliers_, penalties_);
    return;
  }
  initialPenalties_.setConstant(solver.options().penaltyInit);
  solver.warmStartMultipliers(multipliers_, initialPenalties_);
}

void WarmStart::takeMultipliers(const ddp::SolverResult& result) {
  multipliers_ = result.multipliers;
  penalties_ = result.penalties;
  hasMultipliers_ = true;
}

void WarmStart::shiftFrom(const MatrixXd& applied, int plannedKnots, const MatrixXd& controls,
                          const MatrixXd& multipliers, const MatrixXd& penalties) {
  applied_ = applied;
  shiftColumnsInPlace(applied_);
  appliedKnots_ = std::max(0, plannedKnots - 1);
  const Eigen::Index rest = applied_.cols() - appliedKnots_;
  applied_.rightCols(rest) = safe_.rightCols(rest);
  controls_ = controls;
  shiftColumnsInPlace(controls_);
  multipliers_ = multipliers;
  penalties_ = penalties;
  shiftColumnsInPlace(multipliers_);
  shiftColumnsInPlace(penalties_);
  hasMultipliers_ = true;
}

namespace {
const MatrixXd& checkedControls(const MatrixXd& controls, const ddp::OptimalControlProblem& p,
                                const char* what) {
  if (controls.rows() != p.controlSize() || controls.cols() != p.horizon)
    throw std::invalid_argument(std::string("RecedingHorizonController: ") + what + " must be " +
                                std::to_string(p.controlSize()) + " x " +
                                std::to_string(p.horizon) + " (controls x horizon), is " +
                                std::to_string(controls.rows()) + " x " +
                                std::to_string(controls.cols()));
  if (!controls.allFinite())
    throw std::invalid_argument(std::string("RecedingHorizonController: ") + what +
                                " has a non-finite entry");
  return controls;
}

// The safe candidate is applied as it is: it must lie within the control bounds.
const MatrixXd& checkedSafe(const MatrixXd& safe, const ddp::OptimalControlProblem& p) {
  checkedControls(safe, p, "safeControls");
  for (Eigen::Index i = 0; i < safe.rows(); ++i)
    if (safe.row(i).minCoeff() < p.controlLower[i] || safe.row(i).maxCoeff() > p.controlUpper[i])
      throw std::invalid_argument("RecedingHorizonController: safeControls row " +
                                  std::to_string(i) + " leaves the control bounds [" +
                                  std::to_string(p.controlLower[i]) + ", " +
                                  std::to_string(p.controlUpper[i]) + "]");
  return safe;
}
}  // namespace

RecedingHorizonController::RecedingHorizonController(
    ddp::OptimalControlProblem problem, const ddp::SolverOptions& options, ResetPolicy reset,
    const MatrixXd& initialControls, const MatrixXd& safeControls,
    const RecedingHorizonOptions& cycle, const ddp::SolverResult* initialPlan)
    : solver_(std::move(problem), options),
      reset_(std::move(reset)),
      cycle_(cycle),
      regularMaxIterations_(options.maxIterations),
      warm_(initialPlan ? initialPlan->controls
                        : checkedControls(initialControls, solver_.problem(), "initialControls"),
            solver_.problem().constraintRows(), checkedSafe(safeControls, solver_.problem())),
      selector_(solver_.problem().stateSize(), solver_.problem().controlSize(),
                solver_.problem().horizon),
      initial_(VectorXd::Zero(solver_.problem().stateSize())),
      u_(VectorXd::Zero(solver_.problem().controlSize())),
      warmPlan_(MatrixXd::Zero(solver_.problem().controlSize(), solver_.problem().horizon)),
      warmMultipliers_(MatrixXd::Zero(solver_.problem().constraintRows(),
                                      solver_.problem().horizon + 1)),
      warmPenalties_(warmMultipliers_),
      warmFromPlan_(initialPlan != nullptr) {
  if (!reset_) throw std::invalid_argument("RecedingHorizonController: no reset policy");
  if (!(cycle_.acceptanceTolerance >= 0.0))
    throw std::invalid_argument("RecedingHorizonController: acceptanceTolerance must be >= 0");
  if (cycle_.firstMaxIterations < 1 || regularMaxIterations_ < 1)
    throw std::invalid_argument(
        "RecedingHorizonController: firstMaxIterations and the solver's maxIterations must be >= "
        "1 (a cycle without iterations would apply its warm start unsolved)");
  if (initialPlan) {
    checkedControls(initialPlan->controls, solver_.problem(), "initialPlan's controls");
    warm_.takeMultipliers(*initialPlan);
  }
}

const VectorXd& RecedingHorizonController::control(const VectorXd& measured) {
  reset_(measured, initial_);
  if (initial_.size() != solver_.problem().stateSize())
    throw std::invalid_argument("RecedingHorizonController: the reset gave a state of size " +
                                std::to_string(initial_.size()) + ", the problem's is " +
                                std::to_string(solver_.problem().stateSize()));
  warm_.applyMultipliers(solver_, cycle_.warmStartMultipliers, cycle_.warmStartPenalties);
  // Without a previous plan the solve starts cold and gets the larger budget.
  const bool previous = cycles_ > 0 || warmFromPlan_;
  solver_.options().maxIterations = previous ? regularMaxIterations_ : cycle_.firstMaxIterations;
  const ddp::SolverResult& r = solver_.solve(initial_, warm_.controls());
  const double tolerance =
      std::max(cycle_.acceptanceTolerance, solver_.options().constraintTolerance);
  cycleIterations_ = r.iterations;
  const bool restarted = restartIfInfeasible(previous, tolerance);
  // The previous plan: the last cycle's, shifted, or the plan made before the start.
  outcome_ = cycle_.selectPlans
                 ? selector_.select(solver_, initial_, previous ? &warm_.applied() : nullptr,
                                    warm_.appliedKnots(), warm_.safe(), tolerance,
                                    restarted ? &warmPlan_ : nullptr)
                 : selector_.takeSolve(solver_, tolerance);
  if (outcome_ == CycleOutcome::LeastViolation) status_ |= kUnsafeCycle;
  consecutiveFallbacks_ = isFallback(outcome_) ? consecutiveFallbacks_ + 1 : 0;
  longestFallbackRun_ = std::max(longestFallbackRun_, consecutiveFallbacks_);
  // A restart that found no plan within the tolerance leaves the warm solve to continue from.
  if (restarted && !withinTolerance(r, tolerance))
    warm_.shiftFrom(selector_.controls(), selector_.plannedKnots(), warmPlan_, warmMultipliers_,
                    warmPenalties_);
  else
    warm_.shiftFrom(selector_.controls(), selector_.plannedKnots(), r);
  u_ = selector_.controls().col(0);
  ++cycles_;
  return u_;
}

bool RecedingHorizonController::restartIfInfeasible(bool previous, double tolerance) {
  const ddp::SolverResult& r = solver_.result();
  // Only a warm start can carry a violation over: the first cold solve is not repeated.
  if (!cycle_.restartInfeasible || !cycle_.selectPlans || !previous || withinTolerance(r, tolerance))
    return false;
  // A wall-time budget is the cycle's: the second solve gets what the first left of it.
  const double wallBudget = solver_.options().maxWallTime;
  if (wallBudget > 0.0 && r.wallTime >= wallBudget) return false;
  warmPlan_ = r.controls;  // sized in the constructor: no allocation
  warmMultipliers_ = r.multipliers;
  warmPenalties_ = r.penalties;
  cycleIterations_ = r.iterations;
  if (wallBudget > 0.0) solver_.options().maxWallTime = wallBudget - r.wallTime;
  cycleIterations_ += solver_.solve(initial_, warm_.safe()).iterations;  // cold: no multipliers
  solver_.options().maxWallTime = wallBudget;
  ++restarts_;
  return true;
}

}  // namespace gpcddp::mpc
