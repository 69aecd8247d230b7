#pragma once
// Sample validation: simulate R realizations of the true model, each with its own parameters
// drawn from their distributions, under a policy (an open-loop control sequence or a closed-loop
// controller such as the receding-horizon loop), in parallel and reproducibly; then compare the
// realizations with what the gPC model predicted.

#include <functional>
#include <memory>
#include <vector>

#include "gpcddp/ddp/parametric_model.hpp"
#include "gpcddp/ddp/uncertain_initial_state.hpp"
#include "gpcddp/montecarlo/clopper_pearson.hpp"
#include "gpcddp/uq/random_variable.hpp"

namespace gpcddp::montecarlo {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// What the solve of one control() call reported (zeros for a controller without a solve).
struct CycleReport {
  int iterations = 0;         ///< DDP iterations of the cycle's solve
  double violation = 0.0;     ///< its final largest constraint violation max(g, 0)
  double stationarity = 0.0;  ///< its final relative stationarity (SolverResult)
};

/// The controller of one realization; it sees only the measured state, never the parameters.
class ControllerInstance {
 public:
  virtual ~ControllerInstance() = default;
  /// Writes the control for knot k at measured state x into u; returns the seconds spent.
  virtual double control(int k, const VectorXd& x, VectorXd& u) = 0;
  /// Outcome code of the controller's solver over the run (0 = nothing to report).
  virtual int status() const { return 0; }
  /// What the last control() call applied (a receding-horizon controller's cycle outcome, e.g.
  /// mpc::CycleOutcome; 0 for a controller that has none).
  virtual int cycleOutcome() const { return 0; }
  /// The last control() call's solve (a receding-horizon cycle's).
  virtual CycleReport cycleReport() const { return {}; }
};

class Policy {
 public:
  virtual ~Policy() = default;
  /// A fresh controller for realization r (called from worker threads: must be thread-safe).
  virtual std::unique_ptr<ControllerInstance> start(int realization) const = 0;
};

/// Applies a fixed m x N control sequence.
class OpenLoopPolicy final : public Policy {
 public:
  explicit OpenLoopPolicy(MatrixXd controls) : controls_(std::move(controls)) {}
  std::unique_ptr<ControllerInstance> start(int realization) const override;

