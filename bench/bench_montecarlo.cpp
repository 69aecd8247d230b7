// s(p) estimation over the robot's 61 knots (K+1 = 10): plain Monte Carlo and scrambled Sobol'
// germs at several M, one refresh per benchmark iteration, without reuse (every knot estimated),
// serial; and the parallel refresh at M = 10^5 on 1 and 2 threads.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "gpcddp/ddp/models/wheeled_robot.hpp"
#include "gpcddp/montecarlo/monte_carlo_scaling.hpp"

using namespace gpcddp;

namespace {

const ddp::GpcSystem& robotSystem() {
  static const ddp::GpcSystem system(
      std::make_shared<ddp::WheeledRobot>(0.02),
      std::vector<uq::RandomVariable>(3, uq::RandomVariable::normalFromVariance(0.2, 1.5e-3)), {},
      ddp::GpcSettings{2, {}});
  return system;
}

Eigen::MatrixXd robotStates(const ddp::GpcSystem& system, int knots) {
  Eigen::MatrixXd states(system.expandedSize(), knots);
  for (int k = 0; k < knots; ++k) {
    states.col(k) = system.deterministicCoefficients(Eigen::Vector3d(0.05 * k, 0.05 * k, 0.7));
    for (int j = 1; j < system.terms(); ++j) {
      states(system.index(0, j), k) = 0.001 * (k + 1) * std::sin(j + 1.0);
      states(system.index(1, j), k) = 0.001 * (k + 1) * std::cos(2.0 * j);
    }
  }
  return states;
}

// alternate: refreshes alternate between the trajectory and one whose y spread is a third as
// large (another s(p) at every knot), so the previous refresh's value is no guess of the quantile.
void refresh(benchmark::State& state, montecarlo::MonteCarloScaling& scaling, int knots,
             bool alternate = false) {
  const ddp::GpcSystem& system = robotSystem();
  const Eigen::MatrixXd states = robotStates(system, knots);
  Eigen::MatrixXd narrow = states;
  for (int j = 1; j < system.terms(); ++j) narrow.row(system.index(1, j)) /= 3.0;
  Eigen::VectorXd s(knots);
  bool flip = false;
  for (auto _ : state) {
    scaling.compute(system, {0, 1}, alternate && flip ? narrow : states, 0.95, s);
    flip = !flip;
    benchmark::DoNotOptimize(s.data());
  }
  state.counters["knots_per_second"] =
      benchmark::Counter(static_cast<double>(knots), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

static void BM_ScalingRefreshSerial(benchmark::State& state) {
  montecarlo::MonteCarloScalingOptions o;
  o.samples = state.range(0);
  o.sampling =
      state.range(1) ? montecarlo::GermSampling::ScrambledSobol : montecarlo::GermSampling::Random;
  o.randomizations = 16;
  o.reuseTolerance = 0.0;
  o.parallel = false;
  montecarlo::MonteCarloScaling scaling(robotSystem(), o, 1);
  refresh(state, scaling, 61, state.range(2) != 0);
}
BENCHMARK(BM_ScalingRefreshSerial)
    ->ArgNames({"M", "sobol", "alternate"})
    ->Args({16384, 1, 0})
    ->Args({16384, 1, 1})
    ->Args({4096, 1, 0})
    ->Args({20000, 0, 0})
    ->Unit(benchmark::kMillisecond);

static void BM_ScalingRefreshParallel(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  montecarlo::MonteCarloScaling scaling(robotSystem(), 100000, 1, threads > 1);
  refresh(state, scaling, 61);
}
BENCHMARK(BM_ScalingRefreshParallel)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
