#include "gpcddp/mpc/receding_horizon.hpp"

#include <boost/random/normal_distribution.hpp>

#include "gpcddp/ddp/ball_obstacle_constraint.hpp"
#include "gpcddp/ddp/quadratic_tracking_cost.hpp"
#include "gpcddp/montecarlo/random_stream.hpp"

namespace gpcddp::mpc {
namespace {

bool usable(const ddp::SolverResult& r, double tolerance) {
  // A real-time budget may end a solve at MaxIterations; that is fine if the plan is feasible.
  return r.status == ddp::SolverStatus::Converged ||
         (r.status == ddp::SolverStatus::MaxIterations && r.maxViolation <= tolerance);
}

bool hasNoise(const ExperimentSpec& spec) {
  return spec.measurementNoiseStd.size() > 0 && spec.measurementNoiseStd.maxCoeff() > 0.0;
}

}  // namespace

MatrixXd initialControls(const ExperimentSpec& spec, int horizon) {
  return spec.initialControl.replicate(1, horizon);
}

GpcMpcController::GpcMpcController(const ExperimentSpec& spec, std::uint64_t seed, int realization,
                                   std::vector<CyclePrediction>* cycles,
                                   const MatrixXd* initialPlan)
    : spec_(spec),
      system_(makeGpcSystem(spec, hasNoise(spec))),
      planner_(spec, system_, spec.predictionHorizon, spec.mpcSolver, seed),
      cycles_(cycles),
      noisy_(hasNoise(spec)),
      seed_(seed),
      realization_(realization),
      controls_(initialPlan ? *initialPlan : initialControls(spec, spec.predictionHorizon)),
      warm_(initialPlan != nullptr) {}

double GpcMpcController::control(int k, const VectorXd& x, VectorXd& u) {
  VectorXd measured = x;
  if (noisy_) {
    montecarlo::RandomStream stream(seed_,
                                    static_cast<std::uint64_t>(realization_) * 1000003ull + k,
                                    montecarlo::StreamPurpose::Noise);
    boost::random::normal_distribution<double> n01;
    for (Eigen::Index i = 0; i < x.size(); ++i)
      measured[i] += spec_.measurementNoiseStd[i] * n01(stream);
  }
  // Reset: mean := measurement, higher coefficients := 0 (or the measurement-noise terms).
  const VectorXd X0 = system_->initialCoefficients(measured);
  if (multipliers_.size() > 0 && spec_.mpcWarmStartMultipliers)
    planner_.warmStart(multipliers_, penalties_);
  // The first solve starts cold and gets a larger budget; later ones are warm-started.
  planner_.solver().options().maxIterations =
      warm_ ? spec_.mpcSolver.maxIterations : spec_.mpcFirstMaxIterations;
  const ddp::SolverResult& r = planner_.solve(X0, controls_);
  if (!usable(r, spec_.mpcSolver.constraintTolerance)) status_ |= kSolverFailure;
  if (r.maxViolation > spec_.mpcSolver.constraintTolerance) status_ |= kConstraintViolated;
  u = r.controls.col(0);
  if (cycles_) {
    CyclePrediction c;
    c.mean.resize(system_->stateSize(), r.states.cols());
    for (Eigen::Index j = 0; j < r.states.cols(); ++j) {
      c.mean.col(j) = system_->mean(r.states.col(j));
      c.covariance.push_back(system_->covariance(r.states.col(j)));
    }
    c.scaling = spec_.obstacles.empty() ? VectorXd::Zero(r.states.cols())
                                        : planner_.constraints().scalingPerKnot();
    c.solverStatus = static_cast<int>(r.status);
    cycles_->push_back(std::move(c));
  }
  controls_ = shiftColumns(r.controls);
  multipliers_ = shiftColumns(r.multipliers);
  penalties_ = shiftColumns(r.penalties);
  warm_ = true;
  return r.wallTime;
}

ddp::OptimalControlProblem makeDeterministicProblem(const ExperimentSpec& spec, int horizon) {
  ddp::OptimalControlProblem p;
  VectorXd mean(static_cast<Eigen::Index>(spec.parameters.size()));
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    mean[static_cast<Eigen::Index>(i)] = spec.parameters[i].mean();
  p.dynamics = std::make_shared<ddp::FixedParameterDynamics>(spec.model, mean);
  p.cost = std::make_shared<ddp::QuadraticTrackingCost>(spec.stateWeight, spec.terminalWeight,
                                                        spec.controlWeight, spec.goal);
  for (const auto& o : spec.obstacles)
    p.constraints.push_back(
        std::make_shared<ddp::BallObstacleConstraint>(spec.positions, o.center, o.radius));
  p.controlLower = spec.controlLower;
  p.controlUpper = spec.controlUpper;
  p.horizon = horizon;
  return p;
}

DeterministicMpcController::DeterministicMpcController(const ExperimentSpec& spec,
                                                       const MatrixXd* initialPlan)
    : solver_(makeDeterministicProblem(spec, spec.predictionHorizon), spec.mpcSolver),
      maxIterations_(spec.mpcSolver.maxIterations),
      firstMaxIterations_(spec.mpcFirstMaxIterations),
      warmMultipliers_(spec.mpcWarmStartMultipliers),
      controls_(initialPlan ? *initialPlan : initialControls(spec, spec.predictionHorizon)),
      warm_(initialPlan != nullptr) {}

double DeterministicMpcController::control(int, const VectorXd& x, VectorXd& u) {
  if (multipliers_.size() > 0 && warmMultipliers_)
    solver_.warmStartMultipliers(multipliers_, penalties_);
  solver_.options().maxIterations = warm_ ? maxIterations_ : firstMaxIterations_;
  const ddp::SolverResult& r = solver_.solve(x, controls_);
  if (!usable(r, solver_.options().constraintTolerance)) status_ |= kSolverFailure;
  u = r.controls.col(0);
  controls_ = shiftColumns(r.controls);
  multipliers_ = shiftColumns(r.multipliers);
  penalties_ = shiftColumns(r.penalties);
  warm_ = true;
  return r.wallTime;
}

GpcMpcPolicy::GpcMpcPolicy(const ExperimentSpec& spec, std::uint64_t seed,
                           std::vector<CyclePrediction>* cyclesOfFirst)
    : spec_(spec), seed_(seed), cycles_(cyclesOfFirst) {
  if (!spec.mpcPlanBeforeStart) return;
  const auto system = makeGpcSystem(spec, hasNoise(spec));
  ddp::SolverOptions options = spec.mpcSolver;
  options.maxIterations = spec.mpcFirstMaxIterations;
  GpcPlanner planner(spec, system, spec.predictionHorizon, options, seed);
  const ddp::SolverResult& r = planner.solve(system->initialCoefficients(spec.x0),
                                             initialControls(spec, spec.predictionHorizon));
  plan_ = r.controls;
  planTime_ = r.wallTime;
}

std::unique_ptr<montecarlo::ControllerInstance> GpcMpcPolicy::start(int realization) const {
  return std::make_unique<GpcMpcController>(spec_, seed_, realization,
                                            realization == 0 ? cycles_ : nullptr,
                                            plan_.size() > 0 ? &plan_ : nullptr);
}

DeterministicMpcPolicy::DeterministicMpcPolicy(const ExperimentSpec& spec) : spec_(spec) {
  if (!spec.mpcPlanBeforeStart) return;
  ddp::SolverOptions options = spec.mpcSolver;
  options.maxIterations = spec.mpcFirstMaxIterations;
  ddp::ConstrainedDdpSolver solver(makeDeterministicProblem(spec, spec.predictionHorizon), options);
  const ddp::SolverResult& r = solver.solve(spec.x0, initialControls(spec, spec.predictionHorizon));
  plan_ = r.controls;
  planTime_ = r.wallTime;
}

std::unique_ptr<montecarlo::ControllerInstance> DeterministicMpcPolicy::start(int) const {
  return std::make_unique<DeterministicMpcController>(spec_, plan_.size() > 0 ? &plan_ : nullptr);
}

}  // namespace gpcddp::mpc
