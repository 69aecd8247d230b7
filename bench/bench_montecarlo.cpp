// s(p) estimation: M = 10^5 germs per knot over 60 knots (robot, K+1 = 10), on 1 and 2 threads.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "gpcddp/ddp/models/wheeled_robot.hpp"
#include "gpcddp/montecarlo/monte_carlo_scaling.hpp"

using namespace gpcddp;

static void BM_ScalingRefresh(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const ddp::GpcSystem system(
      std::make_shared<ddp::WheeledRobot>(0.02),
      std::vector<uq::RandomVariable>(3, uq::RandomVariable::normalFromVariance(0.2, 1.5e-3)), {},
      ddp::GpcSettings{2, {}});
  const long M = 100000;
  montecarlo::MonteCarloScaling scaling(system, M, 1, threads > 1);
  Eigen::MatrixXd states(system.expandedSize(), 60);
  for (int k = 0; k < 60; ++k) {
    states.col(k) = system.deterministicCoefficients(Eigen::Vector3d(0.05 * k, 0.05 * k, 0.7));
    for (int j = 1; j < system.terms(); ++j) {
      states(system.index(0, j), k) = 0.001 * k * std::sin(j + 1.0);
      states(system.index(1, j), k) = 0.001 * k * std::cos(2.0 * j);
    }
  }
  Eigen::VectorXd s(60);
  for (auto _ : state) {
    scaling.compute(system, {0, 1}, states, 0.95, s);
    benchmark::DoNotOptimize(s.data());
  }
  state.counters["samples_per_second"] = benchmark::Counter(
      static_cast<double>(M) * 60 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ScalingRefresh)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
