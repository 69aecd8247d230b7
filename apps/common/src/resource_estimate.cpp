#include "gpcddp/apps/resource_estimate.hpp"

#include "gpcddp/uq/sparse_quadrature.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gpcddp/apps/usage_error.hpp"
#include "gpcddp/ddp/gpc/gpc_system.hpp"

namespace gpcddp::apps {
namespace {

double binomial(long n, long k) {
  double c = 1.0;
  for (long i = 1; i <= k; ++i) c = c * static_cast<double>(n - k + i) / static_cast<double>(i);
  return c;
}

std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

}  // namespace

ResourceEstimate estimateResources(const apps::ExperimentSpec& spec, int threads) {
  ResourceEstimate e;
  const long n = spec.model->stateSize(), m = spec.model->controlSize();
  long noisy = 0;
  for (Eigen::Index i = 0; i < spec.measurementNoiseStd.size(); ++i)
    noisy += spec.measurementNoiseStd[i] > 0.0;
  // The larger of the open-loop plan's system (parameters and uncertain initial states) and a
  // receding-horizon cycle's (parameters and noisy states), as apps::makeGpcSystem builds them.
  const long dp = static_cast<long>(spec.parameters.size());
  const long initial = static_cast<long>(spec.initialStates.size());
  const bool openLoopLarger = initial >= noisy;
  e.germs = dp + std::max(initial, noisy);
  e.terms = static_cast<long>(binomial(e.germs + spec.degree, spec.degree));
  e.expandedSize = n * e.terms;
  e.nodes = 1.0;
  // Each noisy state's germ gets the points of the last parameter, as in apps::makeGpcSystem.
  const int noisePoints = dp == 0 ? ddp::GpcSettings::kDefaultQuadraturePoints
                                  : spec.quadraturePoints[static_cast<std::size_t>(dp - 1)];
  if (spec.quadratureRule == ddp::QuadratureKind::Smolyak) {
    // The grid itself: cheap to build next to what it is used for.
    std::vector<uq::PolynomialFamily> families;
    for (const auto& p : spec.parameters) families.push_back(p.family());
    if (openLoopLarger)
      for (const auto& x : spec.initialStates) families.push_back(x.variable.family());
    else
      for (long i = 0; i < noisy; ++i) families.push_back(uq::PolynomialFamily::hermite());
    e.nodes = uq::SparseQuadrature(families, spec.sparseLevel, spec.sparseSequence).size();
  } else {
    for (long i = 0; i < dp; ++i) e.nodes *= spec.quadraturePoints[static_cast<std::size_t>(i)];
    if (openLoopLarger)
      for (std::size_t i = static_cast<std::size_t>(dp); i < spec.quadraturePoints.size(); ++i)
        e.nodes *= spec.quadraturePoints[i];
    else
      for (long i = 0; i < noisy; ++i) e.nodes *= noisePoints;
  }
  const double ne = static_cast<double>(e.expandedSize);
  const double rows = static_cast<double>(spec.obstacles.size() + 2 * spec.stateBounds.size());
  // Per knot: the Jacobians, value-function, cost and constraint Hessians and the solver's
  // copies (about 10 n_e^2, measured: 76 KB per knot for the robot's n_e = 30), the gains and the
  // constraint Jacobians, and the model's values and Jacobians at every node.
  const double knotDoubles = 10.0 * ne * ne + 3.0 * ne * static_cast<double>(m) + 4.0 * rows * ne +
                             e.nodes * static_cast<double>(n * (n + m + 2));
  const double knots = spec.horizon + 1.0 + threads * (spec.predictionHorizon + 1.0);
  e.memoryBytes = 8.0 * knotDoubles * knots;
  // Per knot and iteration: the dense backward pass (n_e^3) and the projections at every node.
  // The Monte Carlo s(p) (if chosen) evaluates every germ sample's position at every knot
  // (measured: 10^7 samples made the robot's MPC steps 0.4-1 s).
  const double positions = static_cast<double>(spec.positions.size());
  const double scaling = spec.scaling == apps::ScalingSource::MonteCarlo
                             ? static_cast<double>(spec.scalingOptions.samples) * positions
                             : 0.0;
  const double knotOperations = ne * ne * ne +
                                e.nodes * static_cast<double>(n * (n + m)) * e.terms +
                                rows * ne * ne + scaling;
  e.openLoopSecondsPerIteration = spec.horizon * knotOperations / kNominalOperationsPerSecond;
  e.mpcSecondsPerStep = spec.predictionHorizon * knotOperations * spec.mpcSolver.maxIterations /
                        kNominalOperationsPerSecond;
  return e;
}

void requireAffordable(const apps::ExperimentSpec& spec, int threads, bool force) {
  if (force) return;
  const ResourceEstimate e = estimateResources(spec, threads);
  const std::string sizes =
      " (N = " + std::to_string(spec.horizon) + ", H = " + std::to_string(spec.predictionHorizon) +
      ", order = " + std::to_string(spec.degree) + ", " + std::to_string(e.germs) + " germs, " +
      std::to_string(spec.obstacles.size()) + " obstacles, " + std::to_string(threads) +
      " threads: " + std::to_string(e.terms) + " terms, " + format("%.0f", e.nodes) +
      " quadrature nodes, expanded state " + std::to_string(e.expandedSize) + ")";
  const std::string hint = "; pass --force to run it anyway";
  if (e.memoryBytes > kMemoryLimitBytes)
    throw UsageError(
        "N, H, order, quadrature_points, the uncertain parameters and noisy states "
        "(measurement_noise_std), the obstacles and --threads need about " +
        format("%.2f", e.memoryBytes / (1024.0 * 1024 * 1024)) + " GiB" + sizes +
        ", above the limit of " + format("%.0f", kMemoryLimitBytes / (1024.0 * 1024 * 1024)) +
        " GiB" + hint);
  if (e.openLoopSecondsPerIteration > kOpenLoopIterationLimitSeconds)
    throw UsageError(
        "N, order, quadrature_points, the germs, the obstacles and scaling make "
        "one open-loop iteration about " +
        format("%.3g", e.openLoopSecondsPerIteration) + " s" + sizes + ", above the limit of " +
        format("%g", kOpenLoopIterationLimitSeconds) + " s" + hint);
  if (e.mpcSecondsPerStep > kMpcStepLimitSeconds)
    throw UsageError(
        "H, order, quadrature_points, the germs, the obstacles, scaling and "
        "solver.mpc_max_iterations make one MPC step about " +
        format("%.3g", e.mpcSecondsPerStep) + " s" + sizes + ", above the limit of " +
        format("%g", kMpcStepLimitSeconds) + " s" + hint);
}

}  // namespace gpcddp::apps
