// The gPC MPC's per-step time over the robot's stress suite: layouts generated from the scenario
// file (apps/layout_generator.hpp), run through the experiment programs' own policy
// (apps::GpcMpcPolicy, its plan before the start included). The library-only receding-horizon
// benchmarks are in bench_mpc.cpp.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "step_quantile.hpp"
#include "gpcddp/apps/layout_generator.hpp"
#include "gpcddp/apps/mpc_controllers.hpp"
#include "gpcddp/apps/scenario.hpp"
#include "gpcddp/montecarlo/sample_validation.hpp"

using namespace gpcddp;

namespace {

using gpcddp::bench::quantile;

// The experiment's gPC MPC policy, recording every control step's wall time.
class RecordingController final : public montecarlo::ControllerInstance {
 public:
  RecordingController(std::unique_ptr<montecarlo::ControllerInstance> inner,
                      std::vector<double>& seconds)
      : inner_(std::move(inner)), seconds_(seconds) {}
  double control(int k, const Eigen::VectorXd& x, Eigen::VectorXd& u) override {
    const double t = inner_->control(k, x, u);
    seconds_.push_back(t);
    return t;
  }
  int status() const override { return inner_->status(); }

 private:
  std::unique_ptr<montecarlo::ControllerInstance> inner_;
  std::vector<double>& seconds_;
};

class RecordingPolicy final : public montecarlo::Policy {
 public:
  RecordingPolicy(const apps::ExperimentSpec& spec, std::uint64_t seed,
                  std::vector<double>& seconds)
      : inner_(spec, seed), seconds_(seconds) {}
  std::unique_ptr<montecarlo::ControllerInstance> start(int realization) const override {
    return std::make_unique<RecordingController>(inner_.start(realization), seconds_);
  }

 private:
  apps::GpcMpcPolicy inner_;
  std::vector<double>& seconds_;
};

// The per-step time over the robot's stress suite (layout seed 1: the shipped scenario with
// another goal and other obstacles, its defaults kept), on this thread: `layouts` layouts x
// `realizations` closed-loop realizations each, Monte Carlo s(p) as shipped. The reported time
// is the summed solve time; the counters give the median and largest step, and how many took
// over the robot's 5 ms goal.
void BM_GpcMpcStressSuite(benchmark::State& state) {
  const int layouts = static_cast<int>(state.range(0)), realizations = 5;
  std::ifstream in(std::string(GPCDDP_DATA_DIR) + "/wheeled_robot.json");
  const nlohmann::json robot = nlohmann::json::parse(in);
  std::vector<apps::Scenario> suite;
  for (int i = 0; i < layouts; ++i)
    suite.push_back(apps::parseScenario(apps::generateLayout(robot, 1, i).dump(), "wheeled_robot",
                                        "layout " + std::to_string(i)));
  std::vector<double> seconds;
  for (auto _ : state) {
    seconds.clear();
    double total = 0.0;
    for (const apps::Scenario& sc : suite) {
      const apps::ExperimentSpec& spec = sc.spec;
      const montecarlo::SimulationSetup setup{spec.model, spec.parameters, spec.x0, spec.horizon,
                                              spec.initialStates};
      RecordingPolicy policy(spec, sc.seed, seconds);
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
  state.counters["steps"] = static_cast<double>(seconds.size());
  state.counters["median_step_ms"] = 1e3 * quantile(seconds, 0.5);
  state.counters["p99_step_ms"] = 1e3 * quantile(seconds, 0.99);
  state.counters["max_step_ms"] = 1e3 * *std::max_element(seconds.begin(), seconds.end());
  state.counters["steps_over_5ms"] = static_cast<double>(
      std::count_if(seconds.begin(), seconds.end(), [](double t) { return t > 5e-3; }));
}
BENCHMARK(BM_GpcMpcStressSuite)
    ->Arg(20)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
