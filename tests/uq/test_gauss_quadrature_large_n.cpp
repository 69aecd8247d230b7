// Gauss rules of 1000 and 10000 points against an independent truth: every checked node is
// refined by Newton on the orthonormal three-term recurrence in 50-digit arithmetic
// (Boost.Multiprecision; the recurrence coefficients from the classical closed forms in alpha and
// beta, Hermite's directly rather than folded onto Laguerre as the library does), and its weight
// is the 50-digit Christoffel number 1 / sum_k phihat_k(x)^2 there. Low moments against closed
// forms, the sum of the weights, and the weights below the smallest normal double (returned as 0).
// The 50-digit reference costs O(n) per node, so only a subset of the nodes is checked: both ends,
// where the nodes crowd, the bulk, and the last representable weights of the tails.
#include <gtest/gtest.h>

#include <stdexcept>

#include <algorithm>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "gpcddp/uq/gauss_quadrature.hpp"

using gpcddp::uq::FamilyKind;
using gpcddp::uq::PolynomialFamily;
using gpcddp::uq::QuadratureRule;
using Real = boost::multiprecision::cpp_bin_float_50;

namespace {

// The monic recurrence p_{k+1} = (x - a_k) p_k - b_k p_{k-1} of the probability density, in
// 50 digits: a[k], k <= n, and s[k] = sqrt(b_k), k <= n + 1 (s[0] = 0).
struct Recurrence {
  std::vector<Real> a, s;
};

Recurrence recurrenceOf(const PolynomialFamily& f, int n) {
  const Real al = f.alpha(), be = f.beta(), ab = al + be;
  Recurrence r;
  r.a.resize(n + 1);
  r.s.resize(n + 2);
  for (int k = 0; k <= n; ++k) {
    const Real K = k;
    switch (f.kind()) {
      case FamilyKind::Discretized:
        throw std::logic_error("the references cover the Askey families");
      case FamilyKind::Hermite:
      case FamilyKind::Legendre:
        r.a[k] = 0;
        break;
      case FamilyKind::Laguerre:
        r.a[k] = 2 * K + 1 + al;
        break;
      case FamilyKind::Jacobi:
        r.a[k] =
            k == 0 ? (be - al) / (ab + 2) : (be * be - al * al) / ((2 * K + ab) * (2 * K + ab + 2));
        break;
    }
  }
  for (int k = 1; k <= n + 1; ++k) {
    const Real K = k;
    Real b;
    switch (f.kind()) {
      case FamilyKind::Discretized:
        throw std::logic_error("the references cover the Askey families");
      case FamilyKind::Hermite:
        b = K;
        break;
      case FamilyKind::Legendre:
        b = K * K / (4 * K * K - 1);
        break;
      case FamilyKind::Laguerre:
        b = K * (K + al);
        break;
      case FamilyKind::Jacobi:
        b = k == 1 ? 4 * (al + 1) * (be + 1) / ((ab + 2) * (ab + 2) * (ab + 3))
                   : 4 * K * (K + al) * (K + be) * (K + ab) /
                         ((2 * K + ab) * (2 * K + ab) * (2 * K + ab + 1) * (2 * K + ab - 1));
        break;
    }
    r.s[k] = sqrt(b);
  }
  return r;
}

struct AtPoint {
  Real value, derivative, sumOfSquares;  // phihat_n, phihat_n', sum_{k<n} phihat_k^2
  int signChanges = 0;                   // in phihat_0 .. phihat_n: the roots above x
};

AtPoint orthonormalAt(const Recurrence& r, int n, const Real& x) {
  Real p = 1, previous = 0, d = 0, dPrevious = 0;
  AtPoint at;
  for (int k = 0; k < n; ++k) {
    at.sumOfSquares += p * p;
    const Real next = ((x - r.a[k]) * p - r.s[k] * previous) / r.s[k + 1];
    const Real nextD = (p + (x - r.a[k]) * d - r.s[k] * dPrevious) / r.s[k + 1];
    if ((next < 0) != (p < 0)) ++at.signChanges;
    previous = p;
    p = next;
    dPrevious = d;
    d = nextD;
  }
  at.value = p;
  at.derivative = d;
  return at;
}

struct Reference {
  Real node, weight;
  int rootsAbove = 0;  // sign changes at the double node: n - i or n - i - 1 for root i
};

// Newton from a double node (accurate to ~1e-15): usually two sweeps, the node after the second
// step exact to ~1e-50 and the weight at the first iterate (~1e-30 from the root) to far more
// digits than double has.
Reference referenceFrom(const Recurrence& r, int n, double node) {
  Reference ref;
  Real x = node;
  AtPoint at = orthonormalAt(r, n, x);
  ref.rootsAbove = at.signChanges;
  Real step = at.value / at.derivative;
  for (int it = 0; it < 10 && abs(step) >= Real("1e-28") * (1 + abs(x)); ++it) {
    x -= step;
    at = orthonormalAt(r, n, x);
    step = at.value / at.derivative;
  }
  ref.weight = 1 / at.sumOfSquares;
  ref.node = x - step;
  return ref;
}

std::string label(const PolynomialFamily& f, int n) {
  std::ostringstream s;
  s << f.name() << "(" << f.alpha() << ", " << f.beta() << ") n=" << n;
  return s.str();
}

std::string scientific(double value) {
  std::ostringstream s;
  s << std::setprecision(2) << std::scientific << value;
  return s.str();
}

// Both ends (`atEnds` nodes each), `bulk` nodes spread evenly, and around the first and last
// weight that is not 0 (the underflow boundary of the Hermite and Laguerre tails).
std::vector<int> nodesToCheck(const QuadratureRule& rule, int atEnds, int bulk) {
  const int n = static_cast<int>(rule.size());
  std::set<int> picked;
  for (int j = 0; j < atEnds; ++j) {
    picked.insert(j);
    picked.insert(n - 1 - j);
  }
  for (int j = 1; j <= bulk; ++j) picked.insert(static_cast<int>(j * (n - 1.0) / (bulk + 1)));
  int firstNonzero = 0, lastNonzero = n - 1;
  while (rule.weights[firstNonzero] == 0.0) ++firstNonzero;
  while (rule.weights[lastNonzero] == 0.0) --lastNonzero;
  for (int i : {firstNonzero - 1, firstNonzero, lastNonzero, lastNonzero + 1})
    if (i >= 0 && i < n) picked.insert(i);
  return {picked.begin(), picked.end()};
}

struct Accuracy {
  double node = 0.0;    // max |x - x_ref| / (|x_ref| + 1e-3): relative, absolute near 0
  double weight = 0.0;  // max relative error of the weights the reference puts above DBL_MIN
};

Accuracy checkAgainstReference(const PolynomialFamily& f, int n, int atEnds, int bulk) {
  const QuadratureRule rule = gpcddp::uq::gaussQuadrature(f, n);
  const Recurrence r = recurrenceOf(f, n);
  const Real smallestNormal = std::numeric_limits<double>::min();
  Accuracy worst;
  for (int i : nodesToCheck(rule, atEnds, bulk)) {
    const Reference ref = referenceFrom(r, n, rule.nodes[i]);
    EXPECT_TRUE(ref.rootsAbove == n - i || ref.rootsAbove == n - i - 1)
        << label(f, n) << " i=" << i << ": the node is not root " << i;
    const double nodeError =
        static_cast<double>(abs(Real(rule.nodes[i]) - ref.node) / (abs(ref.node) + Real("1e-3")));
    worst.node = std::max(worst.node, nodeError);
    EXPECT_LE(nodeError, 1e-12) << label(f, n) << " i=" << i << " x=" << rule.nodes[i];
    if (ref.weight < smallestNormal * Real("0.999999")) {
      EXPECT_EQ(rule.weights[i], 0.0) << label(f, n) << " i=" << i << ": below DBL_MIN";
      continue;
    }
    if (ref.weight < smallestNormal * Real("1.000001")) continue;  // either is right
    const double weightError =
        static_cast<double>(abs(Real(rule.weights[i]) - ref.weight) / ref.weight);
    worst.weight = std::max(worst.weight, weightError);
    EXPECT_LE(weightError, 1e-12) << label(f, n) << " i=" << i << " x=" << rule.nodes[i]
                                  << " w=" << rule.weights[i];
  }
  return worst;
}

// E[x^k] under the probability density, from the closed forms (in 50 digits: the Jacobi sum
// alternates).
double exactMoment(const PolynomialFamily& f, int k) {
  const Real a = f.alpha(), b = f.beta();
  Real m = 0;
  switch (f.kind()) {
    case FamilyKind::Discretized:
      throw std::logic_error("the references cover the Askey families");
    case FamilyKind::Hermite:
      m = k % 2 ? 0 : 1;
      for (int i = k - 1; i > 0; i -= 2) m *= i;
      break;
    case FamilyKind::Legendre:
      m = k % 2 ? Real(0) : Real(1) / (k + 1);
      break;
    case FamilyKind::Laguerre:
      m = 1;
      for (int i = 1; i <= k; ++i) m *= a + i;
      break;
    case FamilyKind::Jacobi: {  // x = 2u - 1, u ~ Beta(b + 1, a + 1)
      Real uj = 1, binomial = 1;
      for (int j = 0; j <= k; ++j) {
        if (j > 0) {
          uj *= (b + j) / (a + b + 1 + j);
          binomial *= Real(k - j + 1) / j;
        }
        m += binomial * pow(Real(2), j) * ((k - j) % 2 ? -1 : 1) * uj;
      }
      break;
    }
  }
  return static_cast<double>(m);
}

std::vector<PolynomialFamily> families() {
  return {PolynomialFamily::hermite(),         PolynomialFamily::legendre(),
          PolynomialFamily::laguerre(0.0),     PolynomialFamily::laguerre(0.5),
          PolynomialFamily::jacobi(1.5, -0.5), PolynomialFamily::jacobi(-0.5, -0.5)};
}

}  // namespace

