#include "gpcddp/mpc/plan_selection.hpp"

#include <algorithm>
#include <limits>

namespace gpcddp::mpc {

const char* toString(CycleOutcome outcome) {
  switch (outcome) {
    case CycleOutcome::Converged:
      return "converged";
    case CycleOutcome::FeasibleAtBudget:
      return "feasible_at_budget";
    case CycleOutcome::PreviousPlan:
      return "previous_plan";
    case CycleOutcome::SafeControl:
      return "safe_control";
    case CycleOutcome::LeastViolation:
      return "least_violation";
  }
  return "unknown";
}

double fallbackShare(const std::array<long, kCycleOutcomes>& counts) {
  long all = 0, fallbacks = 0;
  for (int code = 0; code < kCycleOutcomes; ++code) {
    all += counts[static_cast<std::size_t>(code)];
    if (isFallback(static_cast<CycleOutcome>(code)))
      fallbacks += counts[static_cast<std::size_t>(code)];
  }
  return all > 0 ? static_cast<double>(fallbacks) / static_cast<double>(all) : 0.0;
}

int longestFallbackRun(const Eigen::Ref<const Eigen::VectorXi>& outcomes) {
  int longest = 0, run = 0;
  for (Eigen::Index k = 0; k < outcomes.size(); ++k) {
    run = isFallback(static_cast<CycleOutcome>(outcomes[k])) ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  return longest;
}

PlanSelector::PlanSelector(int stateSize, int controlSize, int horizon)
    : controls_(Eigen::MatrixXd::Zero(controlSize, horizon)),
      states_(Eigen::MatrixXd::Zero(stateSize, horizon + 1)) {}

CycleOutcome PlanSelector::select(ddp::ConstrainedDdpSolver& solver, const Eigen::VectorXd& x0,
                                  const Eigen::MatrixXd* previous, int previousKnots,
                                  const Eigen::MatrixXd& safe, double tolerance,
                                  const Eigen::MatrixXd* earlier) {
  if (previous && previousKnots < 1) previous = nullptr;  // nothing of it was planned any more
  // The solve's plan: applied when feasible, else kept as the fallback of last resort (taken
  // before the checks overwrite the solver's candidate trajectory).
  const CycleOutcome own = takeSolve(solver, tolerance);
  if (own != CycleOutcome::LeastViolation) return own;
  if (solver.result().status == ddp::SolverStatus::NumericalFailure)
    violation_ = std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd* best = nullptr;  // nullptr: the solve's plan
  double bestViolation = violation_;
  for (const Eigen::MatrixXd* candidate : {earlier, previous, &safe}) {
    if (!candidate) continue;
    const double v = solver.violationOf(x0, *candidate);
    if (v <= tolerance) {
      controls_ = *candidate;
      states_ = solver.candidateStates();
      violation_ = v;
      if (candidate == earlier) return CycleOutcome::FeasibleAtBudget;  // a solve's, all planned
      if (candidate == previous) {
        plannedKnots_ = previousKnots;
        return CycleOutcome::PreviousPlan;
      }
      return CycleOutcome::SafeControl;
    }
    if (v < bestViolation) {
      best = candidate;
      bestViolation = v;
    }
  }
  if (best) {
    solver.violationOf(x0, *best);  // its trajectory and constants again
    controls_ = *best;
    states_ = solver.candidateStates();
    violation_ = bestViolation;
    if (best == previous) plannedKnots_ = previousKnots;
  } else {
    solver.violationOf(x0, controls_);  // the solve's own plan: restore its constants (s(p))
  }
  return CycleOutcome::LeastViolation;
}

CycleOutcome PlanSelector::takeSolve(const ddp::ConstrainedDdpSolver& solver, double tolerance) {
  const ddp::SolverResult& r = solver.result();
  controls_ = r.controls;
  states_ = r.states;
  violation_ = r.maxViolation;
  plannedKnots_ = static_cast<int>(controls_.cols());
  if (!withinTolerance(r, tolerance)) return CycleOutcome::LeastViolation;
  return r.status == ddp::SolverStatus::Converged ? CycleOutcome::Converged
                                                  : CycleOutcome::FeasibleAtBudget;
}

}  // namespace gpcddp::mpc