 private:
  MatrixXd controls_;
};

struct SimulationSetup {
  std::shared_ptr<const ddp::ParametricModel> model;
  std::vector<uq::RandomVariable> parameters;  ///< one per model parameter
  VectorXd x0;
  int horizon = 0;  ///< N
  /// Uncertain initial states: realization r starts at x0 plus its own draws of these offsets
  /// (sampleInitialState); empty: every realization starts at x0.
  std::vector<ddp::UncertainInitialState> initialStates = {};
};

/// Realization status codes (the /M/realizations/status dataset).
enum class RealizationStatus : int { Ok = 0, SolverIssue = 1, NonFiniteState = 2 };

struct Realization {
  VectorXd parameters;           ///< true parameters, physical units
  MatrixXd states;               ///< n x (N+1)
  MatrixXd controls;             ///< m x N
  VectorXd solveTime;            ///< N, seconds per applied control
  Eigen::VectorXi cycleOutcome;  ///< N, ControllerInstance::cycleOutcome() after each control
  /// N each, ControllerInstance::cycleReport() after each control.
  Eigen::VectorXi cycleIterations;
  VectorXd cycleViolation, cycleStationarity;
  RealizationStatus status = RealizationStatus::Ok;
  int controllerStatus = 0;
  int parameterRedraws = 0;  ///< draws outside the model's parameter domains, redrawn
};

/// The parameters of realization r for a run with seed S (its own RandomStream). A draw outside
/// its domain (domains: one per parameter, or empty for none) is redrawn from the same stream
/// until inside: the distribution truncated to the domain. redraws (optional) counts them.
/// Throws std::runtime_error after 10^4 redraws of one parameter (a domain the distribution
/// practically never reaches; the scenario reader refuses those).
VectorXd sampleParameters(const std::vector<uq::RandomVariable>& parameters, std::uint64_t seed,
                          int realization, const std::vector<ddp::ParameterDomain>& domains = {},
                          int* redraws = nullptr);

/// The initial state of realization r for a run with seed S: x0 plus a draw of each uncertain
/// initial state's offset, from a stream of its own (StreamPurpose::InitialStates), so that the
/// parameter draws do not change when initial states are made uncertain.
VectorXd sampleInitialState(const SimulationSetup& setup, std::uint64_t seed, int realization);

/// Simulates one realization with the given true parameters from x0 (initialState: from that
/// state instead, e.g. sampleInitialState's).
Realization simulateRealization(const SimulationSetup& setup, const Policy& policy, int realization,
                                const VectorXd& parameters);
Realization simulateRealization(const SimulationSetup& setup, const Policy& policy, int realization,
                                const VectorXd& parameters, const VectorXd& initialState);

/// onDone (optional, thread-safe) runs after each realization, e.g. for a progress bar.
/// R realizations, in parallel when `parallel`; bitwise identical for any thread count.
std::vector<Realization> simulate(const SimulationSetup& setup, const Policy& policy, int count,
                                  std::uint64_t seed, bool parallel = true,
                                  const std::function<void()>& onDone = {});
/// Realizations first .. first + count - 1 (the same numbers as in a full simulate()): lets a
/// campaign run chunk by chunk in bounded memory.
std::vector<Realization> simulateRange(const SimulationSetup& setup, const Policy& policy,
                                       int first, int count, std::uint64_t seed,
                                       bool parallel = true,
                                       const std::function<void()>& onDone = {});

/// Keep-out balls in the constrained coordinates (for collision statistics).
struct ObstacleSet {
  std::vector<int> positions;     ///< state indices of z
  std::vector<VectorXd> centers;  ///< one per obstacle
  std::vector<double> radii;
};

/// What the gPC model predicted for a trajectory, per knot 0..N.
struct Prediction {
  std::vector<VectorXd> mean;        ///< n each
  std::vector<MatrixXd> covariance;  ///< n x n each
  VectorXd scaling;                  ///< s(p) per knot (for coverage); empty: no coverage
  /// The variance floor f s(p) was estimated with (MonteCarloScalingOptions): the coverage
  /// tests the same floored distance, each eigen-direction weighed (1 + f) / (l_a + f l_max).
  double varianceFloor = 0.0;
};

struct ValidationStatistics {
  int realizations = 0;        ///< all of them
  int finiteRealizations = 0;  ///< those in the statistics (finite states)
  std::vector<VectorXd> mean;  ///< empirical, per knot
  std::vector<MatrixXd> covariance;
  VectorXd meanError;          ///< per knot: max_i |mean_gpc - mean_emp| / max(std_emp_i, tiny)
  VectorXd stdRelativeError;   ///< per knot: max_i |std_gpc_i / std_emp_i - 1| (states with spread)
  MatrixXd collisions;         ///< R x (N+1) indicators (1 inside an obstacle)
  VectorXd knotCollisionRate;  ///< per knot
  VectorXd trajectoryCollided;              ///< R indicators
  ProportionInterval collisionProbability;  ///< trajectory level, Clopper–Pearson 95 %
  VectorXd coverage;  ///< per knot: fraction inside the predicted confidence ellipsoid
};

/// Statistics of realizations against an optional prediction (mean/cov and s(p)): a
/// ValidationAccumulator over them in order, plus the R-sized collision fields. Non-finite
/// realizations are counted but never enter means, covariances or rates.
ValidationStatistics validate(const std::vector<Realization>& realizations,
                              const ObstacleSet& obstacles, const Prediction* prediction = nullptr);

}  // namespace gpcddp::montecarlo
