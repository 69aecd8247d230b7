// Smolyak sparse grids against exact moments: every monomial of total degree <= 2L - 1 in mixed
// families (Hermite: (a - 1)!!, Legendre: 1 / (a + 1), Jacobi and Laguerre: a 40-point Gauss
// rule), the Clenshaw-Curtis rule against its exactness, the known node counts of nested grids,
// and the robot's Galerkin propagation on a sparse grid against the tensor rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

#include "gpcddp/uq/uq.hpp"

namespace {

using namespace gpcddp::uq;

// E[xi^a] of a family's density, by a Gauss rule far beyond the degree (exact to rounding).
double moment(const PolynomialFamily& f, int a) {
  const QuadratureRule r = gaussQuadrature(f, 40);
  double m = 0.0;
  for (Eigen::Index i = 0; i < r.size(); ++i) m += r.weights[i] * std::pow(r.nodes[i], a);
  return m;
}

// Visits every exponent vector of total degree <= p in d dimensions.
void forEachMonomial(int d, int p, const std::function<void(const std::vector<int>&)>& visit) {
  std::vector<int> a(static_cast<std::size_t>(d), 0);
  std::function<void(int, int)> rec = [&](int k, int left) {
    if (k == d) {
      visit(a);
      return;
    }
    for (int e = 0; e <= left; ++e) {
      a[static_cast<std::size_t>(k)] = e;
      rec(k + 1, left - e);
    }
    a[static_cast<std::size_t>(k)] = 0;
  };
  rec(0, p);
}

TEST(SparseQuadrature, IntegratesEveryPolynomialOfTotalDegreeTwoLMinusOne) {
  const std::vector<PolynomialFamily> families = {
      PolynomialFamily::hermite(), PolynomialFamily::legendre(), PolynomialFamily::jacobi(1, 2),
      PolynomialFamily::laguerre(0.5)};
  for (SparseSequence seq :
       {SparseSequence::Gauss, SparseSequence::Nested, SparseSequence::ClenshawCurtis})
    for (int L = 1; L <= 4; ++L) {
      const SparseQuadrature grid(families, L, seq);
      EXPECT_NEAR(grid.weights().sum(), 1.0, 1e-13);
      forEachMonomial(4, grid.exactDegree(), [&](const std::vector<int>& a) {
        double exact = 1.0, sum = 0.0;
        for (int k = 0; k < 4; ++k) exact *= moment(families[k], a[k]);
        for (int q = 0; q < grid.size(); ++q) {
          double v = grid.weights()[q];
          for (int k = 0; k < 4; ++k) v *= std::pow(grid.nodes()(k, q), a[k]);
          sum += v;
        }
        EXPECT_NEAR(sum, exact, 1e-11 * std::max(1.0, std::abs(exact)))
            << "L " << L << " monomial " << a[0] << a[1] << a[2] << a[3];
      });
    }
}

TEST(SparseQuadrature, ClenshawCurtisIsExactToItsDegreeAndNested) {
  for (int n : {1, 3, 5, 9, 17, 33}) {
    const QuadratureRule r = clenshawCurtis(n);
    EXPECT_NEAR(r.weights.sum(), 1.0, 1e-15);
    const int exact = n % 2 == 1 ? n : n - 1;
    for (int a = 0; a <= exact; ++a) {
      double s = 0.0;
      for (int i = 0; i < n; ++i) s += r.weights[i] * std::pow(r.nodes[i], a);
      EXPECT_NEAR(s, a % 2 == 0 ? 1.0 / (a + 1) : 0.0, 1e-14) << "n " << n << " degree " << a;
    }
    if (n > 1) {
      // Every node of the rule before it, bit for bit.
      const QuadratureRule coarse = clenshawCurtis((n - 1) / 2 + 1);
      for (Eigen::Index i = 0; i < coarse.size(); ++i) EXPECT_EQ(coarse.nodes[i], r.nodes[2 * i]);
    }
  }
  EXPECT_THROW(clenshawCurtis(0), std::invalid_argument);
}

TEST(SparseQuadrature, NestedGridsHaveTheKnownNodeCounts) {
  // Clenshaw-Curtis Smolyak grids: 1, 5, 13, 29, 65 nodes in 2-D; 1, 7, 25, 69 in 3-D, less the
  // 3-D centre at L = 2, whose weight cancels exactly (-2 * 1 + 3 * 2/3 = 0) and is dropped.
  const std::vector<PolynomialFamily> two(2, PolynomialFamily::legendre()),
      three(3, PolynomialFamily::legendre());
  const int counts2[] = {1, 5, 13, 29, 65}, counts3[] = {1, 6, 25, 69};
  for (int L = 1; L <= 5; ++L)
    EXPECT_EQ(SparseQuadrature(two, L, SparseSequence::ClenshawCurtis).size(), counts2[L - 1]) << L;
  for (int L = 1; L <= 4; ++L)
    EXPECT_EQ(SparseQuadrature(three, L, SparseSequence::ClenshawCurtis).size(), counts3[L - 1])
        << L;
  // And far fewer than the tensor rule of as many points per dimension at d = 10.
  const std::vector<PolynomialFamily> ten(10, PolynomialFamily::hermite());
  const SparseQuadrature sparse(ten, 4, SparseSequence::Gauss);  // exact to degree 7: r = 3
  EXPECT_LT(sparse.size(), 10000);
  EXPECT_EQ(sparse.largestRulePoints(0), 4);
  const SparseQuadrature nested(ten, 4);  // Genz-Keister: 1, 3, 3, 9 points, fewer nodes
  EXPECT_LT(nested.size(), sparse.size());
  EXPECT_EQ(nested.largestRulePoints(0), 9);
  EXPECT_THROW(SparseQuadrature(ten, 0), std::invalid_argument);
}

// A nested sequence against its density's moments: exact to the stated degree and no further
// (rules below `sharp`: beyond, the next moment's error is below rounding), symmetric, and each
// rule holding the nodes of the one before, bit for bit.
void expectNestedSequence(const char* name, const QuadratureRule& (*rule)(int), int (*points)(int),
                          int (*degree)(int), const std::function<double(int)>& evenMoment,
                          int sharp) {
  for (int i = 0; i < kNestedRules; ++i) {
    const QuadratureRule& r = rule(i);
    ASSERT_EQ(r.size(), points(i)) << name;
    for (int a = 0; a <= degree(i) + 1; a += 2) {
      const double mu = evenMoment(a);
      double s = 0.0;
      for (Eigen::Index j = 0; j < r.size(); ++j) s += r.weights[j] * std::pow(r.nodes[j], a);
      if (a <= degree(i)) {
        EXPECT_NEAR(s, mu, 4e-15 * mu) << name << " rule " << i << " moment " << a;
      } else if (i < sharp) {  // the degree is sharp: the next even moment is off
        EXPECT_GT(std::abs(s - mu), 1e-8 * mu) << name << " rule " << i << " moment " << a;
      }
    }
    for (Eigen::Index j = 0; j < r.size(); ++j) {  // symmetric: odd moments vanish
      EXPECT_EQ(r.nodes[j], -r.nodes[r.size() - 1 - j]) << name;
      EXPECT_DOUBLE_EQ(r.weights[j], r.weights[r.size() - 1 - j]) << name;
    }
    if (i > 0) {
      const QuadratureRule& coarse = rule(i - 1);
      for (Eigen::Index j = 0; j < coarse.size(); ++j)
        EXPECT_NE(std::find(r.nodes.data(), r.nodes.data() + r.size(), coarse.nodes[j]),
                  r.nodes.data() + r.size())
            << name << " rule " << i << " lacks node " << coarse.nodes[j];
    }
  }
}

TEST(NestedRules, GenzKeisterRulesAreExactToTheirDegreeAndNested) {
  expectNestedSequence(
      "Genz-Keister", genzKeister, genzKeisterPoints, genzKeisterDegree,
      [](int a) {  // (a - 1)!!
        double m = 1.0;
        for (int t = a - 1; t > 1; t -= 2) m *= t;
        return m;
      },
      kNestedRules);
  // Published nodes (Genz and Keister 1996; there for exp(-x^2), i.e. these / sqrt(2)).
  const QuadratureRule& nine = genzKeister(2);
  EXPECT_NEAR(nine.nodes[8] / std::sqrt(2.0), 2.9592107790638380, 1e-15);
  EXPECT_NEAR(nine.nodes[7] / std::sqrt(2.0), 2.0232301911005157, 1e-15);
  EXPECT_NEAR(nine.nodes[6] / std::sqrt(2.0), 1.2247448713915890, 1e-15);
  EXPECT_NEAR(nine.nodes[5] / std::sqrt(2.0), 0.5240335474869576, 1e-15);
  // The 3-point rule is the Gauss rule.
  const QuadratureRule gauss3 = gaussQuadrature(PolynomialFamily::hermite(), 3);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(genzKeister(1).nodes[j], gauss3.nodes[j], 1e-15);
    EXPECT_NEAR(genzKeister(1).weights[j], gauss3.weights[j], 1e-15);
  }
  EXPECT_THROW(genzKeister(5), std::invalid_argument);
  EXPECT_THROW(genzKeisterPoints(-1), std::invalid_argument);
  // Legendre germs of the nested sequence take Gauss-Patterson rules: 1, 3, 3, 7, 7, 7, 15, ...
  const int legendre[] = {1, 3, 3, 7, 7, 7, 15, 15, 15, 15, 15, 15};
  for (int l = 1; l <= 12; ++l)
    EXPECT_EQ(sparseRule(PolynomialFamily::legendre(), l, SparseSequence::Nested).size(),
              legendre[l - 1])
        << l;
}

