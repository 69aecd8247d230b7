#include "gpcddp/apps/resource_estimate.hpp"

#include "gpcddp/uq/sparse_quadrature.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gpcddp/apps/gpc_planner.hpp"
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

// Germs, terms, expanded state and nodes of the gPC system apps::makeGpcSystem builds.
SystemSize systemSize(const apps::ExperimentSpec& spec, GermSet germs) {
  const GermLayout g = germLayout(spec, germs);
  SystemSize z;
  const long n = spec.model->stateSize();
  z.germs = static_cast<long>(spec.parameters.size() + g.initialStates.size());
  z.terms = static_cast<long>(binomial(z.germs + spec.degree, spec.degree));
  z.expandedSize = n * z.terms;
  z.nodes = 1.0;
  if (spec.quadratureRule == ddp::QuadratureKind::Smolyak) {
    // The grid itself: cheap to build next to what it is used for.
    std::vector<uq::PolynomialFamily> families;
    for (const auto& p : spec.parameters) families.push_back(p.family());
    for (const auto& x : g.initialStates) families.push_back(x.variable.family());
    z.nodes = uq::SparseQuadrature(families, spec.sparseLevel, spec.sparseSequence).size();
  } else {
    for (int q : g.points) z.nodes *= q;
  }
  return z;
}

}  // namespace

ResourceEstimate estimateResources(const apps::ExperimentSpec& spec, int threads) {
  ResourceEstimate e;
  const long n = spec.model->stateSize(), m = spec.model->controlSize();
  // The open-loop plan's system (parameters and uncertain initial states) and a
  // receding-horizon cycle's (parameters and noisy states).
  e.openLoop = systemSize(spec, GermSet::OpenLoop);
  e.recedingHorizon = systemSize(spec, GermSet::RecedingHorizon);
  const double rows = static_cast<double>(spec.obstacles.size() + 2 * spec.stateBounds.size());
  // Per knot: the Jacobians, value-function, cost and constraint Hessians and the solver's
  // copies (about 10 n_e^2, measured: 76 KB per knot for the robot's n_e = 30), the gains and the
  // constraint Jacobians, and the model's values and Jacobians at every node.
  auto knotDoubles = [&](const SystemSize& z) {
    const double ne = static_cast<double>(z.expandedSize);
    return 10.0 * ne * ne + 3.0 * ne * static_cast<double>(m) + 4.0 * rows * ne +
           z.nodes * static_cast<double>(n * (n + m + 2));
  };
  // Each planner's gPC dynamics also tabulate two (K+1)^2 x Q products of the basis at the nodes
  // (measured: 13 GB for d = 6, r = 3 on the 7-point tensor rule); the open-loop planner and one
  // per thread's receding horizon.
  auto tables = [](const SystemSize& z) {
    return 2.0 * static_cast<double>(z.terms) * static_cast<double>(z.terms) * z.nodes;
  };
  e.memoryBytes = 8.0 * (knotDoubles(e.openLoop) * (spec.horizon + 1.0) + tables(e.openLoop) +
                         (knotDoubles(e.recedingHorizon) * (spec.predictionHorizon + 1.0) +
                          tables(e.recedingHorizon)) *
                             threads);
  // Per knot and iteration: the dense backward pass (n_e^3) and the projections at every node.
  // The Monte Carlo s(p) (if chosen) evaluates every germ sample's position at every knot
  // (measured: 10^7 samples made the robot's MPC steps 0.4-1 s).
  const double positions = static_cast<double>(spec.positions.size());
  const double scaling = spec.scaling == apps::ScalingSource::MonteCarlo
                             ? static_cast<double>(spec.scalingOptions.samples) * positions
                             : 0.0;
  auto knotOperations = [&](const SystemSize& z) {
    const double ne = static_cast<double>(z.expandedSize);
    return ne * ne * ne + z.nodes * static_cast<double>(n * (n + m)) * z.terms + rows * ne * ne +
           scaling;
  };
  e.openLoopSecondsPerIteration =
      spec.horizon * knotOperations(e.openLoop) / kNominalOperationsPerSecond;
  e.mpcSecondsPerStep = spec.predictionHorizon * knotOperations(e.recedingHorizon) *
                        spec.mpcSolver.maxIterations / kNominalOperationsPerSecond;
  return e;
}

void requireAffordable(const apps::ExperimentSpec& spec, int threads, bool force,
                       const std::vector<std::string>& methods) {
  if (force) return;
  const ResourceEstimate e = estimateResources(spec, threads);
  auto sizes = [&](const SystemSize& z, const char* which) {
    return std::string(" (") + which + ": N = " + std::to_string(spec.horizon) +
           ", H = " + std::to_string(spec.predictionHorizon) +
           ", order = " + std::to_string(spec.degree) + ", " + std::to_string(z.germs) +
           " germs, " + std::to_string(spec.obstacles.size()) + " obstacles, " +
           std::to_string(threads) + " threads: " + std::to_string(z.terms) + " terms, " +
           format("%.0f", z.nodes) + " quadrature nodes, expanded state " +
           std::to_string(z.expandedSize) + ")";
  };
  const bool anyMpc =
      methods.empty() || std::any_of(methods.begin(), methods.end(),
                                     [](const std::string& m) { return m != "gpc_cddp"; });
  const bool openLoop =
      methods.empty() || std::find(methods.begin(), methods.end(), "gpc_cddp") != methods.end();
  const std::string hint = "; pass --force to run it anyway";
  if (e.memoryBytes > kMemoryLimitBytes)
    throw UsageError(
        "N, H, order, quadrature_points, the uncertain parameters, initial states "
        "(initial_state_uncertainty) and noisy states (measurement_noise_std), the obstacles "
        "and --threads need about " +
        format("%.2f", e.memoryBytes / (1024.0 * 1024 * 1024)) + " GiB" +
        sizes(e.openLoop, "open loop") + ", above the limit of " +
        format("%.0f", kMemoryLimitBytes / (1024.0 * 1024 * 1024)) + " GiB" + hint);
  if (openLoop && e.openLoopSecondsPerIteration > kOpenLoopIterationLimitSeconds)
    throw UsageError(
        "N, order, quadrature_points, the germs (parameters and initial_state_uncertainty), "
        "the obstacles and scaling make one open-loop iteration about " +
        format("%.3g", e.openLoopSecondsPerIteration) + " s" + sizes(e.openLoop, "open loop") +
        ", above the limit of " + format("%g", kOpenLoopIterationLimitSeconds) + " s" + hint);
  if (anyMpc && e.mpcSecondsPerStep > kMpcStepLimitSeconds)
    throw UsageError(
        "H, order, quadrature_points, the germs (parameters and measurement_noise_std), the "
        "obstacles, scaling and solver.mpc_max_iterations make one MPC step about " +
        format("%.3g", e.mpcSecondsPerStep) + " s" + sizes(e.recedingHorizon, "receding horizon") +
        ", above the limit of " + format("%g", kMpcStepLimitSeconds) + " s" + hint);
}

}  // namespace gpcddp::apps
