// Golub–Welsch rules against nodes and weights computed independently in 50-digit arithmetic
// (roots of Boost.Math's polynomials by Newton, weights from the classical closed forms), and
// moment exactness against the densities' exact moments.
#include <gtest/gtest.h>

#include <stdexcept>

#include <boost/math/special_functions/beta.hpp>
#include <boost/math/special_functions/binomial.hpp>
#include <boost/math/special_functions/factorials.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/special_functions/hermite.hpp>
#include <boost/math/special_functions/jacobi.hpp>
#include <boost/math/special_functions/laguerre.hpp>
#include <boost/math/special_functions/legendre.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <functional>

#include "gpcddp/uq/gauss_quadrature.hpp"

using gpcddp::uq::FamilyKind;
using gpcddp::uq::PolynomialFamily;
using Real = boost::multiprecision::cpp_bin_float_50;
namespace bm = boost::math;

namespace {

constexpr int kMaxOrder = 40;

// Degree-n polynomial of the family (Boost's normalization) and its derivative, in 50 digits.
struct ReferencePolynomial {
  std::function<Real(int, const Real&)> value;
  std::function<Real(int, const Real&)> derivative;
};

ReferencePolynomial referenceFor(const PolynomialFamily& f) {
  const Real a = f.alpha(), b = f.beta();
  switch (f.kind()) {
    case FamilyKind::Discretized:
      throw std::logic_error("the references cover the Askey families");
    case FamilyKind::Hermite:  // He_n(x) = 2^(-n/2) H_n(x/sqrt2), He_n' = n He_{n-1}
      return {[](int n, const Real& x) {
                return pow(Real(2), -Real(n) / 2) * bm::hermite(n, x / sqrt(Real(2)));
              },
              [](int n, const Real& x) {
                return n * pow(Real(2), -Real(n - 1) / 2) * bm::hermite(n - 1, x / sqrt(Real(2)));
              }};
    case FamilyKind::Legendre:
      return {[](int n, const Real& x) { return bm::legendre_p(n, x); },
              [](int n, const Real& x) { return bm::legendre_p_prime(n, x); }};
    case FamilyKind::Laguerre: {
      const int m = static_cast<int>(f.alpha());
      return {[m](int n, const Real& x) { return bm::laguerre(n, m, x); },
              [m](int n, const Real& x) { return -bm::laguerre(n - 1, m + 1, x); }};
    }
    case FamilyKind::Jacobi:
      return {[a, b](int n, const Real& x) { return bm::jacobi(n, a, b, x); },
              [a, b](int n, const Real& x) { return bm::jacobi_prime(n, a, b, x); }};
  }
  return {};
}

// Classical weight of node x for the family's *probability* density.
Real referenceWeight(const PolynomialFamily& f, const ReferencePolynomial& p, int n,
                     const Real& x) {
  const Real a = f.alpha(), b = f.beta();
  switch (f.kind()) {
    case FamilyKind::Discretized:
      throw std::logic_error("the references cover the Askey families");
    case FamilyKind::Hermite: {
      const Real he = p.value(n - 1, x);
      return bm::factorial<Real>(n) / (Real(n) * n * he * he);
    }
    case FamilyKind::Legendre: {
      const Real d = p.derivative(n, x);
      return 1 / ((1 - x * x) * d * d);
    }
    case FamilyKind::Laguerre: {
      const Real l = p.value(n + 1, x);
      return bm::tgamma(n + a + 1) * x /
             (bm::factorial<Real>(n) * Real(n + 1) * (n + 1) * l * l * bm::tgamma(a + 1));
    }
    case FamilyKind::Jacobi: {
      const Real d = p.derivative(n, x);
      return bm::tgamma(n + a + 1) * bm::tgamma(n + b + 1) /
             (bm::tgamma(n + a + b + 1) * bm::factorial<Real>(n) * bm::beta(a + 1, b + 1) *
              (1 - x * x) * d * d);
    }
  }
  return 0;
}

// Exact E[x^k] under the probability density, in 50 digits.
Real exactMoment(const PolynomialFamily& f, int k) {
  const Real a = f.alpha(), b = f.beta();
  switch (f.kind()) {
    case FamilyKind::Discretized:
      throw std::logic_error("the references cover the Askey families");
    case FamilyKind::Hermite: {
      if (k % 2) return 0;
      Real m = 1;
      for (int i = k - 1; i > 0; i -= 2) m *= i;
      return m;
    }
    case FamilyKind::Legendre:
      return k % 2 ? Real(0) : Real(1) / (k + 1);
    case FamilyKind::Laguerre: {
      Real m = 1;
      for (int i = 1; i <= k; ++i) m *= a + i;
      return m;
    }
    case FamilyKind::Jacobi: {  // x = 2t - 1, t ~ Beta(b+1, a+1)
      const Real p = b + 1, q = a + 1;
      Real sum = 0, tj = 1;  // tj = E[t^j]
      for (int j = 0; j <= k; ++j) {
        if (j > 0) tj *= (p + j - 1) / (p + q + j - 1);
        sum += bm::binomial_coefficient<Real>(k, j) * pow(Real(2), j) * ((k - j) % 2 ? -1 : 1) * tj;
      }
      return sum;
    }
  }
  return 0;
}

std::vector<PolynomialFamily> familiesWithBoostReference() {
  return {PolynomialFamily::hermite(),          PolynomialFamily::legendre(),
          PolynomialFamily::laguerre(0.0),      PolynomialFamily::laguerre(2.0),
          PolynomialFamily::jacobi(0.0, 0.0),   PolynomialFamily::jacobi(1.5, -0.5),
          PolynomialFamily::jacobi(-0.5, -0.5), PolynomialFamily::jacobi(2.0, 3.0)};
}

std::string label(const PolynomialFamily& f) {
  return f.name() + "(" + std::to_string(f.alpha()) + "," + std::to_string(f.beta()) + ")";
}

}  // namespace

