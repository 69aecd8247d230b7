#include "gpcddp/apps/mpc_controllers.hpp"

#include <boost/random/normal_distribution.hpp>
#include <chrono>

#include "gpcddp/ddp/ball_obstacle_constraint.hpp"
#include "gpcddp/ddp/quadratic_tracking_cost.hpp"
#include "gpcddp/ddp/state_bound_constraint.hpp"
#include "gpcddp/montecarlo/random_stream.hpp"

namespace gpcddp::apps {
namespace {

// The gPC MPC's cycles accept plans up to its back-off margin (its radii are grown by it), and
// a solve that spends its budget outside the margin returns its last iterate within it.
ddp::SolverOptions gpcCycleSolverOptions(const ExperimentSpec& spec) {
  ddp::SolverOptions o = spec.mpcSolver;
  o.anytimeTolerance = spec.mpcAnytime ? spec.mpcMargin() : 0.0;
  return o;
}

mpc::RecedingHorizonOptions gpcCycleOptions(const ExperimentSpec& spec) {
  mpc::RecedingHorizonOptions o = spec.recedingHorizonOptions();
  o.acceptanceTolerance = spec.mpcMargin();
  return o;
}

mpc::RecedingHorizonOptions baselineCycleOptions(const ExperimentSpec& spec) {
  mpc::RecedingHorizonOptions o = spec.recedingHorizonOptions();
  o.selectPlans = spec.baselineSelectPlans;
  return o;
}

bool hasNoise(const ExperimentSpec& spec) {
  return spec.measurementNoiseStd.size() > 0 && spec.measurementNoiseStd.maxCoeff() > 0.0;
}

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

VectorXd measuredState(const ExperimentSpec& spec, std::uint64_t seed, int realization, int k,
                       const VectorXd& x) {
  VectorXd measured = x;
  if (!hasNoise(spec)) return measured;
  // One stream per (realization, knot): the draw does not depend on which thread runs it.
  montecarlo::RandomStream stream(seed, static_cast<std::uint64_t>(realization) * 1000003ull + k,
                                  montecarlo::StreamPurpose::Noise);
  boost::random::normal_distribution<double> n01;
  for (Eigen::Index i = 0; i < x.size(); ++i)
    measured[i] += spec.measurementNoiseStd[i] * n01(stream);
  return measured;
}

MatrixXd initialControls(const ExperimentSpec& spec, int horizon) {
  return spec.initialControl.replicate(1, horizon);
}

MatrixXd safeControls(const ExperimentSpec& spec, int horizon) {
  return (spec.safeControl.size() > 0 ? spec.safeControl : spec.initialControl)
      .replicate(1, horizon);
}

GpcMpcController::GpcMpcController(const ExperimentSpec& spec, std::uint64_t seed, int realization,
                                   std::vector<CyclePrediction>* cycles,
                                   const ddp::SolverResult* initialPlan,
                                   const ddp::ConfidenceScaling* germs)
    : RecedingHorizonInstance(spec, seed, realization),
      controller_(makeGpcProblem(spec, makeGpcSystem(spec, GermSet::RecedingHorizon),
                                 spec.predictionHorizon, gpcCycleSolverOptions(spec), seed, germs,
                                 spec.mpcMargin()),
                  gpcCycleSolverOptions(spec), initialControls(spec, spec.predictionHorizon),
                  safeControls(spec, spec.predictionHorizon), gpcCycleOptions(spec), initialPlan),
      cycles_(cycles) {}

double GpcMpcController::control(int k, const VectorXd& x, VectorXd& u) {
  const auto start = std::chrono::steady_clock::now();
  const VectorXd measured = measuredState(spec_, seed_, realization_, k, x);
  if (spec_.guidePath)
    controller_.setTarget(guideTarget(spec_, *spec_.guidePath, measured, progress_));
  u = controller_.control(measured);
  if (cycles_) {
    const ddp::SolverResult& r = controller_.lastResult();
    const ddp::GpcSystem& system = controller_.system();
    CyclePrediction c;
    const MatrixXd& states = controller_.predictedStates();
    c.mean.resize(system.stateSize(), states.cols());
    for (Eigen::Index j = 0; j < states.cols(); ++j) {
      c.mean.col(j) = system.mean(states.col(j));
      c.covariance.push_back(system.covariance(states.col(j)));
      c.sobolTotal.push_back(system.sobolIndices(states.col(j)).total);
    }
    c.scaling = spec_.obstacles.empty() ? VectorXd::Zero(states.cols())
                                        : controller_.problem().constraints()->scalingPerKnot();
    c.solverStatus = static_cast<int>(r.status);
    c.outcome = static_cast<int>(controller_.outcome());
    cycles_->push_back(std::move(c));
  }
  return secondsSince(start);
}

std::shared_ptr<ddp::QuadraticTrackingCost> makeDeterministicCost(const ExperimentSpec& spec) {
  auto cost = std::make_shared<ddp::QuadraticTrackingCost>(spec.stateWeight, spec.terminalWeight,
                                                           spec.controlWeight, spec.goal);
  if (spec.controlReference.size() > 0) cost->setControlReference(spec.controlReference);
  return cost;
}

ddp::OptimalControlProblem makeDeterministicProblem(const ExperimentSpec& spec, int horizon,
                                                    std::shared_ptr<const ddp::Cost> cost) {
  ddp::OptimalControlProblem p;
  p.dynamics = std::make_shared<ddp::FixedParameterDynamics>(spec.model, spec.meanParameters());
  p.cost = cost ? std::move(cost) : makeDeterministicCost(spec);
  // Radii grown by the solver's tolerance on the violation (a length in the distance form).
  const double grow = spec.backOff ? spec.mpcSolver.constraintTolerance : 0.0;
  for (const auto& o : ddp::inflatedObstacles(spec.obstacles, grow))
    p.constraints.push_back(
        std::make_shared<ddp::BallObstacleConstraint>(spec.positions, o.center, o.radius));
  if (!spec.stateBounds.empty())
    p.constraints.push_back(std::make_shared<ddp::StateBoundConstraint>(
        ddp::tightenedStateBounds(spec.stateBounds, grow)));
  p.controlLower = spec.controlLower;
  p.controlUpper = spec.controlUpper;
  p.horizon = horizon;
  return p;
}

DeterministicMpcController::DeterministicMpcController(const ExperimentSpec& spec,
                                                       std::uint64_t seed, int realization,
                                                       const ddp::SolverResult* initialPlan)
    : RecedingHorizonInstance(spec, seed, realization),
      cost_(makeDeterministicCost(spec)),
      controller_(makeDeterministicProblem(spec, spec.predictionHorizon, cost_), spec.mpcSolver,
                  mpc::identityReset(), initialControls(spec, spec.predictionHorizon),
                  safeControls(spec, spec.predictionHorizon), baselineCycleOptions(spec),
                  initialPlan) {}

double DeterministicMpcController::control(int k, const VectorXd& x, VectorXd& u) {
  const auto start = std::chrono::steady_clock::now();
  // The same noisy measurement the gPC MPC of this realization sees (same seed, same streams).
  const VectorXd measured = measuredState(spec_, seed_, realization_, k, x);
  if (spec_.deterministicGuidePath)
    cost_->setDesiredColumn(0,
                            guideTarget(spec_, *spec_.deterministicGuidePath, measured, progress_));
  u = controller_.control(measured);
  return secondsSince(start);
}

GpcMpcPolicy::GpcMpcPolicy(const ExperimentSpec& spec, std::uint64_t seed,
                           std::vector<CyclePrediction>* cyclesOfFirst)
    : spec_(spec), seed_(seed), cycles_(cyclesOfFirst) {
  const auto system = makeGpcSystem(spec, GermSet::RecedingHorizon);
  if (!spec.obstacles.empty() && spec.scaling == ScalingSource::MonteCarlo)
    germs_ = makeScaling(spec, *system, spec.mpcSolver, seed);
  if (!spec.mpcPlanBeforeStart) return;
  ddp::SolverOptions options = gpcCycleSolverOptions(spec);
  options.maxIterations = spec.mpcFirstMaxIterations;
  // Solved once, before the clock starts, like the open-loop plan: s(p) refreshed at every
  // accepted step (relaxed), so that the plan's constants are its own trajectory's and the first
  // cycle, which refreshes once on that trajectory, starts from converged multipliers. Refreshed
  // once, on the cold start's standstill (no spread: s = 0), the plan ignored the uncertainty.
  options.refreshConstants = ddp::SolverOptions::ConstantsRefresh::EveryStep;
  gpc::GpcProblem problem = makeGpcProblem(spec, system, spec.predictionHorizon, options, seed,
                                           germs_.get(), spec.mpcMargin());
  double progress = 0.0;
  if (spec.guidePath) problem.setTarget(guideTarget(spec, *spec.guidePath, spec.x0, progress));
  plan_ = gpc::planBeforeStart(problem, spec.x0, initialControls(spec, spec.predictionHorizon),
                               options, spec.mpcFirstMaxIterations);
  planTime_ = plan_->wallTime;
}

std::unique_ptr<montecarlo::ControllerInstance> GpcMpcPolicy::start(int realization) const {
  return std::make_unique<GpcMpcController>(spec_, seed_, realization,
                                            realization == 0 ? cycles_ : nullptr,
                                            plan_ ? &*plan_ : nullptr, germs_.get());
}

DeterministicMpcPolicy::DeterministicMpcPolicy(const ExperimentSpec& spec, std::uint64_t seed)
    : spec_(spec), seed_(seed) {
  if (!spec.mpcPlanBeforeStart) return;
  ddp::SolverOptions options = spec.mpcSolver;
  options.maxIterations = spec.mpcFirstMaxIterations;
  const auto cost = makeDeterministicCost(spec);
  double progress = 0.0;
  if (spec.deterministicGuidePath)
    cost->setDesiredColumn(0, guideTarget(spec, *spec.deterministicGuidePath, spec.x0, progress));
  ddp::ConstrainedDdpSolver solver(makeDeterministicProblem(spec, spec.predictionHorizon, cost),
                                   options);
  const ddp::SolverResult& r = solver.solve(spec.x0, initialControls(spec, spec.predictionHorizon));
  plan_ = r;
  planTime_ = r.wallTime;
}

std::unique_ptr<montecarlo::ControllerInstance> DeterministicMpcPolicy::start(
    int realization) const {
  return std::make_unique<DeterministicMpcController>(spec_, seed_, realization,
                                                      plan_ ? &*plan_ : nullptr);
}

}  // namespace gpcddp::apps