TEST(GaussQuadratureLargeN, MatchesFiftyDigitReferenceAtOrder1000) {
  // Chebyshev's (-1/2, -1/2) nodes are also roots of lower-degree polynomials (cos((2i+1)pi/2n)
  // of T_n and T_{n/5}); (-0.9, 3) and Laguerre(-0.9) put roots very close to an end.
  auto all = families();
  all.push_back(PolynomialFamily::jacobi(-0.9, 3.0));
  all.push_back(PolynomialFamily::laguerre(-0.9));
  for (const auto& f : all) {
    const Accuracy a = checkAgainstReference(f, 1000, 6, 24);
    RecordProperty(label(f, 1000) + " node", scientific(a.node));
    RecordProperty(label(f, 1000) + " weight", scientific(a.weight));
  }
}

// Excluded from the sanitized run (scripts/run_sanitized_tests.sh): 50-digit sweeps of 10^4 steps.
TEST(GaussQuadratureLargeN, MatchesFiftyDigitReferenceAtOrder10000) {
  for (const auto& f : {PolynomialFamily::hermite(), PolynomialFamily::legendre(),
                        PolynomialFamily::laguerre(0.5), PolynomialFamily::jacobi(1.5, -0.5)}) {
    const Accuracy a = checkAgainstReference(f, 10000, 2, 3);
    RecordProperty(label(f, 10000) + " node", scientific(a.node));
    RecordProperty(label(f, 10000) + " weight", scientific(a.weight));
  }
}

