#pragma once
// The receding-horizon controllers (paper, Section III-C) and their policies for the Monte Carlo
// validation:
//  * gPC MPC CDDP: at every step solve gPC CDDP over H from the measured state, warm-started from
//    the previous solution shifted by one knot (controls always; multipliers and penalties when
//    ExperimentSpec::mpcWarmStartMultipliers is set); apply the first control;
//    reset the gPC coefficients (mean := measurement, higher terms := 0, or the measurement-noise
//    terms when noise is on).
//  * MPC CDDP: the same loop on the deterministic model with the mean parameters and the plain
//    obstacle radii (no uncertainty).

#include <functional>
#include <memory>
#include <vector>

#include "gpcddp/ddp/constrained_ddp_solver.hpp"
#include "gpcddp/montecarlo/sample_validation.hpp"
#include "gpcddp/mpc/experiment_spec.hpp"
#include "gpcddp/mpc/gpc_planner.hpp"

namespace gpcddp::mpc {

/// The prediction of one MPC cycle: mean (n x (H+1)), covariance (H+1 matrices n x n) and the
/// s(p) the chance constraints used (H+1).
struct CyclePrediction {
  MatrixXd mean;
  std::vector<MatrixXd> covariance;
  VectorXd scaling;
  int solverStatus = 0;  ///< ddp::SolverStatus of the cycle's solve
};

/// Status bits of a controller run (montecarlo::ControllerInstance::status()).
enum ControllerStatusBits : int { kSolverFailure = 1, kConstraintViolated = 2 };

class GpcMpcController final : public montecarlo::ControllerInstance {
 public:
  /// cycles: if set, each cycle's prediction is appended there (the paper's Figure 2c).
  /// initialPlan (m x H, optional): the controls of a solve made before the loop started; the
  /// first solve is warm-started from it (else it starts cold from spec.initialControl).
  GpcMpcController(const ExperimentSpec& spec, std::uint64_t seed, int realization,
                   std::vector<CyclePrediction>* cycles = nullptr,
                   const MatrixXd* initialPlan = nullptr);
  double control(int k, const VectorXd& x, VectorXd& u) override;
  int status() const override { return status_; }
  /// The solve of the last control() call (iterations, timing breakdown, ...).
  const ddp::SolverResult& lastResult() const { return planner_.result(); }

 private:
  const ExperimentSpec& spec_;
  std::shared_ptr<ddp::GpcSystem> system_;
  GpcPlanner planner_;
  std::vector<CyclePrediction>* cycles_;
  bool noisy_;
  std::uint64_t seed_;
  int realization_;
  MatrixXd controls_, multipliers_, penalties_;
  bool warm_ = false;
  int status_ = 0;
};

class DeterministicMpcController final : public montecarlo::ControllerInstance {
 public:
  explicit DeterministicMpcController(const ExperimentSpec& spec,
                                      const MatrixXd* initialPlan = nullptr);
  double control(int k, const VectorXd& x, VectorXd& u) override;
  int status() const override { return status_; }
  /// The solve of the last control() call.
  const ddp::SolverResult& lastResult() const { return solver_.result(); }

 private:
  ddp::ConstrainedDdpSolver solver_;
  int maxIterations_, firstMaxIterations_;
  bool warmMultipliers_;
  MatrixXd controls_, multipliers_, penalties_;
  bool warm_ = false;
  int status_ = 0;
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
  MatrixXd plan_;  ///< empty without a plan before the start
  double planTime_ = 0.0;
};

class DeterministicMpcPolicy final : public montecarlo::Policy {
 public:
  explicit DeterministicMpcPolicy(const ExperimentSpec& spec);
  std::unique_ptr<montecarlo::ControllerInstance> start(int realization) const override;
  double planBeforeStartTime() const { return planTime_; }

 private:
  const ExperimentSpec& spec_;
  MatrixXd plan_;
  double planTime_ = 0.0;
};

/// The deterministic MPC CDDP problem (nominal model, plain radii) over the spec's H.
ddp::OptimalControlProblem makeDeterministicProblem(const ExperimentSpec& spec, int horizon);

/// spec.initialControl repeated over the horizon.
MatrixXd initialControls(const ExperimentSpec& spec, int horizon);

}  // namespace gpcddp::mpc