TEST(GaussQuadrature, NodesAndWeightsMatch50DigitReferenceUpToOrder40) {
  for (const auto& f : familiesWithBoostReference()) {
    const ReferencePolynomial p = referenceFor(f);
    for (int n = 1; n <= kMaxOrder; ++n) {
      const auto rule = gpcddp::uq::gaussQuadrature(f, n);
      ASSERT_EQ(rule.size(), n);
      Real previous = -1e300;
      for (int i = 0; i < n; ++i) {
        Real x = rule.nodes[i];
        for (int it = 0; it < 30; ++it) {  // Newton on the 50-digit polynomial
          const Real step = p.value(n, x) / p.derivative(n, x);
          x -= step;
          if (abs(step) < Real("1e-45") * (1 + abs(x))) break;
        }
        ASSERT_GT(x, previous) << label(f) << " n=" << n << ": reference roots not distinct";
        previous = x;
        EXPECT_NEAR(rule.nodes[i], static_cast<double>(x), 1e-13)
            << label(f) << " n=" << n << " i=" << i;
        EXPECT_NEAR(rule.weights[i], static_cast<double>(referenceWeight(f, p, n, x)), 1e-13)
            << label(f) << " n=" << n << " i=" << i;
      }
    }
  }
}

TEST(GaussQuadrature, ExactForMomentsUpToDegree2nMinus1) {
  auto families = familiesWithBoostReference();
  families.push_back(PolynomialFamily::laguerre(0.5));  // real alpha: only moments as truth
  families.push_back(PolynomialFamily::jacobi(-0.3, 4.2));
  for (const auto& f : families) {
    for (int n : {1, 2, 3, 5, 8, 13, 20, 30, 40}) {
      const auto rule = gpcddp::uq::gaussQuadrature(f, n);
      EXPECT_NEAR(rule.weights.sum(), 1.0, 1e-15) << label(f);
      EXPECT_TRUE((rule.weights.array() > 0).all()) << label(f);
      for (int i = 1; i < n; ++i) EXPECT_LT(rule.nodes[i - 1], rule.nodes[i]) << label(f);
      for (int k = 0; k <= 2 * n - 1; ++k) {
        const double exact = static_cast<double>(exactMoment(f, k));
        double sum = 0, scale = 0;
        for (int i = 0; i < n; ++i) {
          sum += rule.weights[i] * std::pow(rule.nodes[i], k);
          scale += rule.weights[i] * std::abs(std::pow(rule.nodes[i], k));
        }
        EXPECT_NEAR(sum, exact, 1e-12 * scale) << label(f) << " n=" << n << " k=" << k;
      }
    }
  }
}

TEST(GaussQuadrature, RejectsOrderBelowOne) {
  EXPECT_THROW(gpcddp::uq::gaussQuadrature(PolynomialFamily::hermite(), 0), std::invalid_argument);
}
