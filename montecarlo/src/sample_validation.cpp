#include "gpcddp/montecarlo/sample_validation.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

#include "gpcddp/montecarlo/random_stream.hpp"
#include "gpcddp/montecarlo/validation_accumulator.hpp"

namespace gpcddp::montecarlo {
namespace {

class OpenLoopController final : public ControllerInstance {
 public:
  explicit OpenLoopController(const MatrixXd& controls) : controls_(controls) {}
  double control(int k, const VectorXd&, VectorXd& u) override {
    u = controls_.col(k);
    return 0.0;
  }

 private:
  const MatrixXd& controls_;
};

}  // namespace

std::unique_ptr<ControllerInstance> OpenLoopPolicy::start(int) const {
  return std::make_unique<OpenLoopController>(controls_);
}

VectorXd sampleParameters(const std::vector<uq::RandomVariable>& parameters, std::uint64_t seed,
                          int realization, const std::vector<ddp::ParameterDomain>& domains,
                          int* redraws) {
  if (!domains.empty() && domains.size() != parameters.size())
    throw std::invalid_argument("sampleParameters: one domain per parameter");
  RandomStream stream(seed, static_cast<std::uint64_t>(realization), StreamPurpose::Realizations);
  VectorXd zeta(static_cast<Eigen::Index>(parameters.size()));
  int count = 0;
  for (std::size_t j = 0; j < parameters.size(); ++j) {
    double v = parameters[j].sample(stream);
    for (int tries = 0; !domains.empty() && !domains[j].contains(v); ++tries) {
      if (tries == 10000)
        throw std::runtime_error("sampleParameters: parameter " + std::to_string(j) +
                                 " practically never falls inside its domain");
      v = parameters[j].sample(stream);
      ++count;
    }
    zeta[static_cast<Eigen::Index>(j)] = v;
  }
  if (redraws) *redraws = count;
  return zeta;
}

namespace {
std::vector<ddp::ParameterDomain> domainsOf(const ddp::ParametricModel& model) {
  std::vector<ddp::ParameterDomain> d;
  for (int i = 0; i < model.parameterSize(); ++i) d.push_back(model.parameterDomain(i));
  return d;
}
}  // namespace

VectorXd sampleInitialState(const SimulationSetup& setup, std::uint64_t seed, int realization) {
  VectorXd x = setup.x0;
  if (setup.initialStates.empty()) return x;
  RandomStream stream(seed, static_cast<std::uint64_t>(realization), StreamPurpose::InitialStates);
  for (const ddp::UncertainInitialState& s : setup.initialStates) {
    if (s.stateIndex < 0 || s.stateIndex >= x.size())
      throw std::invalid_argument("sampleInitialState: state index " +
                                  std::to_string(s.stateIndex) + " out of range 0.." +
                                  std::to_string(x.size() - 1));
    x[s.stateIndex] += s.variable.sample(stream);
  }
  return x;
}

Realization simulateRealization(const SimulationSetup& setup, const Policy& policy, int realization,
                                const VectorXd& parameters) {
  return simulateRealization(setup, policy, realization, parameters, setup.x0);
}

Realization simulateRealization(const SimulationSetup& setup, const Policy& policy, int realization,
                                const VectorXd& parameters, const VectorXd& initialState) {
  if (initialState.size() != setup.model->stateSize())
    throw std::invalid_argument("simulateRealization: the initial state has the wrong size");
  const int n = setup.model->stateSize(), m = setup.model->controlSize(), N = setup.horizon;
  Realization r;
  r.parameters = parameters;
  r.states = MatrixXd::Zero(n, N + 1);
  r.controls = MatrixXd::Zero(m, N);
  r.solveTime = VectorXd::Zero(N);
  r.cycleOutcome = Eigen::VectorXi::Zero(N);
  r.cycleIterations = Eigen::VectorXi::Zero(N);
  r.cycleViolation = VectorXd::Zero(N);
  r.cycleStationarity = VectorXd::Zero(N);
  r.states.col(0) = initialState;
  auto controller = policy.start(realization);
  VectorXd x = initialState, u(m), next(n);
  for (int k = 0; k < N; ++k) {
    r.solveTime[k] = controller->control(k, x, u);
    r.cycleOutcome[k] = controller->cycleOutcome();
    const CycleReport report = controller->cycleReport();
    r.cycleIterations[k] = report.iterations;
    r.cycleViolation[k] = report.violation;
    r.cycleStationarity[k] = report.stationarity;
    r.controls.col(k) = u;
    setup.model->calc(x, u, parameters, next);
    if (!next.allFinite() || !u.allFinite()) {
      r.status = RealizationStatus::NonFiniteState;
      // Keep the last finite state for the rest of the trajectory (no NaN in the output).
      for (int j = k + 1; j <= N; ++j) r.states.col(j) = x;
      if (!u.allFinite()) r.controls.col(k).setZero();
      break;
    }
    x = next;
    r.states.col(k + 1) = x;
  }
  r.controllerStatus = controller->status();
  if (r.status == RealizationStatus::Ok && r.controllerStatus != 0)
    r.status = RealizationStatus::SolverIssue;
  return r;
}

std::vector<Realization> simulate(const SimulationSetup& setup, const Policy& policy, int count,
                                  std::uint64_t seed, bool parallel,
                                  const std::function<void()>& onDone) {
  return simulateRange(setup, policy, 0, count, seed, parallel, onDone);
}

std::vector<Realization> simulateRange(const SimulationSetup& setup, const Policy& policy,
                                       int first, int count, std::uint64_t seed, bool parallel,
                                       const std::function<void()>& onDone) {
  if (!setup.model) throw std::invalid_argument("simulate: null model");
  if (count < 0 || first < 0)
    throw std::invalid_argument("simulate: negative realization count or index");
  if (setup.x0.size() != setup.model->stateSize())
    throw std::invalid_argument("simulate: x0 has the wrong size");
  std::vector<Realization> out(static_cast<std::size_t>(count));
  const std::vector<ddp::ParameterDomain> domains = domainsOf(*setup.model);
  auto run = [&](int i) {
    int redraws = 0;
    const VectorXd zeta = sampleParameters(setup.parameters, seed, first + i, domains, &redraws);
    out[static_cast<std::size_t>(i)] = simulateRealization(
        setup, policy, first + i, zeta, sampleInitialState(setup, seed, first + i));
    out[static_cast<std::size_t>(i)].parameterRedraws = redraws;
    if (onDone) onDone();
  };
  if (parallel)
    tbb::parallel_for(tbb::blocked_range<int>(0, count, 1), [&](const tbb::blocked_range<int>& r) {
      for (int i = r.begin(); i != r.end(); ++i) run(i);
    });
  else
    for (int i = 0; i < count; ++i) run(i);
  return out;
}

ValidationStatistics validate(const std::vector<Realization>& realizations,
                              const ObstacleSet& obstacles, const Prediction* prediction) {
  if (realizations.empty()) return ValidationStatistics{};
  const int n = static_cast<int>(realizations[0].states.rows());
  const int knots = static_cast<int>(realizations[0].states.cols());
  const int R = static_cast<int>(realizations.size());
  ValidationAccumulator acc(n, knots, obstacles, prediction);
  MatrixXd collisions = MatrixXd::Zero(R, knots);
  VectorXd row(knots);
  for (int i = 0; i < R; ++i) {
    acc.add(realizations[static_cast<std::size_t>(i)], row);
    collisions.row(i) = row.transpose();
  }
  ValidationStatistics st = acc.statistics();
  st.trajectoryCollided = collisions.rowwise().maxCoeff();
  st.collisions = std::move(collisions);
  return st;
}

}  // namespace gpcddp::montecarlo