TEST(NestedRules, GaussPattersonRulesAreExactToTheirDegreeNestedAndPositive) {
  expectNestedSequence(
      "Gauss-Patterson", gaussPatterson, gaussPattersonPoints, gaussPattersonDegree,
      [](int a) { return 1.0 / (a + 1); },
      4);  // the 31-point rule's error on x^48 is 1e-17
  for (int i = 0; i < kNestedRules; ++i) {
    EXPECT_GT(gaussPatterson(i).weights.minCoeff(), 0.0) << i;
    EXPECT_LT(gaussPatterson(i).nodes.cwiseAbs().maxCoeff(), 1.0) << i;
  }
  // The 3-point rule is the Gauss rule; the 7-point rule's new nodes are Kronrod's (for n = 3 the
  // Gauss-Kronrod and Gauss-Patterson extensions coincide), e.g. 0.9604912687080203 (published).
  const QuadratureRule gauss3 = gaussQuadrature(PolynomialFamily::legendre(), 3);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(gaussPatterson(1).nodes[j], gauss3.nodes[j], 1e-15);
  EXPECT_NEAR(gaussPatterson(2).nodes[6], 0.9604912687080203, 1e-15);
  EXPECT_NEAR(gaussPatterson(2).nodes[4], 0.4342437493468026, 1e-15);
  EXPECT_THROW(gaussPatterson(5), std::invalid_argument);
}

