#pragma once
// The paper's experiment (Section IV) for one scenario: the three methods
//   gpc_cddp      gPC CDDP over the full horizon N, applied open loop,
//   gpc_mpc_cddp  gPC MPC CDDP (receding horizon H),
//   mpc_cddp      deterministic MPC CDDP (mean parameters, plain radii),
// each run on R closed-loop realizations of the true model (parameters sampled per realization,
// the same parameters for every method), with the statistics the summary and the HDF5 file hold.

#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "gpcddp/apps/scenario.hpp"
#include "gpcddp/ddp/gpc/gpc_system.hpp"
#include "gpcddp/montecarlo/sample_validation.hpp"
#include "gpcddp/mpc/receding_horizon.hpp"

namespace gpcddp::apps {

const std::vector<std::string>& allMethods();

struct OpenLoopPlan {
  Eigen::MatrixXd controls;  ///< m x N
  Eigen::MatrixXd states;    ///< n(K+1) x (N+1) gPC coefficients
  Eigen::VectorXd scaling;   ///< s(p) per knot
  double solveTime = 0.0;
  int iterations = 0;
  std::string status;
  double maxViolation = 0.0;
};

struct MethodOutcome {
  std::string name;
  std::vector<montecarlo::Realization> realizations;
  montecarlo::ValidationStatistics statistics;
  double reachRate = 0.0;
  double medianSolveTime = 0.0, maxSolveTime = 0.0;
  double totalTime = 0.0;
  int problemRealizations = 0;  ///< realizations whose status is not Ok
  bool hasPlan = false;
  OpenLoopPlan plan;                         ///< gpc_cddp only
  std::vector<mpc::CyclePrediction> cycles;  ///< gpc_mpc_cddp, realization 0
};

struct ExperimentResult {
  Scenario scenario;
  int realizations = 0;
  std::uint64_t seed = 0;
  std::shared_ptr<ddp::GpcSystem> system;
  std::vector<MethodOutcome> methods;
  double totalTime = 0.0;
};

/// Thrown by runExperiment when `stop` became true (e.g. on SIGINT): nothing is written.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs the methods (names from allMethods()). progress: draw progress bars on a terminal.
/// stop (optional) is polled after every realization; when set, Interrupted is thrown.
ExperimentResult runExperiment(const Scenario& scenario, const std::vector<std::string>& methods,
                               int realizations, std::uint64_t seed, bool progress,
                               const std::atomic<bool>* stop = nullptr);

/// Writes the HDF5 layout documented in the README (atomically: temporary name, then rename).
void writeResults(const std::string& path, const ExperimentResult& result);

/// The per-method summary table.
std::string summaryTable(const ExperimentResult& result);

}  // namespace gpcddp::apps
