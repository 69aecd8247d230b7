#include "gpcddp/apps/gpc_planner.hpp"

#include <algorithm>

#include "gpcddp/ddp/gpc/gpc_cost.hpp"
#include "gpcddp/ddp/gpc/gpc_dynamics.hpp"
#include "gpcddp/ddp/gpc/state_bound_chance_constraint.hpp"
#include "gpcddp/ddp/quadratic_tracking_cost.hpp"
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
  for (Eigen::Index i = 0; i < spec.measurementNoiseStd.size(); ++i)
    if (spec.measurementNoiseStd[i] > 0.0) {
      // The state given the measurement: measured value + noise std * xi (a reset sets the mean
      // from the measurement, see initialCoefficients).
      g.initialStates.push_back(
          {static_cast<int>(i), uq::RandomVariable::normal(0.0, spec.measurementNoiseStd[i])});
      g.points.push_back(g.points.empty() ? ddp::GpcSettings::kDefaultQuadraturePoints
                                          : g.points.back());
    }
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

namespace {
// The solver accepts a constraint violation up to its tolerance; in the distance form that is a
// length, so the radii grow by it and a converged plan keeps the confidence region outside the
// true obstacle rather than up to a tolerance inside it (the state bounds narrow by it likewise).
std::shared_ptr<ddp::GpcChanceConstraints> makeConstraints(
    const ExperimentSpec& spec, const std::shared_ptr<const ddp::GpcSystem>& system,
    const std::shared_ptr<ddp::ConfidenceScaling>& scaling, double tolerance) {
  if (spec.obstacles.empty()) return nullptr;
  auto c = std::make_shared<ddp::GpcChanceConstraints>(
      system, spec.positions, ddp::inflatedObstacles(spec.obstacles, tolerance), spec.probability,
      scaling);
  c->setScalingRelaxation(spec.scalingRelaxation);
  c->setForm(spec.obstacleForm);
  c->setBoundOrder(spec.lambdaBoundOrder);
  return c;
}
}  // namespace

GpcProblem::GpcProblem(const ExperimentSpec& spec, std::shared_ptr<const ddp::GpcSystem> system,
                       int horizon, const ddp::SolverOptions& options, std::uint64_t seed,
                       const ddp::ConfidenceScaling* germs, double margin)
    : system_(std::move(system)),
      cost_(ddp::makeExpectedCost(*system_, spec.stateWeight, spec.terminalWeight,
                                  spec.controlWeight, spec.goal)),
      expandedTarget_(VectorXd::Zero(system_->expandedSize())),
      scaling_(spec.obstacles.empty() ? nullptr
                                      : makeScaling(spec, *system_, options, seed, germs)) {
  const double grow = spec.backOff ? std::max(margin, options.constraintTolerance) : 0.0;
  constraints_ = makeConstraints(spec, system_, scaling_, grow);
  if (spec.controlReference.size() > 0) cost_->setControlReference(spec.controlReference);
  problem_.dynamics = std::make_shared<ddp::GpcDynamics>(system_);
  problem_.cost = cost_;
  if (constraints_) problem_.constraints.push_back(constraints_);
  if (!spec.stateBounds.empty())
    problem_.constraints.push_back(std::make_shared<ddp::GpcStateBoundConstraints>(
        system_, ddp::tightenedStateBounds(spec.stateBounds, grow), spec.probability));
  problem_.controlLower = spec.controlLower;
  problem_.controlUpper = spec.controlUpper;
  problem_.horizon = horizon;
}

void GpcProblem::setTarget(const VectorXd& x) {
  for (int i = 0; i < system_->stateSize(); ++i) expandedTarget_[system_->index(i, 0)] = x[i];
  cost_->setDesiredColumn(0, expandedTarget_);
}

GpcPlanner::GpcPlanner(const ExperimentSpec& spec, std::shared_ptr<const ddp::GpcSystem> system,
                       int horizon, const ddp::SolverOptions& options, std::uint64_t seed,
                       const ddp::ConfidenceScaling* germs, double margin)
    : problem_(spec, std::move(system), horizon, options, seed, germs, margin),
      solver_(problem_.problem(), options) {}

const ddp::SolverResult& GpcPlanner::solve(const VectorXd& X0, const MatrixXd& controls) {
  return solver_.solve(X0, controls);
}

std::shared_ptr<const mpc::GuidePath> makeGuidePath(const ExperimentSpec& spec) {
  auto path = mpc::GuidePath::plan(spec.positionOf(spec.x0), spec.positionOf(spec.goal),
                                   spec.obstacles, spec.guideSettings);
  if (!path) return nullptr;
  return std::make_shared<const mpc::GuidePath>(std::move(*path));
}

VectorXd guideTarget(const ExperimentSpec& spec, const mpc::GuidePath& guide, const VectorXd& state,
                     double& progress) {
  const mpc::GuidePathSettings& settings = spec.guideSettings;
  const VectorXd z = spec.positionOf(state);
  progress = guide.project(z, progress);
  const double ahead = guide.visibleAhead(z, progress, spec.obstacles, settings.clearance,
                                          settings.resolution, settings.lookahead);
  const VectorXd carrot = guide.pointAt(ahead);
  // The target lies in the carrot's direction at the whole remaining way's distance (through
  // the carrot, then along the path): the quadratic cost then pulls as hard as the goal would
  // at that distance, instead of slowing down for the corner; where the goal is in sight it is
  // the goal itself.
  // A lookahead bounds that distance as it bounds the carrot's.
  const double sight = (carrot - z).norm();
  double remaining = sight + guide.length() - ahead;
  if (settings.lookahead > 0.0)
    remaining = std::min(remaining, std::max(sight, settings.lookahead));
  const VectorXd aim = sight > 1e-9 ? VectorXd(z + (remaining / sight) * (carrot - z)) : carrot;
  VectorXd target = spec.goal;
  for (Eigen::Index a = 0; a < aim.size(); ++a)
    target[spec.positions[static_cast<std::size_t>(a)]] = aim[a];
  return target;
}

}  // namespace gpcddp::apps
