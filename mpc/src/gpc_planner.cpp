#include "gpcddp/mpc/gpc_planner.hpp"

#include "gpcddp/ddp/gpc/gpc_cost.hpp"
#include "gpcddp/ddp/gpc/gpc_dynamics.hpp"
#include "gpcddp/montecarlo/monte_carlo_scaling.hpp"

namespace gpcddp::mpc {

std::shared_ptr<ddp::GpcSystem> makeGpcSystem(const ExperimentSpec& spec,
                                              bool withMeasurementNoise) {
  std::vector<ddp::UncertainInitialState> initial;
  std::vector<int> points = spec.quadraturePoints;
  if (withMeasurementNoise) {
    for (Eigen::Index i = 0; i < spec.measurementNoiseStd.size(); ++i)
      if (spec.measurementNoiseStd[i] > 0.0) {
        // The state given the measurement: measured value + noise std * xi (a reset sets the mean
        // from the measurement, see initialCoefficients).
        initial.push_back(
            {static_cast<int>(i), uq::RandomVariable::normal(0.0, spec.measurementNoiseStd[i])});
        points.push_back(points.empty() ? ddp::GpcSettings::kDefaultQuadraturePoints
                                        : points.back());
      }
  }
  return std::make_shared<ddp::GpcSystem>(spec.model, spec.parameters, initial,
                                          ddp::GpcSettings{spec.degree, points});
}

std::shared_ptr<ddp::ConfidenceScaling> makeScaling(const ExperimentSpec& spec,
                                                    const ddp::GpcSystem& system,
                                                    std::uint64_t seed) {
  if (spec.scaling == ScalingSource::MonteCarlo)
    return std::make_shared<montecarlo::MonteCarloScaling>(system, spec.scalingSamples, seed,
                                                           false);
  return std::make_shared<ddp::GaussianScaling>();
}

ddp::OptimalControlProblem GpcPlanner::makeProblem(
    const ExperimentSpec& spec, const std::shared_ptr<const ddp::GpcSystem>& system, int horizon,
    const std::shared_ptr<ddp::GpcChanceConstraints>& constraints) {
  ddp::OptimalControlProblem p;
  p.dynamics = std::make_shared<ddp::GpcDynamics>(system);
  p.cost = ddp::makeExpectedCost(*system, spec.stateWeight, spec.terminalWeight, spec.controlWeight,
                                 spec.goal);
  if (constraints) p.constraints.push_back(constraints);
  p.controlLower = spec.controlLower;
  p.controlUpper = spec.controlUpper;
  p.horizon = horizon;
  return p;
}

namespace {
std::shared_ptr<ddp::GpcChanceConstraints> makeConstraints(
    const ExperimentSpec& spec, const std::shared_ptr<const ddp::GpcSystem>& system, int horizon,
    std::uint64_t seed) {
  if (spec.obstacles.empty()) return nullptr;
  return std::make_shared<ddp::GpcChanceConstraints>(system, spec.positions, spec.obstacles,
                                                     spec.probability,
                                                     makeScaling(spec, *system, seed), horizon);
}
}  // namespace

GpcPlanner::GpcPlanner(const ExperimentSpec& spec, std::shared_ptr<const ddp::GpcSystem> system,
                       int horizon, const ddp::SolverOptions& options, std::uint64_t seed)
    : system_(std::move(system)),
      horizon_(horizon),
      constraints_(makeConstraints(spec, system_, horizon, seed)),
      solver_(makeProblem(spec, system_, horizon, constraints_), options) {}

const ddp::SolverResult& GpcPlanner::solve(const VectorXd& X0, const MatrixXd& controls) {
  return solver_.solve(X0, controls);
}

void GpcPlanner::warmStart(const MatrixXd& multipliers, const MatrixXd& penalties) {
  solver_.warmStartMultipliers(multipliers, penalties);
}

MatrixXd shiftColumns(const MatrixXd& m) {
  MatrixXd out(m.rows(), m.cols());
  if (m.cols() == 0) return out;
  out.leftCols(m.cols() - 1) = m.rightCols(m.cols() - 1);
  out.col(m.cols() - 1) = m.col(m.cols() - 1);
  return out;
}

}  // namespace gpcddp::mpc
