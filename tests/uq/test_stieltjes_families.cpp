// Distributions outside the Askey scheme: their Stieltjes families' Gauss rules integrate the
// moments E[zeta^k], k <= 2n - 1, as the closed forms give them (lognormal, Weibull, triangular,
// truncated normal), an empirical distribution's rules reproduce the sample's moments, and the
// procedure on a normal's discretization reproduces the Hermite recurrence (a second method).
#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <cmath>
#include <random>

#include "gpcddp/uq/uq.hpp"

namespace {

using namespace gpcddp::uq;

// E[zeta^k] by the variable's n-point Gauss rule (in physical units).
long double ruleMoment(const RandomVariable& v, int n, int k) {
  const QuadratureRule r = gaussQuadrature(v.family(), n);
  long double m = 0.0L;
  for (Eigen::Index i = 0; i < r.size(); ++i)
    m += r.weights[i] * std::pow(static_cast<long double>(v.toPhysical(r.nodes[i])), k);
  return m;
}

void expectMoments(const RandomVariable& v, int n, const std::function<long double(int)>& exact,
                   double tolerance, const char* what) {
  for (int k = 0; k <= 2 * n - 1; ++k) {
    const long double e = exact(k), got = ruleMoment(v, n, k);
    EXPECT_LE(std::abs(static_cast<double>((got - e) / e)), tolerance)
        << what << " n " << n << " k " << k << ": " << static_cast<double>(got) << " vs "
        << static_cast<double>(e);
  }
}

TEST(StieltjesFamilies, LognormalMomentsMatchTheClosedForm) {
  for (double sigma : {0.1, 0.5, 1.0}) {
    const double mu = 0.3;
    const RandomVariable v = RandomVariable::lognormal(mu, sigma);
    EXPECT_EQ(v.family().kind(), FamilyKind::Discretized);
    EXPECT_NEAR(v.mean(), std::exp(mu + 0.5 * sigma * sigma), 1e-13 * v.mean());
    expectMoments(
        v, 8,
        [&](int k) {
          return std::exp(static_cast<long double>(k * mu + 0.5 * k * k * sigma * sigma));
        },
        sigma <= 0.5 ? 1e-12 : 1e-9, "lognormal");
  }
}

TEST(StieltjesFamilies, WeibullMomentsMatchTheClosedForm) {
  for (double shape : {0.8, 1.5, 3.0}) {
    const double scale = 2.0;
    const RandomVariable v = RandomVariable::weibull(shape, scale);
    expectMoments(
        v, 6,
        [&](int k) {
          return std::pow(2.0L, k) * std::tgamma(1.0L + static_cast<long double>(k) / shape);
        },
        1e-10, "weibull");
  }
}

TEST(StieltjesFamilies, TriangularMomentsMatchTheClosedForm) {
  const double a = -1.0, c = 0.5, b = 2.0;
  const RandomVariable v = RandomVariable::triangular(a, c, b);
  // E[x^k] = 2/((b-a)(c-a)) int_a^c x^k (x-a) + 2/((b-a)(b-c)) int_c^b x^k (b-x).
  auto exact = [&](int k) {
    const long double A = a, B = b, C = c, K = k;
    auto left = [&](long double x) {
      return std::pow(x, K + 2) / (K + 2) - A * std::pow(x, K + 1) / (K + 1);
    };
    auto right = [&](long double x) {
      return B * std::pow(x, K + 1) / (K + 1) - std::pow(x, K + 2) / (K + 2);
    };
    return 2 / ((B - A) * (C - A)) * (left(C) - left(A)) +
           2 / ((B - A) * (B - C)) * (right(B) - right(C));
  };
  expectMoments(v, 10, exact, 1e-12, "triangular");
  EXPECT_EQ(v.family().supportLower(), (a - v.mean()) / std::sqrt(v.variance()));
}

// The moments by Boost.Math's adaptive Gauss-Kronrod quadrature of x^k times the density in long
// double (an independent method: the moment recursion loses 1e-11 to cancellation by k = 19).
TEST(StieltjesFamilies, TruncatedNormalMomentsMatchAnAdaptiveQuadrature) {
  const double mu = 0.2, s = 1.5, lo = -1.0, hi = 3.0;
  const RandomVariable v = RandomVariable::truncatedNormal(mu, s, lo, hi);
  using GK = boost::math::quadrature::gauss_kronrod<long double, 61>;
  auto pdf = [&](long double x) { return std::exp(-0.5L * std::pow((x - mu) / s, 2)); };
  const long double Z = GK::integrate(pdf, lo, hi, 8, 1e-17L);
  expectMoments(
      v, 10,
      [&](int k) {
        return GK::integrate([&](long double x) { return std::pow(x, k) * pdf(x); }, lo, hi, 8,
                             1e-17L) /
               Z;
      },
      1e-12, "truncated normal");
}

TEST(StieltjesFamilies, EmpiricalRulesReproduceTheSampleMoments) {
  std::mt19937_64 rng(3);
  std::gamma_distribution<double> g(2.0, 1.5);
  std::vector<double> sample(500);
  for (double& x : sample) x = g(rng);
  const RandomVariable v = RandomVariable::empirical(sample);
  expectMoments(
      v, 6,
      [&](int k) {
        long double sum = 0.0L;
        for (double x : sample) sum += std::pow(static_cast<long double>(x), k);
        return sum / sample.size();
      },
      1e-11, "empirical");
  // Samples are drawn from the sample itself.
  boost::random::mt19937 engine(5);
  for (int i = 0; i < 20; ++i)
    EXPECT_TRUE(std::binary_search(v.definition().begin(), v.definition().end(), v.sample(engine)));
  EXPECT_THROW(RandomVariable::empirical({1.0, 1.0}), std::invalid_argument);
}

TEST(StieltjesFamilies, TheProcedureReproducesTheHermiteRecurrence) {
  // A normal cut at +-40 std is the normal to rounding: alpha_k = 0, beta_k = k.
  const RandomVariable v = RandomVariable::truncatedNormal(0.0, 1.0, -1e300, 1e300 * 0 + 40.0);
  for (int k = 1; k <= 20; ++k) {
    EXPECT_NEAR(v.family().monicDiagonal(k), 0.0, 1e-11) << k;
    EXPECT_NEAR(v.family().monicOffDiagonalSquared(k), k, 1e-11 * k) << k;
  }
}

TEST(StieltjesFamilies, QuantilesAndBadInput) {
  const RandomVariable v = RandomVariable::weibull(2.0, 1.0);
  // F(x) = 1 - exp(-x^2): the germ quantile of u maps back to x = sqrt(-log(1 - u)).
  for (double u : {1e-6, 0.3, 0.9, 1 - 1e-9})
    EXPECT_NEAR(v.toPhysical(v.germQuantile(u)), std::sqrt(-std::log1p(-u)), 1e-12);
  EXPECT_THROW(RandomVariable::lognormal(0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(RandomVariable::lognormal(0.0, 3.0), std::invalid_argument);
  EXPECT_THROW(RandomVariable::triangular(1.0, 0.0, 2.0), std::invalid_argument);
  EXPECT_THROW(RandomVariable::truncatedNormal(0.0, 1.0, 2.0, 1.0), std::invalid_argument);
  EXPECT_THROW(RandomVariable::weibull(0.1, 1.0), std::invalid_argument);
  // A rule beyond the table is refused, never extrapolated.
  EXPECT_THROW(gaussQuadrature(v.family(), RandomVariable::kDiscretizedDegree + 2),
               std::invalid_argument);
}

}  // namespace
