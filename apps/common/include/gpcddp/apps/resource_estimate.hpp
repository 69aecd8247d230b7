#pragma once
// What a scenario will cost, estimated from its sizes before anything runs, so that a value in
// range that would exhaust the machine (N = 100 000, 40 quadrature points per germ, order 6) is
// refused up front instead of after minutes and gigabytes. The estimates are upper bounds of
// the solver's work (every iteration of the budget) and of its memory, in "operations" of a
// nominal 1e9 per second and thread (half this code's measured rate: a loaded machine); see
// docs/testing.md (Reliability) for the limits.

#include <string>
#include <vector>

#include "gpcddp/apps/experiment_spec.hpp"

namespace gpcddp::apps {

/// The sizes of one gPC system.
struct SystemSize {
  long germs = 0;          ///< d
  long terms = 0;          ///< K + 1 = C(d + r, r)
  long expandedSize = 0;   ///< n (K + 1)
  double nodes = 0.0;      ///< quadrature nodes
};

struct ResourceEstimate {
  SystemSize openLoop;         ///< the plan's: parameters and uncertain initial states
  SystemSize recedingHorizon;  ///< a cycle's: parameters and noisy states
  double memoryBytes = 0;  ///< solver workspaces of the open loop and of `threads` MPC loops
  double openLoopSecondsPerIteration = 0;  ///< gPC CDDP over N, one DDP iteration
  double mpcSecondsPerStep = 0;            ///< one receding-horizon cycle at its full budget
};

/// Limits above which the programs refuse to start without --force.
inline constexpr double kMemoryLimitBytes = 4.0 * 1024 * 1024 * 1024;
inline constexpr double kOpenLoopIterationLimitSeconds = 1.0;
inline constexpr double kMpcStepLimitSeconds = 0.5;
inline constexpr double kNominalOperationsPerSecond = 1e9;

ResourceEstimate estimateResources(const apps::ExperimentSpec& spec, int threads);

/// Throws UsageError naming the fields that drive an estimate above its limit, with the
/// estimate and the limit, unless `force`. methods (empty: all) select the limits that apply:
/// the open-loop iteration for gpc_cddp, the MPC step for the receding-horizon methods.
void requireAffordable(const apps::ExperimentSpec& spec, int threads, bool force,
                       const std::vector<std::string>& methods = {});

}  // namespace gpcddp::apps
