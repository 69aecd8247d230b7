// Constrained DDP on the deterministic models: one solve from zero controls, the time per
// DDP iteration (solve time / iterations), and the backward pass's components.
#include <benchmark/benchmark.h>

#include "../tests/support/reference_problems.hpp"
#include "gpcddp/ddp/constrained_ddp_solver.hpp"
#include "gpcddp/ddp/gpc/chance_constraint.hpp"
#include "gpcddp/ddp/gpc/gpc_dynamics.hpp"
#include "gpcddp/ddp/jacobian_blocks.hpp"

using namespace gpcddp::ddp;

static OptimalControlProblem robot() {
  return gpcddp::testing::robotProblem({{1.5, 1.5, 0.5}}, {3, 3, 0});
}

static OptimalControlProblem quadrotor() {
  return gpcddp::testing::quadrotorProblem();
}

static void runSolve(benchmark::State& state, const OptimalControlProblem& p, const VectorXd& x0) {
  ConstrainedDdpSolver solver(p);
  const MatrixXd u0 = MatrixXd::Zero(p.controlSize(), p.horizon);
  int iterations = 0;
  double seconds = 0;
  for (auto _ : state) {
    const SolverResult& r = solver.solve(x0, u0);
    iterations += r.iterations;
    seconds += r.wallTime;
  }
  state.counters["iterations"] = static_cast<double>(iterations) / state.iterations();
  state.counters["us_per_iteration"] = 1e6 * seconds / iterations;
}

static void BM_RobotSolve(benchmark::State& state) {
  runSolve(state, robot(), Eigen::Vector3d::Zero());
}
BENCHMARK(BM_RobotSolve)->Unit(benchmark::kMillisecond);

static void BM_QuadrotorSolve(benchmark::State& state) {
  runSolve(state, quadrotor(), gpcddp::testing::quadrotorStart());
}
BENCHMARK(BM_QuadrotorSolve)->Unit(benchmark::kMillisecond);

// The gPC-expanded robot dynamics and Jacobians at one knot, serial or with the quadrature nodes
// under oneTBB: measures where node parallelism pays.
static void BM_GpcRobotCalcDiff(benchmark::State& state) {
  const int points = static_cast<int>(state.range(0));
  const bool parallel = state.range(1) != 0;
  const auto system = gpcddp::testing::paperRobotGpcSystem(2, points);
  const GpcDynamics f(system, parallel);
  auto data = f.createData();
  VectorXd X = system->deterministicCoefficients(Eigen::Vector3d(0.5, 0.4, 0.7));
  for (int i = 0; i < X.size(); ++i)
    if (i % system->terms() != 0) X[i] = 0.01 * (i % 5);
  const Eigen::Vector2d u(20, 15);
  for (auto _ : state) {
    f.calcDiff(*data, X, u);
    benchmark::DoNotOptimize(data->fx.data());
  }
  state.counters["nodes"] = system->quadrature().size();
}
BENCHMARK(BM_GpcRobotCalcDiff)->ArgsProduct({{3, 5, 8}, {0, 1}})->UseRealTime();

// The two O(n^3) products of a backward-pass knot, V fx and the lower half of (V fx)^T fx, with fx
// of the gPC dynamics of the paper's systems (robot n(K+1) = 30, quadrotor 72): as dense products
// (arg 0) and through the Jacobian's zero / c I / dense block structure (arg 1).
static void BM_BackwardProducts(benchmark::State& state, bool quadrotorSystem) {
  const auto system = quadrotorSystem ? gpcddp::testing::paperQuadrotorGpcSystem()
                                      : gpcddp::testing::paperRobotGpcSystem();
  const GpcDynamics f(system);
  auto data = f.createData();
  VectorXd x = VectorXd::Constant(system->stateSize(), 0.1);
  VectorXd X = system->deterministicCoefficients(x);
  for (int i = 0; i < X.size(); ++i)
    if (i % system->terms() != 0) X[i] = 1e-3 * (i % 5);
  const VectorXd u = VectorXd::Constant(system->controlSize(), quadrotorSystem ? 1.2 : 20.0);
  f.calcDiff(*data, X, u);
  const int n = system->expandedSize();
  const MatrixXd A = MatrixXd::Random(n, n);
  const MatrixXd V = A * A.transpose();
  MatrixXd VF(n, n), VFt(n, n), Q(n, n);
  const JacobianBlocks dense;
  const JacobianBlocks& blocks = state.range(0) ? data->fxBlocks : dense;
  for (auto _ : state) {
    blocks.multiplyRight(V, data->fx, VF);
    VFt = VF.transpose();
    Q.setZero();
    blocks.addProductLower(VFt, data->fx, Q);
    benchmark::DoNotOptimize(Q.data());
  }
  state.counters["expanded_state"] = n;
  state.counters["dense_blocks"] = data->fxBlocks.denseCount();
}
BENCHMARK_CAPTURE(BM_BackwardProducts, robot, false)->Arg(0)->Arg(1);
BENCHMARK_CAPTURE(BM_BackwardProducts, quadrotor, true)->Arg(0)->Arg(1);

// The robot's chance constraints (3 obstacles) at one knot: value, and gradients + Hessians with
// respect to the 30 gPC coefficients, at a state with spread (after 20 knots of driving).
static void BM_ChanceConstraintDerivatives(benchmark::State& state) {
  const auto system = gpcddp::testing::paperRobotGpcSystem();
  const GpcChanceConstraints g(system, {0, 1},
                               {{Eigen::Vector2d(0.9, 2.1), 0.45},
                                {Eigen::Vector2d(2.1, 0.9), 0.45},
                                {Eigen::Vector2d(2.3, 2.9), 0.25}},
                               0.95, std::make_shared<GaussianScaling>());
  const GpcDynamics f(system);
  auto data = f.createData();
  VectorXd X = system->initialCoefficients(Eigen::Vector3d::Zero());
  for (int k = 0; k < 20; ++k) {
    f.calc(*data, X, Eigen::Vector2d(20, 15));
    X = data->xNext;
  }
  const auto gData = g.createData(system->expandedSize(), 2);
  const VectorXd u = VectorXd::Zero(2);
  for (auto _ : state) {
    g.calcDiff(*gData, 20, X, u);
    benchmark::DoNotOptimize(gData->gxx[0].data());
  }
}
BENCHMARK(BM_ChanceConstraintDerivatives);

BENCHMARK_MAIN();
