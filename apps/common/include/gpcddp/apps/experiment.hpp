#pragma once
// The paper's experiment (Section IV) for one scenario: the three methods
//   gpc_cddp      gPC CDDP over the full horizon N, applied open loop,
//   gpc_mpc_cddp  gPC MPC CDDP (receding horizon H),
//   mpc_cddp      deterministic MPC CDDP (mean parameters, plain radii),
// each run on R closed-loop realizations of the true model (parameters sampled per realization,
// the same parameters for every method), with the statistics the summary and the HDF5 file hold.
//
// Campaigns of any size run in bounded memory: realizations are simulated in chunks of
// kRealizationChunk (in parallel within a chunk), folded into streaming statistics in
// realization order (bitwise identical for any thread count) and handed to a RealizationSink
// (the HDF5 writer streams them to disk); none is kept.

#include <array>
#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "gpcddp/apps/mpc_controllers.hpp"
#include "gpcddp/apps/scenario.hpp"
#include "gpcddp/ddp/gpc/gpc_system.hpp"
#include "gpcddp/montecarlo/realization_scheduler.hpp"
#include "gpcddp/montecarlo/sample_validation.hpp"

namespace gpcddp::apps {

const std::vector<std::string>& allMethods();

struct OpenLoopPlan {
  Eigen::MatrixXd controls;  ///< m x N
  Eigen::MatrixXd states;    ///< n(K+1) x (N+1) gPC coefficients
  Eigen::VectorXd scaling;   ///< s(p) per knot, as the plan used it
  /// (N+1) x 2: the s(p) estimator's 95 % interval at the plan's states (Monte Carlo; [s, s]
  /// for chi2inv), and chi2inv(p, rank) per knot, the Gaussian reference beside it.
  Eigen::MatrixXd scalingInterval;
  Eigen::VectorXd scalingGaussian;
  double solveTime = 0.0;
  int iterations = 0, outerIterations = 0;
  std::string status;
  double maxViolation = 0.0;
  double relativeStationarity = 0.0;  ///< SolverResult::relativeStationarity
};

struct MethodOutcome {
  std::string name;
  montecarlo::ValidationStatistics statistics;  ///< without the R-sized fields (streamed)
  double reachRate = 0.0;                       ///< among the finite realizations
  /// Over every applied control (gpc_cddp: the plan's one solve). Exact up to 2^20 controls,
  /// then the P-square estimate (montecarlo::RunningMedian).
  double medianSolveTime = 0.0, maxSolveTime = 0.0;
  bool medianExact = true;
  double totalTime = 0.0;
  int problemRealizations = 0;      ///< realizations whose status is not Ok
  int solverIssueRealizations = 0;  ///< some solve failed or ended infeasible (status 1)
  int nonFiniteRealizations = 0;    ///< non-finite state or control (status 2): in no statistic
  /// Receding-horizon methods: how many cycles ended with each mpc::CycleOutcome (0..4).
  std::array<long, mpc::kCycleOutcomes> cycleOutcomes{};
  /// Receding-horizon methods: the longest run of consecutive fallback cycles of a realization
  /// (mpc::longestFallbackRun), the largest over the realizations.
  int longestFallbackRun = 0;
  bool hasPlan = false;
  OpenLoopPlan plan;                          ///< gpc_cddp only
  std::vector<apps::CyclePrediction> cycles;  ///< gpc_mpc_cddp, realization 0
};

struct ExperimentResult {
  Scenario scenario;
  int realizations = 0;
  std::uint64_t seed = 0;
  std::shared_ptr<ddp::GpcSystem> system;
  std::vector<MethodOutcome> methods;
  double totalTime = 0.0;
};

/// Realizations simulated (and streamed) per chunk.
inline constexpr int kRealizationChunk = 256;

/// Receives every method's realizations chunk by chunk, in realization order.
class RealizationSink {
 public:
  virtual ~RealizationSink() = default;
  virtual void beginMethod(const std::string& method) = 0;
  /// chunk[i] is realization first + i; collisions row i its per-knot collision indicators.
  virtual void append(const std::string& method, int first,
                      const std::vector<montecarlo::Realization>& chunk,
                      const Eigen::MatrixXd& collisions) = 0;
};

/// Thrown by runExperiment when `stop` became non-zero (a stop signal): nothing is written.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs the methods (names from allMethods()). progress: draw progress bars on a terminal.
/// stop (optional) is polled after every realization; when non-zero, Interrupted is thrown.
/// sink (optional) receives the realizations as they are done (ExperimentWriter streams them
/// to HDF5). scheduler (optional; default: this process, chunks of kRealizationChunk) decides
/// where realizations are simulated (montecarlo::MpiScheduler: over MPI ranks); where it does
/// not own the results (MPI ranks other than 0) the statistics and the sink stay empty.
ExperimentResult runExperiment(const Scenario& scenario, const std::vector<std::string>& methods,
                               int realizations, std::uint64_t seed, bool progress,
                               const std::atomic<int>* stop = nullptr,
                               RealizationSink* sink = nullptr,
                               montecarlo::RealizationScheduler* scheduler = nullptr);

/// Per knot: the Clopper-Pearson 95 % interval of the plan's p-region coverage by the
/// realizations ((N+1) x 2; 0 x 2 without coverage or without a finite realization).
Eigen::MatrixXd coverageInterval(const MethodOutcome& method);
/// The first knot from which the upper bounds of a coverageInterval() stay below p (the gPC
/// prediction is too narrow from there on), or -1.
int coverageTooNarrowFrom(const Eigen::MatrixXd& coverageInterval, double probability);
/// The knots whose coverage upper bound is below p (ascending; those of a prediction too narrow
/// from some knot on included).
std::vector<int> coverageBelow(const Eigen::MatrixXd& coverageInterval, double probability);
/// Per knot and state ((N+1) x n): the share of a state's gPC variance in the terms of the
/// highest degree r, sum_{|a| = r} c_a^2 gamma_a / sum_{|a| >= 1} c_a^2 gamma_a (0 without
/// variance). Near 0 the expansion has converged in r; a large share says that the terms of
/// degree r + 1 that it drops are likely not small.
Eigen::MatrixXd truncationIndicator(const ddp::GpcSystem& system, const Eigen::MatrixXd& states);

/// The per-method summary table, with warnings on the gPC prediction's validity.
std::string summaryTable(const ExperimentResult& result);

}  // namespace gpcddp::apps
