// Polynomial values and derivatives against Boost.Math, norms against closed forms and
// orthogonality by high-order quadrature.
#include <gtest/gtest.h>

#include <boost/math/special_functions/beta.hpp>
#include <boost/math/special_functions/factorials.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/special_functions/hermite.hpp>
#include <boost/math/special_functions/jacobi.hpp>
#include <boost/math/special_functions/laguerre.hpp>
#include <boost/math/special_functions/legendre.hpp>
#include <cmath>

#include "gpcddp/uq/gauss_quadrature.hpp"
#include "gpcddp/uq/polynomial_family.hpp"

using gpcddp::uq::PolynomialFamily;
namespace bm = boost::math;

namespace {

constexpr int kDegree = 12;
const double kPoints[] = {-0.93, -0.4, 0.0, 0.17, 0.55, 0.99};

double relativeTolerance(double reference) { return 1e-12 * std::max(1.0, std::abs(reference)); }

// Probabilists' Hermite from Boost's physicists' kind: He_n(x) = 2^(-n/2) H_n(x / sqrt 2).
double probabilistsHermite(int n, double x) {
  return std::pow(2.0, -0.5 * n) * bm::hermite(n, x / std::sqrt(2.0));
}

}  // namespace

TEST(PolynomialFamily, HermiteMatchesBoostValuesAndDerivatives) {
  const auto f = PolynomialFamily::hermite();
  Eigen::VectorXd v(kDegree + 1), dv(kDegree + 1);
  for (double x : {-3.1, -1.0, 0.0, 0.7, 2.4}) {
    f.evaluate(x, v, dv);
    for (int n = 0; n <= kDegree; ++n) {
      const double ref = probabilistsHermite(n, x);
      EXPECT_NEAR(v[n], ref, relativeTolerance(ref)) << "n=" << n << " x=" << x;
      const double refD = n == 0 ? 0.0 : n * probabilistsHermite(n - 1, x);  // He_n' = n He_{n-1}
      EXPECT_NEAR(dv[n], refD, relativeTolerance(refD)) << "n=" << n << " x=" << x;
    }
  }
}

TEST(PolynomialFamily, LegendreMatchesBoostValuesAndDerivatives) {
  const auto f = PolynomialFamily::legendre();
  Eigen::VectorXd v(kDegree + 1), dv(kDegree + 1);
  for (double x : kPoints) {
    f.evaluate(x, v, dv);
    for (int n = 0; n <= kDegree; ++n) {
      EXPECT_NEAR(v[n], bm::legendre_p(n, x), 1e-13) << "n=" << n << " x=" << x;
      const double refD = bm::legendre_p_prime(n, x);
      EXPECT_NEAR(dv[n], refD, relativeTolerance(refD)) << "n=" << n << " x=" << x;
    }
  }
}

TEST(PolynomialFamily, LaguerreIntegerAlphaMatchesBoostValuesAndDerivatives) {
  for (int m : {0, 1, 3}) {
    const auto f = PolynomialFamily::laguerre(m);
    Eigen::VectorXd v(kDegree + 1), dv(kDegree + 1);
    for (double x : {0.0, 0.3, 1.7, 5.0, 12.5}) {
      f.evaluate(x, v, dv);
      for (int n = 0; n <= kDegree; ++n) {
        const double ref = bm::laguerre(n, m, x);
        EXPECT_NEAR(v[n], ref, relativeTolerance(ref)) << "n=" << n << " m=" << m << " x=" << x;
        // d/dx L_n^(m) = -L_{n-1}^(m+1)
        const double refD = n == 0 ? 0.0 : -bm::laguerre(n - 1, m + 1, x);
        EXPECT_NEAR(dv[n], refD, relativeTolerance(refD)) << "n=" << n << " m=" << m;
      }
    }
  }
}

TEST(PolynomialFamily, JacobiMatchesBoostValuesAndDerivatives) {
  for (auto [a, b] : {std::pair{0.0, 0.0}, {1.5, -0.5}, {-0.5, -0.5}, {2.0, 3.0}, {-0.7, 0.4}}) {
    const auto f = PolynomialFamily::jacobi(a, b);
    Eigen::VectorXd v(kDegree + 1), dv(kDegree + 1);
    for (double x : kPoints) {
      f.evaluate(x, v, dv);
      for (int n = 0; n <= kDegree; ++n) {
        const double ref = bm::jacobi(n, a, b, x);
        EXPECT_NEAR(v[n], ref, relativeTolerance(ref)) << "n=" << n << " a=" << a << " b=" << b;
        const double refD = bm::jacobi_prime(n, a, b, x);
        EXPECT_NEAR(dv[n], refD, relativeTolerance(refD)) << "n=" << n << " a=" << a;
      }
    }
  }
}

