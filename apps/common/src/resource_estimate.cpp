#include "gpcddp/apps/resource_estimate.hpp"

#include <cmath>
#include <cstdio>

#include "gpcddp/apps/usage_error.hpp"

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

ResourceEstimate estimateResources(const mpc::ExperimentSpec& spec, int threads) {
  ResourceEstimate e;
  const long n = spec.model->stateSize(), m = spec.model->controlSize();
  long noisy = 0;
  for (Eigen::Index i = 0; i < spec.measurementNoiseStd.size(); ++i)
    noisy += spec.measurementNoiseStd[i] > 0.0;
  e.germs = static_cast<long>(spec.quadraturePoints.size()) + noisy;
  e.terms = static_cast<long>(binomial(e.germs + spec.degree, spec.degree));
  e.expandedSize = n * e.terms;
  e.nodes = 1.0;
  for (int q : spec.quadraturePoints) e.nodes *= q;
  for (long i = 0; i < noisy; ++i) e.nodes *= spec.quadraturePoints.empty() ? 5 : spec.quadraturePoints.back();
  const double ne = static_cast<double>(e.expandedSize);
  const double rows = static_cast<double>(spec.obstacles.size() + 2 * spec.stateBounds.size());
  // Per knot: the Jacobians, value-function and cost Hessians (n_e^2 each), the gains and the
  // constraint Jacobians, and the model's values and Jacobians at every node.
  const double knotDoubles = 5.0 * ne * ne + 3.0 * ne * static_cast<double>(m) + 2.0 * rows * ne +
                             e.nodes * static_cast<double>(n * (n + m + 2));
  const double knots = spec.horizon + 1.0 + threads * (spec.predictionHorizon + 1.0);
  e.memoryBytes = 8.0 * knotDoubles * knots;
  // Per knot and iteration: the dense backward pass (n_e^3) and the projections at every node.
  const double knotOperations =
      ne * ne * ne + e.nodes * static_cast<double>(n * (n + m)) * static_cast<double>(e.terms);
  e.openLoopSecondsPerIteration = spec.horizon * knotOperations / kNominalOperationsPerSecond;
  e.mpcSecondsPerStep = spec.predictionHorizon * knotOperations *
                        spec.mpcSolver.maxIterations / kNominalOperationsPerSecond;
  return e;
}

void requireAffordable(const mpc::ExperimentSpec& spec, int threads, bool force) {
  if (force) return;
  const ResourceEstimate e = estimateResources(spec, threads);
  const std::string sizes = " (N = " + std::to_string(spec.horizon) +
                            ", H = " + std::to_string(spec.predictionHorizon) +
                            ", order = " + std::to_string(spec.degree) + ": " +
                            std::to_string(e.terms) + " terms, " + format("%.0f", e.nodes) +
                            " quadrature nodes, expanded state " +
                            std::to_string(e.expandedSize) + ")";
  const std::string hint = "; pass --force to run it anyway";
  if (e.memoryBytes > kMemoryLimitBytes)
    throw UsageError("N, H, order and quadrature_points need about " +
                     format("%.1f", e.memoryBytes / (1024.0 * 1024 * 1024)) +
                     " GiB" + sizes + ", above the limit of " +
                     format("%.0f", kMemoryLimitBytes / (1024.0 * 1024 * 1024)) + " GiB" + hint);
  if (e.openLoopSecondsPerIteration > kOpenLoopIterationLimitSeconds)
    throw UsageError("N, order and quadrature_points make one open-loop iteration about " +
                     format("%.3g", e.openLoopSecondsPerIteration) + " s" + sizes +
                     ", above the limit of " + format("%g", kOpenLoopIterationLimitSeconds) +
                     " s" + hint);
  if (e.mpcSecondsPerStep > kMpcStepLimitSeconds)
    throw UsageError("H, order, quadrature_points and solver.mpc_max_iterations make one MPC "
                     "step about " +
                     format("%.3g", e.mpcSecondsPerStep) + " s" + sizes +
                     ", above the limit of " + format("%g", kMpcStepLimitSeconds) + " s" + hint);
}

}  // namespace gpcddp::apps
