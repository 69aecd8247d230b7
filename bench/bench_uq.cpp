// uq benchmarks: Gauss rule generation (small and large n) and multivariate basis evaluation.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "gpcddp/uq/galerkin_projection.hpp"
#include "gpcddp/uq/gauss_quadrature.hpp"
#include "gpcddp/uq/polynomial_basis.hpp"
#include "gpcddp/uq/sobol_indices.hpp"
#include "gpcddp/uq/nested_rules.hpp"
#include "gpcddp/uq/sparse_quadrature.hpp"
#include "gpcddp/uq/tensor_quadrature.hpp"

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
// 7) on Gauss rules (1) and on the nested Genz-Keister rules (2).
static void BM_ProjectorSetupD10(benchmark::State& state) {
  const std::vector<PolynomialFamily> families(10, PolynomialFamily::hermite());
  const PolynomialBasis basis(families, 3);
  const long kind = state.range(0);
  genzKeister(0);  // the rules are computed once per process, not per grid
  for (auto _ : state) {
    if (kind > 0) {
      const SparseQuadrature grid(families, 4,
                                  kind == 1 ? SparseSequence::Gauss : SparseSequence::Nested);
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
BENCHMARK(BM_ProjectorSetupD10)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("sparse")
    ->Unit(benchmark::kMillisecond);

// The Ishigami function (a = 7, b = 0.1, uniform on [-pi, pi]^3) projected on the total-degree
// Legendre basis of degree r with the tensor Gauss rule of r + 2 points per dimension: rule,
// tabulation, the function at every node and the projection (bench/compare_openturns_scipy.py
// runs the same task in OpenTURNS).
static void BM_ProjectIshigami(benchmark::State& state) {
  const int r = static_cast<int>(state.range(0));
  const std::vector<PolynomialFamily> families(3, PolynomialFamily::legendre());
  Eigen::MatrixXd last;
  for (auto _ : state) {
    const PolynomialBasis basis(families, r);
    const TensorQuadrature rule(families, r + 2);
    const Eigen::MatrixXd c = project(
        [](const Eigen::Ref<const Eigen::VectorXd>& xi, Eigen::Ref<Eigen::VectorXd> out) {
          const double x1 = M_PI * xi[0], x2 = M_PI * xi[1], x3 = M_PI * xi[2];
          const double s2 = std::sin(x2);
          out[0] = std::sin(x1) + 7.0 * s2 * s2 + 0.1 * x3 * x3 * x3 * x3 * std::sin(x1);
        },
        1, basis, rule);
    benchmark::DoNotOptimize(c.data());
    last = c;
  }
  // The Sobol' indices of the expansion against the closed form: the largest deviation.
  const double pi = M_PI, v1 = 0.5 * std::pow(1.0 + 0.1 * std::pow(pi, 4) / 5.0, 2), v2 = 49.0 / 8;
  const double v13 = 0.01 * std::pow(pi, 8) * (1.0 / 18 - 1.0 / 50), v = v1 + v2 + v13;
  const SobolIndices si = sobolIndices(last, PolynomialBasis(families, r));
  const double first[3] = {v1 / v, v2 / v, 0.0}, total[3] = {(v1 + v13) / v, v2 / v, v13 / v};
  double err = 0.0;
  for (int a = 0; a < 3; ++a)
    err = std::max({err, std::abs(si.first(0, a) - first[a]), std::abs(si.total(0, a) - total[a])});
  state.counters["sobol_error"] = err;
  state.counters["terms"] = last.cols();
}
BENCHMARK(BM_ProjectIshigami)->Arg(8)->Arg(12)->Unit(benchmark::kMicrosecond);

// First-order and total Sobol' indices from the coefficients of that expansion.
static void BM_SobolFromCoefficients(benchmark::State& state) {
  const int r = static_cast<int>(state.range(0));
  const std::vector<PolynomialFamily> families(3, PolynomialFamily::legendre());
  const PolynomialBasis basis(families, r);
  const Eigen::MatrixXd c = Eigen::MatrixXd::Ones(1, basis.size());
  for (auto _ : state) {
    const SobolIndices s = sobolIndices(c, basis);
    benchmark::DoNotOptimize(s.total.data());
  }
}
BENCHMARK(BM_SobolFromCoefficients)->Arg(8)->Arg(12)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