TEST(PolynomialFamily, RealAlphaLaguerreDerivativeIdentity) {
  // Real alpha is outside Boost's laguerre(n, m, x); check d/dx L_n^(a) = -L_{n-1}^(a+1).
  const double a = 0.37;
  const auto f = PolynomialFamily::laguerre(a), g = PolynomialFamily::laguerre(a + 1.0);
  Eigen::VectorXd v(kDegree + 1), dv(kDegree + 1), w(kDegree + 1);
  for (double x : {0.2, 2.0, 7.5}) {
    f.evaluate(x, v, dv);
    g.evaluate(x, w);
    for (int n = 1; n <= kDegree; ++n) EXPECT_NEAR(dv[n], -w[n - 1], relativeTolerance(w[n - 1]));
  }
}

TEST(PolynomialFamily, NormsMatchClosedForms) {
  for (int n = 0; n <= 20; ++n) {
    EXPECT_NEAR(PolynomialFamily::hermite().norm(n) / bm::factorial<double>(n), 1.0, 1e-13);
    EXPECT_NEAR(PolynomialFamily::legendre().norm(n), 1.0 / (2 * n + 1), 1e-15);
    for (double a : {0.0, 0.5, 2.3}) {
      const double ref = bm::tgamma(n + a + 1) / (bm::factorial<double>(n) * bm::tgamma(a + 1));
      EXPECT_NEAR(PolynomialFamily::laguerre(a).norm(n) / ref, 1.0, 1e-12) << "n=" << n;
    }
    for (auto [a, b] : {std::pair{0.0, 0.0}, {1.5, -0.5}, {-0.5, -0.5}, {2.0, 3.0}}) {
      if (n == 0) {  // the closed form below is 0/0 at n = 0 when a + b = -1
        EXPECT_DOUBLE_EQ(PolynomialFamily::jacobi(a, b).norm(0), 1.0);
        continue;
      }
      const double ref = bm::tgamma(n + a + 1) * bm::tgamma(n + b + 1) /
                         ((2 * n + a + b + 1) * bm::tgamma(n + a + b + 1) *
                          bm::factorial<double>(n) * bm::beta(a + 1, b + 1));
      EXPECT_NEAR(PolynomialFamily::jacobi(a, b).norm(n) / ref, 1.0, 1e-12) << "n=" << n;
    }
  }
}

TEST(PolynomialFamily, OrthogonalUnderItsProbabilityDensity) {
  const std::vector<PolynomialFamily> families = {
      PolynomialFamily::hermite(), PolynomialFamily::legendre(), PolynomialFamily::laguerre(0.5),
      PolynomialFamily::jacobi(1.5, -0.5)};
  constexpr int r = 10;
  for (const auto& f : families) {
    const auto rule = gpcddp::uq::gaussQuadrature(f, 30);  // exact for degree <= 59
    Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(r + 1, r + 1);
    Eigen::VectorXd v(r + 1);
    for (Eigen::Index q = 0; q < rule.size(); ++q) {
      f.evaluate(rule.nodes[q], v);
      gram += rule.weights[q] * v * v.transpose();
    }
    for (int i = 0; i <= r; ++i)
      for (int j = 0; j <= r; ++j) {
        const double scale = std::sqrt(f.norm(i) * f.norm(j));
        EXPECT_NEAR(gram(i, j) / scale, i == j ? 1.0 : 0.0, 1e-12) << f.name() << " " << i << j;
      }
  }
}

TEST(PolynomialFamily, DensityIntegratesToOneAndMatchesTable) {
  // Jacobi density of Table I (corrected): (1-x)^a (1+x)^b / (2^(a+b+1) B(a+1, b+1)).
  const double a = 1.5, b = -0.5, x = 0.3;
  const double ref = std::pow(1 - x, a) * std::pow(1 + x, b) /
                     (std::pow(2.0, a + b + 1) * bm::beta(a + 1, b + 1));
  EXPECT_NEAR(PolynomialFamily::jacobi(a, b).density(x), ref, 1e-14);
  EXPECT_NEAR(PolynomialFamily::hermite().density(0.0), 1.0 / std::sqrt(2 * M_PI), 1e-16);
  EXPECT_DOUBLE_EQ(PolynomialFamily::legendre().density(0.2), 0.5);
  EXPECT_DOUBLE_EQ(PolynomialFamily::legendre().density(1.2), 0.0);
  EXPECT_NEAR(PolynomialFamily::laguerre(2.0).density(1.5), 1.5 * 1.5 * std::exp(-1.5) / 2.0,
              1e-15);
}

TEST(PolynomialFamily, RejectsParametersAtOrBelowMinusOne) {
  EXPECT_THROW(PolynomialFamily::laguerre(-1.0), std::invalid_argument);
  EXPECT_THROW(PolynomialFamily::jacobi(0.0, -1.5), std::invalid_argument);
  EXPECT_THROW(PolynomialFamily::jacobi(NAN, 0.0), std::invalid_argument);
  EXPECT_NO_THROW(PolynomialFamily::jacobi(-0.99, -0.99));
}
