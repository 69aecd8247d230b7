#include "gpcddp/mpc/receding_horizon.hpp"

#include <boost/random/normal_distribution.hpp>
#include <chrono>

#include "gpcddp/ddp/ball_obstacle_constraint.hpp"
#include "gpcddp/ddp/quadratic_tracking_cost.hpp"
#include "gpcddp/ddp/state_bound_constraint.hpp"
#include "gpcddp/montecarlo/random_stream.hpp"

namespace gpcddp::mpc {
namespace {

bool hasNoise(const ExperimentSpec& spec) {
  return spec.measurementNoiseStd.size() > 0 && spec.measurementNoiseStd.maxCoeff() > 0.0;
}

// Column k + 1 -> k, the last column repeated.
void shiftInPlace(MatrixXd& m) {
  for (Eigen::Index j = 0; j + 1 < m.cols(); ++j) m.col(j) = m.col(j + 1);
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

WarmStart::WarmStart(const MatrixXd& controls, int rows)
    : controls_(controls),
      applied_(controls),
      multipliers_(MatrixXd::Zero(rows, controls.cols() + 1)),
      penalties_(MatrixXd::Zero(rows, controls.cols() + 1)) {}

void WarmStart::applyMultipliers(ddp::ConstrainedDdpSolver& solver, bool enabled,
                                 bool withPenalties) {
  if (!enabled || !hasMultipliers_ || multipliers_.rows() == 0) return;
  if (withPenalties) {
    solver.warmStartMultipliers(multipliers_, penalties_);
    return;
  }
  initialPenalties_.setConstant(penalties_.rows(), penalties_.cols(), solver.options().penaltyInit);
  solver.warmStartMultipliers(multipliers_, initialPenalties_);
}

void WarmStart::takeMultipliers(const ddp::SolverResult& result) {
  multipliers_ = result.multipliers;
  penalties_ = result.penalties;
  hasMultipliers_ = true;
}

void WarmStart::shiftFrom(const MatrixXd& applied, const ddp::SolverResult& result) {
  applied_ = applied;
  shiftInPlace(applied_);
  controls_ = result.controls;
  shiftInPlace(controls_);
  multipliers_ = result.multipliers;
  penalties_ = result.penalties;
  shiftInPlace(multipliers_);
  shiftInPlace(penalties_);
  hasMultipliers_ = true;
}

RecedingHorizonCycle::RecedingHorizonCycle(const ExperimentSpec& spec, int stateSize,
                                           int constraintRows, const ddp::SolverResult* initialPlan)
    : spec_(spec),
      warm_(initialPlan ? initialPlan->controls : initialControls(spec, spec.predictionHorizon),
            constraintRows),
      selector_(stateSize, spec.model->controlSize(), spec.predictionHorizon),
      safe_(safeControls(spec, spec.predictionHorizon)),
      warmFromPlan_(initialPlan != nullptr) {
  if (initialPlan) warm_.takeMultipliers(*initialPlan);
}

const ddp::SolverResult& RecedingHorizonCycle::run(ddp::ConstrainedDdpSolver& solver, int k,
                                                   const VectorXd& x0) {
  warm_.applyMultipliers(solver, spec_.mpcWarmStartMultipliers, spec_.mpcWarmStartPenalties);
  // The first solve starts cold and gets a larger budget; later ones are warm-started.
  const bool previous = k > 0 || warmFromPlan_;
  solver.options().maxIterations =
      previous ? spec_.mpcSolver.maxIterations : spec_.mpcFirstMaxIterations;
  const ddp::SolverResult& r = solver.solve(x0, warm_.controls());
  // The previous plan: the last cycle's, shifted, or the plan made before the start.
  outcome_ = selector_.select(solver, x0, previous ? &warm_.applied() : nullptr, safe_,
                              spec_.mpcSolver.constraintTolerance);
  if (outcome_ == CycleOutcome::LeastViolation) status_ |= kUnsafeCycle;
  warm_.shiftFrom(selector_.controls(), r);
  return r;
}

GpcMpcController::GpcMpcController(const ExperimentSpec& spec, std::uint64_t seed, int realization,
                                   std::vector<CyclePrediction>* cycles,
                                   const ddp::SolverResult* initialPlan,
                                   const ddp::ConfidenceScaling* germs)
    : spec_(spec),
      system_(makeGpcSystem(spec, hasNoise(spec))),
      planner_(spec, system_, spec.predictionHorizon, spec.mpcSolver, seed, germs),
      cycles_(cycles),
      seed_(seed),
      realization_(realization),
      cycle_(spec, system_->expandedSize(), planner_.solver().problem().constraintRows(),
             initialPlan) {}

double GpcMpcController::control(int k, const VectorXd& x, VectorXd& u) {
  const auto start = std::chrono::steady_clock::now();
  const VectorXd measured = measuredState(spec_, seed_, realization_, k, x);
  // Reset: mean := measurement, higher coefficients := 0 (or the measurement-noise terms).
  const VectorXd X0 = system_->initialCoefficients(measured);
  if (spec_.guidePath)
    planner_.setTarget(guideTarget(spec_, *spec_.guidePath, measured, progress_));
  const ddp::SolverResult& r = cycle_.run(planner_.solver(), k, X0);
  u = cycle_.controls().col(0);
  if (cycles_) {
    CyclePrediction c;
    const MatrixXd& states = cycle_.states();
    c.mean.resize(system_->stateSize(), states.cols());
    for (Eigen::Index j = 0; j < states.cols(); ++j) {
      c.mean.col(j) = system_->mean(states.col(j));
      c.covariance.push_back(system_->covariance(states.col(j)));
    }
    c.scaling = spec_.obstacles.empty() ? VectorXd::Zero(states.cols())
                                        : planner_.constraints().scalingPerKnot();
    c.solverStatus = static_cast<int>(r.status);
    c.outcome = static_cast<int>(cycle_.outcome());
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
  VectorXd mean(static_cast<Eigen::Index>(spec.parameters.size()));
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    mean[static_cast<Eigen::Index>(i)] = spec.parameters[i].mean();
  p.dynamics = std::make_shared<ddp::FixedParameterDynamics>(spec.model, mean);
  p.cost = cost ? std::move(cost) : makeDeterministicCost(spec);
  // Radii grown by the solver's tolerance on the violation (a length in the distance form).
  for (const auto& o : ddp::inflatedObstacles(spec.obstacles, spec.mpcSolver.constraintTolerance))
    p.constraints.push_back(
        std::make_shared<ddp::BallObstacleConstraint>(spec.positions, o.center, o.radius));
  if (!spec.stateBounds.empty())
    p.constraints.push_back(std::make_shared<ddp::StateBoundConstraint>(
        ddp::tightenedStateBounds(spec.stateBounds, spec.mpcSolver.constraintTolerance)));
  p.controlLower = spec.controlLower;
  p.controlUpper = spec.controlUpper;
  p.horizon = horizon;
  return p;
}

DeterministicMpcController::DeterministicMpcController(const ExperimentSpec& spec,
                                                       std::uint64_t seed, int realization,
                                                       const ddp::SolverResult* initialPlan)
    : spec_(spec),
      seed_(seed),
      realization_(realization),
      cost_(makeDeterministicCost(spec)),
      solver_(makeDeterministicProblem(spec, spec.predictionHorizon, cost_), spec.mpcSolver),
      cycle_(spec, spec.model->stateSize(), solver_.problem().constraintRows(), initialPlan) {}

double DeterministicMpcController::control(int k, const VectorXd& x, VectorXd& u) {
  const auto start = std::chrono::steady_clock::now();
  // The same noisy measurement the gPC MPC of this realization sees (same seed, same streams).
  const VectorXd measured = measuredState(spec_, seed_, realization_, k, x);
  if (spec_.deterministicGuidePath)
    cost_->setDesiredColumn(0,
                            guideTarget(spec_, *spec_.deterministicGuidePath, measured, progress_));
  cycle_.run(solver_, k, measured);
  u = cycle_.controls().col(0);
  return secondsSince(start);
}

GpcMpcPolicy::GpcMpcPolicy(const ExperimentSpec& spec, std::uint64_t seed,
                           std::vector<CyclePrediction>* cyclesOfFirst)
    : spec_(spec), seed_(seed), cycles_(cyclesOfFirst) {
  const auto system = makeGpcSystem(spec, hasNoise(spec));
  if (!spec.obstacles.empty() && spec.scaling == ScalingSource::MonteCarlo)
    germs_ = makeScaling(spec, *system, spec.mpcSolver, seed);
  if (!spec.mpcPlanBeforeStart) return;
  ddp::SolverOptions options = spec.mpcSolver;
  options.maxIterations = spec.mpcFirstMaxIterations;
  // Solved once, before the clock starts, like the open-loop plan: s(p) refreshed at every
  // accepted step (relaxed), so that the plan's constants are its own trajectory's and the first
  // cycle, which refreshes once on that trajectory, starts from converged multipliers. Refreshed
  // once, on the cold start's standstill (no spread: s = 0), the plan ignored the uncertainty.
  options.refreshConstants = ddp::SolverOptions::ConstantsRefresh::EveryStep;
  GpcPlanner planner(spec, system, spec.predictionHorizon, options, seed, germs_.get());
  double progress = 0.0;
  if (spec.guidePath) planner.setTarget(guideTarget(spec, *spec.guidePath, spec.x0, progress));
  const ddp::SolverResult& r = planner.solve(system->initialCoefficients(spec.x0),
                                             initialControls(spec, spec.predictionHorizon));
  plan_ = r;
  planTime_ = r.wallTime;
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

}  // namespace gpcddp::mpc