TEST(NestedRules, NestedHermiteGridsShareNodesAcrossLevels) {
  // The sequence is the smallest rule exact to degree 2l - 1: 1, 3, 3, 9, 9, 9, 9, 9, 19, ...
  const int points[] = {1, 3, 3, 9, 9, 9, 9, 9, 19, 19, 19, 19};
  for (int l = 1; l <= 12; ++l) {
    const QuadratureRule r = sparseRule(PolynomialFamily::hermite(), l, SparseSequence::Nested);
    EXPECT_EQ(r.size(), points[l - 1]) << l;
    EXPECT_EQ(SparseQuadrature({PolynomialFamily::hermite()}, l, SparseSequence::Nested).size(),
              points[l - 1])
        << l;
  }
  // In 2-D the grid's nodes are the union of its tensor products' nodes (nested: no node of a
  // product is new to the larger products), counted here by brute force.
  const std::vector<PolynomialFamily> two(2, PolynomialFamily::hermite());
  for (int L = 1; L <= 9; ++L) {
    std::set<std::pair<double, double>> all;
    for (int l1 = 1; l1 <= L; ++l1)
      for (int l2 = 1; l1 + l2 <= L + 1; ++l2) {
        const QuadratureRule a = sparseRule(two[0], l1, SparseSequence::Nested),
                             b = sparseRule(two[1], l2, SparseSequence::Nested);
        for (Eigen::Index i = 0; i < a.size(); ++i)
          for (Eigen::Index j = 0; j < b.size(); ++j) all.insert({a.nodes[i], b.nodes[j]});
      }
    const SparseQuadrature grid(two, L, SparseSequence::Nested);
    // Nodes whose weights cancel are dropped: at most the union.
    EXPECT_LE(grid.size(), static_cast<int>(all.size())) << L;
    EXPECT_GE(grid.size(), static_cast<int>(all.size()) - 4) << L;
    for (int q = 0; q < grid.size(); ++q)
      EXPECT_EQ(all.count({grid.nodes()(0, q), grid.nodes()(1, q)}), 1u) << L;
  }
  // Fewer nodes than the Gauss sequence at the same exactness in 6 germs from level 4 on.
  const std::vector<PolynomialFamily> six(6, PolynomialFamily::hermite());
  for (int L = 4; L <= 6; ++L)
    EXPECT_LT(SparseQuadrature(six, L, SparseSequence::Nested).size(),
              SparseQuadrature(six, L, SparseSequence::Gauss).size())
        << L;
}

}  // namespace
