// Random variables: germ maps, exact two-term expansions, moments and sampling.
#include <gtest/gtest.h>

#include <cmath>

#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/gamma.hpp>
#include <random>

#include "gpcddp/uq/random_variable.hpp"

using namespace gpcddp::uq;

namespace {
void expectSampleMoments(const RandomVariable& v, double mean, double variance) {
  std::mt19937_64 engine(12345);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = v.sample(engine);
    sum += z;
    sum2 += z * z;
  }
  const double m = sum / n, var = sum2 / n - m * m;
  // 6 standard errors: the seed is fixed, so this is deterministic; the bound is a real check.
  EXPECT_NEAR(m, mean, 6 * std::sqrt(variance / n)) << v.distributionName();
  EXPECT_NEAR(var, variance, 6 * variance * std::sqrt(2.0 / n) * 2) << v.distributionName();
}

// Mean and variance of the two-term expansion coefficient0 phi0 + coefficient1 phi1.
void expectExpansionMoments(const RandomVariable& v, double mean, double variance) {
  EXPECT_NEAR(v.mean(), mean, 1e-14 * std::max(1.0, std::abs(mean))) << v.distributionName();
  EXPECT_NEAR(v.variance(), variance, 1e-13 * std::max(1.0, variance)) << v.distributionName();
  // The expansion is the map itself: c0 + c1 phi1(xi) == toPhysical(xi).
  for (double xi : {-0.5, 0.2, 0.9}) {
    Eigen::VectorXd phi(2);
    v.family().evaluate(xi, phi);
    EXPECT_NEAR(v.coefficient0() + v.coefficient1() * phi[1], v.toPhysical(xi), 1e-14);
  }
}
}  // namespace

TEST(RandomVariable, NormalPaperParameters) {
  const auto d = RandomVariable::normalFromVariance(0.2, 1.5e-3);
  EXPECT_EQ(d.family().kind(), FamilyKind::Hermite);
  EXPECT_NEAR(d.scale(), std::sqrt(1.5e-3), 1e-16);
  EXPECT_NEAR(d.toPhysical(1.0), 0.2 + std::sqrt(1.5e-3), 1e-16);  // zeta = mu + sigma xi
  expectExpansionMoments(d, 0.2, 1.5e-3);
  expectSampleMoments(d, 0.2, 1.5e-3);
}

TEST(RandomVariable, UniformPaperParameters) {
  const double mu = 1.140e-7;
  const auto kd = RandomVariable::uniformAround(mu, mu / 3);
  EXPECT_EQ(kd.family().kind(), FamilyKind::Legendre);
  EXPECT_NEAR(kd.toPhysical(-1.0), mu - mu / 3, 1e-22);
  expectExpansionMoments(kd, mu, std::pow(2 * mu / 3, 2) / 12);
  expectSampleMoments(kd, mu, std::pow(2 * mu / 3, 2) / 12);
}

TEST(RandomVariable, BetaOnIntervalMatchesBoostDistribution) {
  const double a = 2.0, b = 5.0, low = 1.0, high = 3.0;
  const auto v = RandomVariable::beta(a, b, low, high);
  EXPECT_EQ(v.family().kind(), FamilyKind::Jacobi);
  EXPECT_DOUBLE_EQ(v.family().alpha(), b - 1);
  EXPECT_DOUBLE_EQ(v.family().beta(), a - 1);
  const boost::math::beta_distribution<> ref(a, b);
  const double mean = low + (high - low) * boost::math::mean(ref);
  const double var = std::pow(high - low, 2) * boost::math::variance(ref);
  expectExpansionMoments(v, mean, var);
  expectSampleMoments(v, mean, var);
}

TEST(RandomVariable, GammaMatchesBoostDistribution) {
  const auto v = RandomVariable::gamma(3.5, 0.4);
  EXPECT_EQ(v.family().kind(), FamilyKind::Laguerre);
  EXPECT_DOUBLE_EQ(v.family().alpha(), 2.5);
  const boost::math::gamma_distribution<> ref(3.5, 0.4);
  expectExpansionMoments(v, boost::math::mean(ref), boost::math::variance(ref));
  expectSampleMoments(v, boost::math::mean(ref), boost::math::variance(ref));
}

TEST(RandomVariable, RejectsInvalidParametersNamingThem) {
  try {
    RandomVariable::normalFromVariance(0.2, -1.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("variance"), std::string::npos);
  }
  EXPECT_THROW(RandomVariable::uniform(2.0, 1.0), std::invalid_argument);
  EXPECT_THROW(RandomVariable::beta(0.0, 1.0, 0, 1), std::invalid_argument);
  EXPECT_THROW(RandomVariable::gamma(1.0, -2.0), std::invalid_argument);
  EXPECT_THROW(RandomVariable::normal(NAN, 1.0), std::invalid_argument);
  EXPECT_NO_THROW(RandomVariable::normal(1.0, 0.0));  // a deterministic value is allowed
  // Parameters whose variance overflows double: refused, not a variance of inf or NaN.
  EXPECT_THROW(RandomVariable::uniform(-1e308, 1e308), std::invalid_argument);
  EXPECT_THROW(RandomVariable::normal(0.0, 1e300), std::invalid_argument);
  EXPECT_THROW(RandomVariable::gamma(1.0, 1e300), std::invalid_argument);
  EXPECT_TRUE(std::isfinite(RandomVariable::uniform(-1e150, 1e150).variance()));
}

// Quantiles of truncated normals far in a tail, against the distribution function integrated
// numerically (Simpson, the density scaled by its value at the bound nearer the mean so that
// nothing underflows): the distribution function itself rounds to 1 beyond about 8 sigma.
TEST(RandomVariable, TruncatedNormalQuantilesFarInATail) {
  struct Case {
    double low, high;
  };
  for (const Case c : {Case{10.0, 12.0}, Case{8.0, INFINITY}, Case{-12.0, -10.0}, Case{3.0, 4.0}}) {
    const RandomVariable v = RandomVariable::truncatedNormal(0.0, 1.0, c.low, c.high);
    const double nearest = std::min(std::abs(c.low), std::abs(c.high));
    const double lo = c.low, hi = std::isinf(c.high) ? c.low + 12.0 : c.high;
    const auto mass = [&](double x) {  // integral of exp(-(t^2 - nearest^2) / 2) over [lo, x]
      const int n = 20000;
      const double h = (x - lo) / n;
      double sum = 0.0;
      for (int i = 0; i <= n; ++i) {
        const double t = lo + i * h;
        const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        sum += w * std::exp(-(t * t - nearest * nearest) / 2.0);
      }
      return sum * h / 3.0;
    };
    const double total = mass(hi);
    for (double u : {0.1, 0.5, 0.9}) {
      const double x = v.quantile(u);
      EXPECT_NEAR(mass(x) / total, u, 1e-9) << c.low << " " << c.high << " u " << u;
    }
  }
}
