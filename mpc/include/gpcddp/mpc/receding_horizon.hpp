#pragma once
// The receding-horizon controllers (paper, Section III-C) and their policies for the Monte Carlo
// validation:
//  * gPC MPC CDDP: at every step reset the gPC coefficients to the measured state (mean :=
//    measurement, higher terms := 0, or the measurement-noise terms when noise is on), solve gPC
//    CDDP over H warm-started from the previous plan shifted by one knot (controls always;
//    multipliers and penalties when ExperimentSpec::mpcWarmStartMultipliers is set), choose what
//    to apply (mpc/plan_selection: the solve's plan if its predicted constraints hold, else a
//    safe alternative) and apply its first control.
//  * MPC CDDP: the same loop on the deterministic model with the mean parameters and the plain
//    obstacle radii (no uncertainty), from the same (noisy) measurement.

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "gpcddp/ddp/constrained_ddp_solver.hpp"
#include "gpcddp/ddp/quadratic_tracking_cost.hpp"
#include "gpcddp/montecarlo/sample_validation.hpp"
#include "gpcddp/mpc/experiment_spec.hpp"
#include "gpcddp/mpc/gpc_planner.hpp"
#include "gpcddp/mpc/plan_selection.hpp"

namespace gpcddp::mpc {

/// The prediction of one MPC cycle: mean (n x (H+1)), covariance (H+1 matrices n x n) and the
/// s(p) the chance constraints used (H+1).
struct CyclePrediction {
  MatrixXd mean;
  std::vector<MatrixXd> covariance;
  VectorXd scaling;
  int solverStatus = 0;  ///< ddp::SolverStatus of the cycle's solve
  int outcome = 0;       ///< CycleOutcome: what was applied (its prediction is the one above)
};

/// Status bits of a controller run (montecarlo::ControllerInstance::status()).
enum ControllerStatusBits : int {
  kUnsafeCycle = 1,  ///< some cycle had no feasible candidate (CycleOutcome::LeastViolation)
};

/// What a receding-horizon cycle carries to the next one, each shifted by one knot in place (the
/// last column repeated): the solve's plan, multipliers and penalties (the next solve starts from
/// them: after a fallback the optimization continues where the budget stopped it), and the plan
/// that was applied (the next cycle's fallback candidate).
class WarmStart {
 public:
  /// controls: the first solve's initial controls (m x H), also its previous plan; rows:
  /// constraint rows.
  WarmStart(const MatrixXd& controls, int rows);
  /// Sets the solver's multipliers (if enabled and available) before a solve, with the carried
  /// penalties or (withPenalties false) the solver's initial penalty.
  void applyMultipliers(ddp::ConstrainedDdpSolver& solver, bool enabled, bool withPenalties);
  /// After a cycle: the plan applied, and the result of its solve.
  void shiftFrom(const MatrixXd& applied, const ddp::SolverResult& result);
  /// The multipliers and penalties of a solve from the first cycle's own state (the plan made
  /// before the start), unshifted: the first solve then starts where that one ended.
  void takeMultipliers(const ddp::SolverResult& result);
  /// The next solve's initial controls.
  const MatrixXd& controls() const { return controls_; }
  /// The plan applied last, shifted.
  const MatrixXd& applied() const { return applied_; }

 private:
  MatrixXd controls_, applied_, multipliers_, penalties_, initialPenalties_;
  bool hasMultipliers_ = false;
};

/// The cycle both receding-horizon controllers run: the warm start (multipliers, the budget of a
/// cold or warm solve), the solve from the warm start, the plan selection, and the warm start of
/// the next cycle. What differs between them (the gPC reset, the guide's target, the recorded
/// predictions) stays in the controllers.
class RecedingHorizonCycle {
 public:
  /// initialPlan (optional): the solve made before the start, from x0 (its controls and
  /// multipliers warm-start the first cycle).
  RecedingHorizonCycle(const ExperimentSpec& spec, int stateSize, int constraintRows,
                       const ddp::SolverResult* initialPlan);
  /// Cycle k from (expanded) state x0 with `solver`; returns the solve's result.
  const ddp::SolverResult& run(ddp::ConstrainedDdpSolver& solver, int k, const VectorXd& x0);
  /// The plan applied (m x H) and its predicted states (n x (H+1)).
  const MatrixXd& controls() const { return selector_.controls(); }
  const MatrixXd& states() const { return selector_.states(); }
  CycleOutcome outcome() const { return outcome_; }
  int status() const { return status_; }

