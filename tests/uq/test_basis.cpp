// Multi-index sets and multivariate bases: counts, order, norms and orthogonality.
#include <gtest/gtest.h>

#include <boost/math/special_functions/binomial.hpp>
#include <set>

#include "gpcddp/uq/polynomial_basis.hpp"
#include "gpcddp/uq/tensor_quadrature.hpp"

using namespace gpcddp::uq;

TEST(MultiIndexSet, CountIsBinomialUpToDegree6Dimension6) {
  for (int d = 1; d <= 6; ++d)
    for (int r = 0; r <= 6; ++r) {
      const auto set = MultiIndexSet::totalDegree(d, r);
      const double expected = boost::math::binomial_coefficient<double>(r + d, d);
      EXPECT_EQ(set.size(), static_cast<int>(expected)) << "d=" << d << " r=" << r;
      EXPECT_EQ(MultiIndexSet::totalDegreeCount(d, r), static_cast<std::int64_t>(expected));
      std::set<std::vector<int>> unique;
      int lastDegree = 0;
      for (int j = 0; j < set.size(); ++j) {
        std::vector<int> index(d);
        int total = 0;
        for (int k = 0; k < d; ++k) {
          index[k] = set(j, k);
          EXPECT_GE(index[k], 0);
          total += index[k];
        }
        EXPECT_LE(total, r);
        EXPECT_GE(total, lastDegree) << "not graded";
        lastDegree = total;
        unique.insert(index);
      }
      EXPECT_EQ(static_cast<int>(unique.size()), set.size());
      for (int k = 0; k < d; ++k) EXPECT_EQ(set(0, k), 0) << "index 0 must be the constant";
    }
}

TEST(MultiIndexSet, GradedReverseLexicographicOrder) {
  const auto set = MultiIndexSet::totalDegree(2, 2);
  const int expected[6][2] = {{0, 0}, {1, 0}, {0, 1}, {2, 0}, {1, 1}, {0, 2}};
  for (int j = 0; j < 6; ++j)
    for (int k = 0; k < 2; ++k) EXPECT_EQ(set(j, k), expected[j][k]);
  EXPECT_EQ(MultiIndexSet::totalDegreeCount(3, 2), 10);  // the robot's K + 1
  EXPECT_THROW(MultiIndexSet::totalDegree(0, 2), std::invalid_argument);
  EXPECT_THROW(MultiIndexSet::totalDegree(2, -1), std::invalid_argument);
}

TEST(PolynomialBasis, MixedFamilyValuesNormsAndOrthogonality) {
  const std::vector<PolynomialFamily> families = {PolynomialFamily::hermite(),
                                                  PolynomialFamily::legendre(),
                                                  PolynomialFamily::jacobi(1.0, 2.0)};
  const PolynomialBasis basis(families, 3);
  ASSERT_EQ(basis.size(), 20);
  // Phi_j is the product of univariate polynomials: check one by hand, He_2(x) P_1(y) = (x^2-1) y.
  Eigen::Vector3d xi(0.7, -0.4, 0.25);
  const Eigen::VectorXd phi = basis.evaluate(xi);
  for (int j = 0; j < basis.size(); ++j) {
    const auto& m = basis.multiIndices();
    if (m(j, 0) == 2 && m(j, 1) == 1 && m(j, 2) == 0) {
      EXPECT_NEAR(phi[j], (0.49 - 1.0) * (-0.4), 1e-15);
    }
    if (m(j, 0) == 1 && m(j, 1) == 0 && m(j, 2) == 0) {
      EXPECT_NEAR(phi[j], 0.7, 1e-15);
      EXPECT_NEAR(basis.norms()[j], 1.0, 1e-15);  // <He_1^2> = 1
    }
    if (m(j, 0) == 0 && m(j, 1) == 2 && m(j, 2) == 0) {
      EXPECT_NEAR(basis.norms()[j], 1.0 / 5.0, 1e-15);  // <P_2^2> = 1/5
    }
  }
  const TensorQuadrature rule(families, 4);  // exact for degree 7 per dimension
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(basis.size(), basis.size());
  for (int q = 0; q < rule.size(); ++q) {
    const Eigen::VectorXd v = basis.evaluate(rule.nodes().col(q));
    gram += rule.weights()[q] * v * v.transpose();
  }
  for (int i = 0; i < basis.size(); ++i)
    for (int j = 0; j < basis.size(); ++j)
      EXPECT_NEAR(gram(i, j), i == j ? basis.norms()[i] : 0.0, 1e-13) << i << "," << j;
}

TEST(TensorQuadrature, ProductOfOneDimensionalRules) {
  const std::vector<PolynomialFamily> families = {PolynomialFamily::hermite(),
                                                  PolynomialFamily::legendre()};
  const TensorQuadrature rule(families, std::vector<int>{3, 2});
  ASSERT_EQ(rule.size(), 6);
  EXPECT_NEAR(rule.weights().sum(), 1.0, 1e-15);
  const auto h = gaussQuadrature(families[0], 3), l = gaussQuadrature(families[1], 2);
  // first dimension fastest
  EXPECT_DOUBLE_EQ(rule.nodes()(0, 1), h.nodes[1]);
  EXPECT_DOUBLE_EQ(rule.nodes()(1, 1), l.nodes[0]);
  EXPECT_DOUBLE_EQ(rule.nodes()(1, 3), l.nodes[1]);
  EXPECT_DOUBLE_EQ(rule.weights()[4], h.weights[1] * l.weights[1]);
  // E[x^4 y^2] = 3 * 1/3 = 1 (exact: degree 4 <= 5, degree 2 <= 3)
  double m = 0;
  for (int q = 0; q < rule.size(); ++q)
    m += rule.weights()[q] * std::pow(rule.nodes()(0, q), 4) * std::pow(rule.nodes()(1, q), 2);
  EXPECT_NEAR(m, 1.0, 1e-14);
  EXPECT_THROW(TensorQuadrature(families, std::vector<int>{3}), std::invalid_argument);
}
