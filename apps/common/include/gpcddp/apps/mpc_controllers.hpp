#pragma once
// The experiment's receding-horizon controllers and their policies for the Monte Carlo
// validation, both on mpc::RecedingHorizonController (the reset, the warm-started solve, the plan
// selection and the shifted warm start are its):
//  * gPC MPC CDDP: the library's gpc::GpcMpcController, built from the spec (the measurement
//    noise streams, the guide target and the recorded predictions are this layer's): the gPC
//    problem over H, its constraints tightened by the back-off margin
//    (ExperimentSpec::mpcMargin: the cycles apply plans within it, and its solves follow the
//    anytime rule with it); the reset sets the gPC coefficients to the measured state (mean :=
//    measurement, higher terms := 0, or the measurement-noise terms when noise is on); the
//    target follows the guide path when there is one; realization 0 may record every cycle's
//    prediction (the paper's Figure 2c).
//  * MPC CDDP: the deterministic model with the mean parameters and the plain obstacle radii (no
//    uncertainty), from the same (noisy) measurement.

#include <memory>
#include <optional>
#include <vector>

#include "gpcddp/apps/experiment_spec.hpp"
#include "gpcddp/apps/gpc_planner.hpp"
#include "gpcddp/ddp/quadratic_tracking_cost.hpp"
#include "gpcddp/gpc/gpc_mpc_controller.hpp"
#include "gpcddp/montecarlo/sample_validation.hpp"
#include "gpcddp/mpc/receding_horizon_controller.hpp"

namespace gpcddp::apps {

/// The prediction of one MPC cycle: mean (n x (H+1)), covariance (H+1 matrices n x n) and the
/// s(p) the chance constraints used (H+1).
struct CyclePrediction {
  MatrixXd mean;
  std::vector<MatrixXd> covariance;
  VectorXd scaling;
  std::vector<MatrixXd> sobolTotal;  ///< H+1 matrices n x d: total Sobol' indices per state, germ
  int solverStatus = 0;              ///< ddp::SolverStatus of the cycle's solve
  int outcome = 0;  ///< mpc::CycleOutcome: what was applied (its prediction is the one above)
};

/// What both controllers report of their mpc::RecedingHorizonController, and where they measure
/// (the realization's measurement-noise streams).
class RecedingHorizonInstance : public montecarlo::ControllerInstance {
 public:
  int status() const override { return loop().status(); }
  int cycleOutcome() const override { return static_cast<int>(loop().outcome()); }
  montecarlo::CycleReport cycleReport() const override {
    const ddp::SolverResult& r = loop().lastResult();
    return {loop().cycleIterations(), r.maxViolation, r.relativeStationarity};
  }
  /// The solve of the last control() call (iterations, timing breakdown, ...).
  const ddp::SolverResult& lastResult() const { return loop().lastResult(); }

 protected:
  RecedingHorizonInstance(const ExperimentSpec& spec, std::uint64_t seed, int realization)
      : spec_(spec), seed_(seed), realization_(realization) {}
  virtual const mpc::RecedingHorizonController& loop() const = 0;
  const ExperimentSpec& spec_;
  std::uint64_t seed_;
  int realization_;
  double progress_ = 0.0;  // along the guide path
};

class GpcMpcController final : public RecedingHorizonInstance {
 public:
  /// cycles: if set, each cycle's prediction is appended there.
  /// initialPlan (optional): a solve made from x0 before the loop started; the first solve is
  /// warm-started from its controls and multipliers (else it starts cold from
  /// spec.initialControl).
  /// germs (optional): an s(p) estimator whose germ table the problem's shares (makeScaling).
  GpcMpcController(const ExperimentSpec& spec, std::uint64_t seed, int realization,
                   std::vector<CyclePrediction>* cycles = nullptr,
                   const ddp::SolverResult* initialPlan = nullptr,
                   const ddp::ConfidenceScaling* germs = nullptr);
  double control(int k, const VectorXd& x, VectorXd& u) override;

 private:
  const mpc::RecedingHorizonController& loop() const override { return controller_.loop(); }
  gpc::GpcMpcController controller_;
  std::vector<CyclePrediction>* cycles_;
};

class DeterministicMpcController final : public RecedingHorizonInstance {
 public:
  /// seed, realization: select the measurement-noise streams (the ones the gPC MPC controller
  /// of the same realization uses); initialPlan as for GpcMpcController.
  DeterministicMpcController(const ExperimentSpec& spec, std::uint64_t seed, int realization,
                             const ddp::SolverResult* initialPlan = nullptr);
  double control(int k, const VectorXd& x, VectorXd& u) override;

 private:
  const mpc::RecedingHorizonController& loop() const override { return controller_; }
  std::shared_ptr<ddp::QuadraticTrackingCost> cost_;
  mpc::RecedingHorizonController controller_;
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
  // The s(p) germ table drawn once and shared by every realization's problem (null without a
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

}  // namespace gpcddp::apps
