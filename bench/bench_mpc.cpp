// gPC MPC CDDP as it runs: per-control-step solve times inside real closed-loop runs of the
// scenario files (true parameters sampled per realization, warm-started receding-horizon
// solves), one open-loop gPC CDDP solve per experiment, the solver's components per knot, and
// the scaling of the time per iteration with the expanded state size and the horizon.
//
// Counters are in milliseconds (or microseconds where named _us). Run with
//   bench_mpc --benchmark_out=bench_mpc.json --benchmark_out_format=json
// and fit the scaling exponents with bench/fit_scaling.py.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include <unistd.h>

#include "gpcddp/apps/gpc_planner.hpp"
#include "gpcddp/apps/layout_generator.hpp"
#include "gpcddp/apps/mpc_controllers.hpp"
#include "gpcddp/apps/scenario.hpp"
#include "gpcddp/ddp/models/quadrotor.hpp"
#include "gpcddp/montecarlo/sample_validation.hpp"

using namespace gpcddp;

namespace {

const apps::Scenario& scenario(const std::string& model) {
  static const apps::Scenario robot =
      apps::readScenario(std::string(GPCDDP_DATA_DIR) + "/wheeled_robot.json", "wheeled_robot");
  static const apps::Scenario quadrotor =
      apps::readScenario(std::string(GPCDDP_DATA_DIR) + "/quadrotor.json", "quadrotor");
  // The robot with chi2inv for s(p) (the Gaussian reference) instead of the file's Monte Carlo.
  static const apps::Scenario robotGaussian = [] {
    apps::Scenario s = robot;
    s.spec.scaling = apps::ScalingSource::Gaussian;
    return s;
  }();
  if (model == "wheeled_robot_gaussian") return robotGaussian;
  return model == "quadrotor" ? quadrotor : robot;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// The machine's steal time so far (seconds; the hypervisor ran something else while a virtual CPU
// wanted to run), from /proc/stat; negative where it cannot be read. A step that a steal hit takes
// longer than its work, so the closed-loop benchmark reports the steal during its run.
double stealSeconds() {
  std::ifstream stat("/proc/stat");
  std::string cpu;
  long long user, nice, system, idle, iowait, irq, softirq, steal;
  if (!(stat >> cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal) ||
      cpu != "cpu")
    return -1.0;
  return static_cast<double>(steal) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// The experiment's gPC MPC policy (with its plan before the start), recording, for every control
// step of a realization, its solve's wall time and iterations and the solver's timing breakdown.
struct StepLog {
  std::vector<double> seconds;
  std::vector<int> iterations;
  ddp::SolverTiming timing;  // summed over the steps
  int horizon = 0;
};

class RecordingController final : public montecarlo::ControllerInstance {
 public:
  RecordingController(std::unique_ptr<montecarlo::ControllerInstance> inner, StepLog& log)
      : inner_(std::move(inner)),
        controller_(dynamic_cast<apps::GpcMpcController&>(*inner_)),
        log_(log) {}
  double control(int k, const Eigen::VectorXd& x, Eigen::VectorXd& u) override {
    const double t = controller_.control(k, x, u);
    const ddp::SolverResult& r = controller_.lastResult();
    log_.seconds.push_back(t);
    log_.iterations.push_back(r.iterations);
    log_.timing += r.timing;
    return t;
  }
  int status() const override { return controller_.status(); }

 private:
  std::unique_ptr<montecarlo::ControllerInstance> inner_;
  apps::GpcMpcController& controller_;
  StepLog& log_;
};

class RecordingPolicy final : public montecarlo::Policy {
 public:
  RecordingPolicy(const apps::ExperimentSpec& spec, std::uint64_t seed, StepLog& log)
      : inner_(spec, seed), log_(log) {}
  std::unique_ptr<montecarlo::ControllerInstance> start(int realization) const override {
    return std::make_unique<RecordingController>(inner_.start(realization), log_);
  }
  double planBeforeStartTime() const { return inner_.planBeforeStartTime(); }

 private:
  apps::GpcMpcPolicy inner_;
  StepLog& log_;
};

// The steps' count, median, 99th percentile and largest time, and how many took over the robot's
// 5 ms goal: a maximum alone does not tell one slow step (a stall of the machine) from many.
void setStepCounters(benchmark::State& state, const std::vector<double>& seconds) {
  state.counters["steps"] = static_cast<double>(seconds.size());
  state.counters["median_step_ms"] = 1e3 * quantile(seconds, 0.5);
  state.counters["p99_step_ms"] = 1e3 * quantile(seconds, 0.99);
  state.counters["max_step_ms"] = 1e3 * *std::max_element(seconds.begin(), seconds.end());
  state.counters["steps_over_5ms"] = static_cast<double>(
      std::count_if(seconds.begin(), seconds.end(), [](double t) { return t > 5e-3; }));
}

void setTimingCounters(benchmark::State& state, const ddp::SolverTiming& t, int horizon) {
  const double knots = horizon;
  if (t.derivativeEvaluations > 0)
    state.counters["derivatives_per_knot_us"] =
        1e6 * t.derivatives / (t.derivativeEvaluations * (knots + 1.0));
  if (t.backwardPasses > 0)
    state.counters["backward_per_knot_us"] = 1e6 * t.backwardPass / (t.backwardPasses * knots);
  if (t.rollouts > 0) state.counters["forward_pass_us"] = 1e6 * t.forwardPass / t.rollouts;
}

// One closed-loop realization per benchmark iteration (realizations 0, 1, 2, ...); the reported
// time is the summed solve time of that realization's control steps.
void BM_GpcMpcClosedLoop(benchmark::State& state, const std::string& model) {
  const apps::Scenario& sc = scenario(model);
  const apps::ExperimentSpec& spec = sc.spec;
  const montecarlo::SimulationSetup setup{spec.model, spec.parameters, spec.x0, spec.horizon,
                                         spec.initialStates};
  StepLog log;
  log.horizon = spec.predictionHorizon;
  RecordingPolicy policy(spec, sc.seed, log);
  std::vector<double> firstSteps, laterSteps;  // each realization's first step, and the rest
  int realization = 0;
  const double stealBefore = stealSeconds();
  for (auto _ : state) {
    const std::size_t before = log.seconds.size();
    const montecarlo::Realization r = montecarlo::simulateRealization(
        setup, policy, realization,
        montecarlo::sampleParameters(spec.parameters, sc.seed, realization));
    benchmark::DoNotOptimize(r.states.data());
    double total = 0.0;
    for (std::size_t i = before; i < log.seconds.size(); ++i) total += log.seconds[i];
    if (log.seconds.size() > before) firstSteps.push_back(log.seconds[before]);
    for (std::size_t i = before + 1; i < log.seconds.size(); ++i)
      laterSteps.push_back(log.seconds[i]);
    state.SetIterationTime(total);
    ++realization;
  }
  const double stealAfter = stealSeconds();
  if (stealBefore >= 0.0 && stealAfter >= 0.0)
    state.counters["steal_ms"] = 1e3 * (stealAfter - stealBefore);  // all CPUs, whole run
  std::vector<double> iterations(log.iterations.begin(), log.iterations.end());
  const auto system = apps::makeGpcSystem(spec, apps::GermSet::RecedingHorizon);
  state.counters["expanded_state"] = system->expandedSize();
  state.counters["H"] = spec.predictionHorizon;
  state.counters["plan_before_start_ms"] = 1e3 * policy.planBeforeStartTime();
  setStepCounters(state, log.seconds);
  state.counters["max_first_step_ms"] =
      1e3 * *std::max_element(firstSteps.begin(), firstSteps.end());
  state.counters["max_later_step_ms"] =
      1e3 * *std::max_element(laterSteps.begin(), laterSteps.end());
  state.counters["median_iterations"] = quantile(iterations, 0.5);
  state.counters["max_iterations"] = *std::max_element(iterations.begin(), iterations.end());
  setTimingCounters(state, log.timing, spec.predictionHorizon);
}
BENCHMARK_CAPTURE(BM_GpcMpcClosedLoop, robot, std::string("wheeled_robot"))
    ->UseManualTime()
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GpcMpcClosedLoop, robot_gaussian_s, std::string("wheeled_robot_gaussian"))
    ->UseManualTime()
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GpcMpcClosedLoop, quadrotor, std::string("quadrotor"))
    ->UseManualTime()
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

// The per-step time over the robot's stress suite (apps/layout_generator.hpp, layout seed 1: the
// shipped scenario with another goal and other obstacles, its defaults kept), on this thread:
// `layouts` layouts x `realizations` closed-loop realizations each, Monte Carlo s(p) as shipped.
// The reported time is the summed solve time; the counters give the median and largest step.
void BM_GpcMpcStressSuite(benchmark::State& state) {
  const int layouts = static_cast<int>(state.range(0)), realizations = 5;
  std::ifstream in(std::string(GPCDDP_DATA_DIR) + "/wheeled_robot.json");
  const nlohmann::json robot = nlohmann::json::parse(in);
  std::vector<apps::Scenario> suite;
  for (int i = 0; i < layouts; ++i)
    suite.push_back(apps::parseScenario(apps::generateLayout(robot, 1, i).dump(), "wheeled_robot",
                                        "layout " + std::to_string(i)));
  StepLog log;
  for (auto _ : state) {
    log.seconds.clear();
    double total = 0.0;
    for (const apps::Scenario& sc : suite) {
      const apps::ExperimentSpec& spec = sc.spec;
      const montecarlo::SimulationSetup setup{spec.model, spec.parameters, spec.x0, spec.horizon,
                                             spec.initialStates};
      RecordingPolicy policy(spec, sc.seed, log);
      for (int r = 0; r < realizations; ++r) {
        const montecarlo::Realization run = montecarlo::simulateRealization(
            setup, policy, r, montecarlo::sampleParameters(spec.parameters, sc.seed, r));
        benchmark::DoNotOptimize(run.states.data());
        for (Eigen::Index k = 0; k < run.solveTime.size(); ++k) total += run.solveTime[k];
      }
    }
    state.SetIterationTime(total);
  }
  state.counters["layouts"] = layouts;
  setStepCounters(state, log.seconds);
}
BENCHMARK(BM_GpcMpcStressSuite)
    ->Arg(20)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// One open-loop gPC CDDP solve over the scenario's N from its initial controls (zero for both
// scenarios), or, for the quadrotor, from its hover forces (a start the solve is rounding-
// sensitive from: see the README's known limitations and the `converged` counter).
void BM_GpcCddpOpenLoop(benchmark::State& state, const std::string& model, bool fromHover) {
  const apps::Scenario& sc = scenario(model);
  const apps::ExperimentSpec& spec = sc.spec;
  const auto system = apps::makeGpcSystem(spec, apps::GermSet::OpenLoop);
  apps::GpcPlanner planner(spec, system, spec.horizon, spec.openLoopSolver, sc.seed);
  const Eigen::VectorXd X0 = system->initialCoefficients(spec.x0);
  const Eigen::MatrixXd U0 = fromHover
                                 ? Eigen::MatrixXd::Constant(spec.controlLower.size(), spec.horizon,
                                                             ddp::Quadrotor::hoverForce())
                                 : apps::initialControls(spec, spec.horizon);
  for (auto _ : state) {
    const ddp::SolverResult& r = planner.solve(X0, U0);
    benchmark::DoNotOptimize(r.cost);
  }
  const ddp::SolverResult& r = planner.result();
  state.counters["expanded_state"] = system->expandedSize();
  state.counters["N"] = spec.horizon;
  state.counters["iterations"] = r.iterations;
  state.counters["cost"] = r.cost;
  state.counters["max_violation"] = r.maxViolation;
  state.counters["converged"] = r.status == ddp::SolverStatus::Converged ? 1 : 0;
  state.counters["ms_per_iteration"] = 1e3 * r.wallTime / std::max(1, r.iterations);
  setTimingCounters(state, r.timing, spec.horizon);
}
BENCHMARK_CAPTURE(BM_GpcCddpOpenLoop, robot, std::string("wheeled_robot"), false)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(BM_GpcCddpOpenLoop, quadrotor, std::string("quadrotor"), false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);
BENCHMARK_CAPTURE(BM_GpcCddpOpenLoop, quadrotor_from_hover, std::string("quadrotor"), true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

// Time per DDP iteration of the robot's gPC problem against the expansion order r = 1..4
// (n(K+1) = 12, 30, 60, 105 with d = 3; r + 1 Gauss points per germ, exact for the degree-2r+1
// integrands of the Galerkin projection of polynomial dynamics) and the horizon H.
// A fixed budget of iterations from zero controls; the time is divided by the iterations done.
void BM_GpcIterationScaling(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  const int horizon = static_cast<int>(state.range(1));
  apps::ExperimentSpec spec = scenario("wheeled_robot").spec;
  spec.degree = order;
  spec.quadraturePoints.assign(spec.parameters.size(), order + 1);
  ddp::SolverOptions options = spec.mpcSolver;
  options.maxIterations = 15;
  options.stationarityTolerance = 1e-15;  // spend the whole budget
  options.innerToleranceInit = 1e-12;
  const auto system = apps::makeGpcSystem(spec, apps::GermSet::RecedingHorizon);
  apps::GpcPlanner planner(spec, system, horizon, options, 1);
  const Eigen::VectorXd X0 = system->initialCoefficients(spec.x0);
  const Eigen::MatrixXd U0 = Eigen::MatrixXd::Constant(2, horizon, 5.0);
  double seconds = 0.0;
  long iterations = 0;
  for (auto _ : state) {
    const ddp::SolverResult& r = planner.solve(X0, U0);
    seconds += r.wallTime;
    iterations += r.iterations;
  }
  state.counters["expanded_state"] = system->expandedSize();
  state.counters["H"] = horizon;
  state.counters["ms_per_iteration"] = 1e3 * seconds / std::max(1L, iterations);
  setTimingCounters(state, planner.result().timing, horizon);
}
BENCHMARK(BM_GpcIterationScaling)
    ->ArgsProduct({{1, 2, 3, 4}, {10}})
    ->ArgsProduct({{2}, {20, 40, 80}})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
