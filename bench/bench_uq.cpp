// uq benchmarks: Gauss rule generation (small and large n) and multivariate basis evaluation.
#include <benchmark/benchmark.h>

#include "gpcddp/uq/galerkin_projection.hpp"
#include "gpcddp/uq/gauss_quadrature.hpp"
#include "gpcddp/uq/polynomial_basis.hpp"
#include "gpcddp/uq/sparse_quadrature.hpp"

using namespace gpcddp::uq;

static void BM_GaussRule(benchmark::State& state, PolynomialFamily family) {
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(gaussQuadrature(family, n));
}
BENCHMARK_CAPTURE(BM_GaussRule, hermite, PolynomialFamily::hermite())->DenseRange(5, 40, 5);
BENCHMARK_CAPTURE(BM_GaussRule, legendre, PolynomialFamily::legendre())->Arg(5)->Arg(20)->Arg(40);
BENCHMARK_CAPTURE(BM_GaussRule, laguerre, PolynomialFamily::laguerre(0.5))
    ->Arg(5)
    ->Arg(20)
    ->Arg(40);
BENCHMARK_CAPTURE(BM_GaussRule, jacobi, PolynomialFamily::jacobi(1.5, -0.5))
    ->Arg(5)
    ->Arg(20)
    ->Arg(40);

// Large rules, side by side with SciPy's roots_hermitenorm / roots_legendre / roots_genlaguerre /
// roots_jacobi on the same n (bench/scipy_gauss_rules.py): O(n^2), one sweep of the recurrence per
// node.
BENCHMARK_CAPTURE(BM_GaussRule, hermite_large, PolynomialFamily::hermite())
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GaussRule, legendre_large, PolynomialFamily::legendre())
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GaussRule, laguerre_large, PolynomialFamily::laguerre(0.5))
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GaussRule, jacobi_large, PolynomialFamily::jacobi(1.5, -0.5))
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond);

static void BM_BasisEvaluate(benchmark::State& state) {
  const int r = static_cast<int>(state.range(0)), d = static_cast<int>(state.range(1));
  const PolynomialBasis basis(std::vector<PolynomialFamily>(d, PolynomialFamily::hermite()), r);
  Eigen::VectorXd xi = Eigen::VectorXd::LinSpaced(d, -0.5, 0.8), phi(basis.size());
  for (auto _ : state) {
    basis.evaluate(xi, phi);
    benchmark::DoNotOptimize(phi.data());
    xi[0] += 1e-9;
  }
  state.counters["K+1"] = basis.size();
}
BENCHMARK(BM_BasisEvaluate)->Args({2, 3})->Args({4, 6});

// Building the Galerkin projector (the basis tabulated at every node) for d = 10 Hermite germs,
// r = 3 (286 terms): the tensor rule of 3 points per dimension (59049 nodes; 4 points would be
// 10^6 nodes and 4.6 GB for the two tables) against the Smolyak grid of level 4 (exact to degree
// 7).
static void BM_ProjectorSetupD10(benchmark::State& state) {
  const std::vector<PolynomialFamily> families(10, PolynomialFamily::hermite());
  const PolynomialBasis basis(families, 3);
  const bool sparse = state.range(0) == 1;
  for (auto _ : state) {
    if (sparse) {
      const SparseQuadrature grid(families, 4, SparseSequence::Gauss);
      const GalerkinProjector projector(basis, grid);
      benchmark::DoNotOptimize(projector.projector().data());
      state.counters["nodes"] = grid.size();
    } else {
      const TensorQuadrature grid(families, 3);
      const GalerkinProjector projector(basis, grid);
      benchmark::DoNotOptimize(projector.projector().data());
      state.counters["nodes"] = grid.size();
    }
  }
}
BENCHMARK(BM_ProjectorSetupD10)->Arg(0)->Arg(1)->ArgName("sparse")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
