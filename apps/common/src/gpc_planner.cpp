#include "gpcddp/apps/gpc_planner.hpp"

#include <algorithm>

#include "gpcddp/gpc/measurement_noise.hpp"
#include "gpcddp/montecarlo/monte_carlo_scaling.hpp"

namespace gpcddp::apps {

GermLayout germLayout(const ExperimentSpec& spec, GermSet germs) {
  GermLayout g;
  if (germs == GermSet::OpenLoop) {
    g.initialStates = spec.initialStates;
    g.points = spec.quadraturePoints;  // one entry per parameter and uncertain initial state
    return g;
  }
  // The parameters' points (a spec built in code may leave them empty: the defaults).
  const std::size_t dp = std::min(spec.parameters.size(), spec.quadraturePoints.size());
  g.points.assign(spec.quadraturePoints.begin(),
                  spec.quadraturePoints.begin() + static_cast<std::ptrdiff_t>(dp));
  // The state given the measurement: measured value + noise std * xi (a reset sets the mean
  // from the measurement, see initialCoefficients).
  g.initialStates = gpc::measurementNoiseStates(spec.measurementNoiseStd);
  for (std::size_t i = 0; i < g.initialStates.size(); ++i)
    g.points.push_back(g.points.empty() ? ddp::GpcSettings::kDefaultQuadraturePoints
                                        : g.points.back());
  return g;
}

std::shared_ptr<ddp::GpcSystem> makeGpcSystem(const ExperimentSpec& spec, GermSet germs) {
  GermLayout g = germLayout(spec, germs);
  ddp::GpcSettings settings{spec.degree, std::move(g.points)};
  settings.quadrature = spec.quadratureRule;
  settings.sparseLevel = spec.sparseLevel;
  settings.sparseSequence = spec.sparseSequence;
  return std::make_shared<ddp::GpcSystem>(spec.model, spec.parameters, std::move(g.initialStates),
                                          settings);
}

std::shared_ptr<ddp::ConfidenceScaling> makeScaling(const ExperimentSpec& spec,
                                                    const ddp::GpcSystem& system,
                                                    const ddp::SolverOptions& options,
                                                    std::uint64_t seed,
                                                    const ddp::ConfidenceScaling* germs) {
  if (spec.scaling == ScalingSource::MonteCarlo) {
    // A neighbour knot's estimate serves a receding horizon's shift; within a solve that
    // refreshes repeatedly it would make s depend on the path of the iterates.
    montecarlo::MonteCarloScalingOptions o = spec.scalingOptions;
    const bool recedingHorizon =
        options.refreshConstants == ddp::SolverOptions::ConstantsRefresh::OncePerSolve;
    o.reuseNeighbours = recedingHorizon;
    // A cycle refreshes once for its solve and, when the plan is infeasible, once per fallback
    // candidate and once more to return to the chosen one: four generations cover a cycle.
    if (recedingHorizon) o.reuseGenerations = 4;
    if (!recedingHorizon) o.samples = spec.openLoopSamples();
    const auto* shared = dynamic_cast<const montecarlo::MonteCarloScaling*>(germs);
    if (shared && shared->sharesGermsWith(o))
      return std::make_shared<montecarlo::MonteCarloScaling>(*shared, o);
    return std::make_shared<montecarlo::MonteCarloScaling>(system, o, seed);
  }
  return std::make_shared<ddp::GaussianScaling>();
}

// The solver accepts a constraint violation up to its tolerance; in the distance form that is a
// length, so the radii grow by it and a converged plan keeps the confidence region outside the
// true obstacle rather than up to a tolerance inside it (the state bounds narrow by it likewise).
gpc::GpcProblemSettings gpcProblemSettings(const ExperimentSpec& spec, const ddp::GpcSystem& system,
                                           const ddp::SolverOptions& options, std::uint64_t seed,
                                           const ddp::ConfidenceScaling* germs, double margin) {
  gpc::GpcProblemSettings s;
  s.stateWeight = spec.stateWeight;
  s.terminalWeight = spec.terminalWeight;
  s.controlWeight = spec.controlWeight;
  s.controlReference = spec.controlReference;
  s.target = spec.goal;
  s.controlLower = spec.controlLower;
  s.controlUpper = spec.controlUpper;
  s.positions = spec.positions;
  s.obstacles = spec.obstacles;
  s.stateBounds = spec.stateBounds;
  s.probability = spec.probability;
  if (!spec.obstacles.empty()) s.scaling = makeScaling(spec, system, options, seed, germs);
  s.margin = spec.backOff ? std::max(margin, options.constraintTolerance) : 0.0;
  s.scalingRelaxation = spec.scalingRelaxation;
  s.obstacleForm = spec.obstacleForm;
  s.boundOrder = spec.lambdaBoundOrder;
  return s;
}

gpc::GpcProblem makeGpcProblem(const ExperimentSpec& spec,
                               std::shared_ptr<const ddp::GpcSystem> system, int horizon,
                               const ddp::SolverOptions& options, std::uint64_t seed,
                               const ddp::ConfidenceScaling* germs, double margin) {
  const gpc::GpcProblemSettings settings =
      gpcProblemSettings(spec, *system, options, seed, germs, margin);
  return gpc::GpcProblem(std::move(system), settings, horizon);
}

std::shared_ptr<const mpc::GuidePath> makeGuidePath(const ExperimentSpec& spec) {
  auto path = mpc::GuidePath::plan(spec.positionOf(spec.x0), spec.positionOf(spec.goal),
                                   spec.obstacles, spec.guideSettings);
  if (!path) return nullptr;
  return std::make_shared<const mpc::GuidePath>(std::move(*path));
}

VectorXd guideTarget(const ExperimentSpec& spec, const mpc::GuidePath& guide, const VectorXd& state,
                     double& progress) {
  const VectorXd aim =
      guide.aimFrom(spec.positionOf(state), progress, spec.obstacles, spec.guideSettings);
  VectorXd target = spec.goal;
  for (Eigen::Index a = 0; a < aim.size(); ++a)
    target[spec.positions[static_cast<std::size_t>(a)]] = aim[a];
  return target;
}

}  // namespace gpcddp::apps