 private:
  const ExperimentSpec& spec_;
  WarmStart warm_;
  PlanSelector selector_;
  MatrixXd safe_;      // the safe control held over H
  bool warmFromPlan_;  // the first cycle starts from a plan made before the start
  CycleOutcome outcome_ = CycleOutcome::Converged;
  int status_ = 0;
};

class GpcMpcController final : public montecarlo::ControllerInstance {
 public:
  /// cycles: if set, each cycle's prediction is appended there (the paper's Figure 2c).
  /// initialPlan (optional): a solve made from x0 before the loop started; the first solve is
  /// warm-started from its controls and multipliers (else it starts cold from
  /// spec.initialControl).
  /// germs (optional): an s(p) estimator whose germ table the planner's shares (makeScaling).
  GpcMpcController(const ExperimentSpec& spec, std::uint64_t seed, int realization,
                   std::vector<CyclePrediction>* cycles = nullptr,
                   const ddp::SolverResult* initialPlan = nullptr,
                   const ddp::ConfidenceScaling* germs = nullptr);
  double control(int k, const VectorXd& x, VectorXd& u) override;
  int status() const override { return cycle_.status(); }
  int cycleOutcome() const override { return static_cast<int>(cycle_.outcome()); }
  /// The solve of the last control() call (iterations, timing breakdown, ...).
  const ddp::SolverResult& lastResult() const { return planner_.result(); }

 private:
  const ExperimentSpec& spec_;
  std::shared_ptr<ddp::GpcSystem> system_;
  GpcPlanner planner_;
  std::vector<CyclePrediction>* cycles_;
  std::uint64_t seed_;
  int realization_;
  RecedingHorizonCycle cycle_;
  double progress_ = 0.0;  // along the guide path
};

class DeterministicMpcController final : public montecarlo::ControllerInstance {
 public:
  /// seed, realization: select the measurement-noise streams (the ones the gPC MPC controller
  /// of the same realization uses); initialPlan as for GpcMpcController.
  DeterministicMpcController(const ExperimentSpec& spec, std::uint64_t seed, int realization,
                             const ddp::SolverResult* initialPlan = nullptr);
  double control(int k, const VectorXd& x, VectorXd& u) override;
  int status() const override { return cycle_.status(); }
  int cycleOutcome() const override { return static_cast<int>(cycle_.outcome()); }
  /// The solve of the last control() call.
  const ddp::SolverResult& lastResult() const { return solver_.result(); }

 private:
  const ExperimentSpec& spec_;
  std::uint64_t seed_;
  int realization_;
  std::shared_ptr<ddp::QuadraticTrackingCost> cost_;
  ddp::ConstrainedDdpSolver solver_;
  RecedingHorizonCycle cycle_;
  double progress_ = 0.0;
};

/// Factories over realizations (each realization gets its own controller and solver).
class GpcMpcPolicy final : public montecarlo::Policy {
 public:
  /// cyclesOfFirst: if set, realization 0 records its cycles' predictions there.
  /// With spec.mpcPlanBeforeStart, solves the first cycle from x0 here, once for all
  /// realizations.
  GpcMpcPolicy(const ExperimentSpec& spec, std::uint64_t seed,
               std::vector<CyclePrediction>* cyclesOfFirst = nullptr);
  std::unique_ptr<montecarlo::ControllerInstance> start(int realization) const override;
  /// Wall time of the solve before the start (0 without it).
  double planBeforeStartTime() const { return planTime_; }

 private:
  const ExperimentSpec& spec_;
  std::uint64_t seed_;
  std::vector<CyclePrediction>* cycles_;
  std::optional<ddp::SolverResult> plan_;  ///< the solve before the start, if any
  double planTime_ = 0.0;
  // The s(p) germ table drawn once and shared by every realization's planner (null without a
  // Monte Carlo s(p)): the same table each would draw, without drawing it R times.
  std::shared_ptr<ddp::ConfidenceScaling> germs_;
};

class DeterministicMpcPolicy final : public montecarlo::Policy {
 public:
  /// seed: the measurement-noise streams' (as GpcMpcPolicy's).
  DeterministicMpcPolicy(const ExperimentSpec& spec, std::uint64_t seed);
  std::unique_ptr<montecarlo::ControllerInstance> start(int realization) const override;
  double planBeforeStartTime() const { return planTime_; }

 private:
  const ExperimentSpec& spec_;
  std::uint64_t seed_;
  std::optional<ddp::SolverResult> plan_;
  double planTime_ = 0.0;
};

/// The state a controller measures at knot k of a realization: x plus
/// spec.measurementNoiseStd .* N(0, I) drawn from the (seed, realization, k) noise stream; x
/// itself without noise. Both MPC controllers measure through it.
VectorXd measuredState(const ExperimentSpec& spec, std::uint64_t seed, int realization, int k,
                       const VectorXd& x);

/// The deterministic MPC CDDP problem (nominal model, radii grown by the MPC solver's
/// constraint tolerance) over the spec's H, with the given cost (default: tracking spec.goal).
ddp::OptimalControlProblem makeDeterministicProblem(
    const ExperimentSpec& spec, int horizon, std::shared_ptr<const ddp::Cost> cost = nullptr);
/// The deterministic tracking cost of spec.goal.
std::shared_ptr<ddp::QuadraticTrackingCost> makeDeterministicCost(const ExperimentSpec& spec);

/// spec.initialControl repeated over the horizon.
MatrixXd initialControls(const ExperimentSpec& spec, int horizon);
/// spec.safeControl repeated over the horizon (spec.initialControl where it is empty).
MatrixXd safeControls(const ExperimentSpec& spec, int horizon);

}  // namespace gpcddp::mpc