TEST(GaussQuadratureLargeN, LowMomentsMatchClosedForms) {
  auto all = families();
  all.push_back(PolynomialFamily::laguerre(-0.999));
  all.push_back(PolynomialFamily::jacobi(-0.999, -0.999));
  all.push_back(PolynomialFamily::jacobi(20.0, 3.0));
  for (const auto& f : all) {
    const bool main = f == PolynomialFamily::hermite() || f == PolynomialFamily::legendre() ||
                      f == PolynomialFamily::laguerre(0.5) ||
                      f == PolynomialFamily::jacobi(1.5, -0.5);
    for (int n : {1000, 10000}) {
      if (n == 10000 && !main) continue;  // n = 10000 for the four families of the benchmark
      const QuadratureRule rule = gpcddp::uq::gaussQuadrature(f, n);
      for (int k = 0; k <= 12; ++k) {
        double sum = 0.0, scale = 0.0;
        for (Eigen::Index i = 0; i < rule.size(); ++i) {
          const double term = rule.weights[i] * std::pow(rule.nodes[i], k);
          sum += term;
          scale += std::abs(term);
        }
        EXPECT_NEAR(sum, exactMoment(f, k), 1e-13 * scale) << label(f, n) << " k=" << k;
      }
    }
  }
}

TEST(GaussQuadratureLargeN, FiniteOrderedAndWeightsNormalOrZero) {
  auto all = families();
  all.push_back(PolynomialFamily::laguerre(-0.999));
  all.push_back(PolynomialFamily::laguerre(1e6));
  all.push_back(PolynomialFamily::jacobi(1e6, 0.0));
  for (const auto& f : all) {
    for (int n : {64, 65, 363, 364, 727, 728, 2001}) {
      const QuadratureRule rule = gpcddp::uq::gaussQuadrature(f, n);
      ASSERT_EQ(rule.size(), n);
      ASSERT_TRUE(rule.nodes.allFinite() && rule.weights.allFinite()) << label(f, n);
      long double sum = 0.0L;  // ~1e-19 per term: the weights' own error, not the summation's
      for (double w : rule.weights) sum += w;
      EXPECT_NEAR(static_cast<double>(sum), 1.0, 1e-15) << label(f, n);
      for (int i = 1; i < n; ++i) ASSERT_LT(rule.nodes[i - 1], rule.nodes[i]) << label(f, n);
      // 0 only in the tails, and no subnormal weights (they would carry few digits).
      int firstNonzero = 0, lastNonzero = n - 1;
      while (rule.weights[firstNonzero] == 0.0) ++firstNonzero;
      while (rule.weights[lastNonzero] == 0.0) --lastNonzero;
      for (int i = firstNonzero; i <= lastNonzero; ++i)
        EXPECT_GE(rule.weights[i], std::numeric_limits<double>::min()) << label(f, n) << i;
    }
  }
}

TEST(GaussQuadratureLargeN, SymmetricFamiliesGiveExactlySymmetricRules) {
  for (const auto& f : {PolynomialFamily::hermite(), PolynomialFamily::legendre(),
                        PolynomialFamily::jacobi(2.5, 2.5)}) {
    for (int n : {999, 1000}) {
      const QuadratureRule rule = gpcddp::uq::gaussQuadrature(f, n);
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(rule.nodes[i], -rule.nodes[n - 1 - i]) << label(f, n) << " i=" << i;
        EXPECT_EQ(rule.weights[i], rule.weights[n - 1 - i]) << label(f, n) << " i=" << i;
      }
      if (n % 2 == 1) {
        EXPECT_EQ(rule.nodes[n / 2], 0.0);
      }
    }
  }
}

TEST(GaussQuadratureLargeN, UncomputableRuleThrowsNamingFamilyAndOrder) {
  // alpha = 1e300: the recurrence coefficients overflow double.
  try {
    gpcddp::uq::gaussQuadrature(PolynomialFamily::laguerre(1e300), 100);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("100-point laguerre (alpha 1e+300)"), std::string::npos)
        << e.what();
  }
}
