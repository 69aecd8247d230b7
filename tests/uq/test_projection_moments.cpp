// Galerkin projection and analytic moments against closed forms.
#include <gtest/gtest.h>

#include <boost/math/special_functions/factorials.hpp>
#include <cmath>

#include "gpcddp/uq/galerkin_projection.hpp"
#include "gpcddp/uq/moments.hpp"

using namespace gpcddp::uq;

TEST(GalerkinProjection, LognormalHasClosedFormHermiteCoefficients) {
  // exp(s xi), xi ~ N(0,1): coefficient j = s^j exp(s^2/2) / j!.
  const double s = 0.6;
  const int r = 10;
  const PolynomialBasis basis({PolynomialFamily::hermite()}, r);
  const TensorQuadrature rule({PolynomialFamily::hermite()}, 30);
  const Eigen::MatrixXd c = project(
      [s](const Eigen::Ref<const Eigen::VectorXd>& xi, Eigen::Ref<Eigen::VectorXd> out) {
        out[0] = std::exp(s * xi[0]);
      },
      1, basis, rule);
  for (int j = 0; j <= r; ++j) {
    const double exact = std::pow(s, j) * std::exp(0.5 * s * s) / boost::math::factorial<double>(j);
    EXPECT_NEAR(c(0, j), exact, 1e-14 * std::max(1.0, exact)) << "j=" << j;
  }
  // Mean exact; variance = exp(s^2) sum_{j=1..r} s^(2j)/j! for the truncated expansion, which
  // tends to the lognormal variance (e^{s^2} - 1) e^{s^2}.
  EXPECT_NEAR(expansionMean(c)[0], std::exp(0.5 * s * s), 1e-14);
  double truncated = 0;
  for (int j = 1; j <= r; ++j) truncated += std::pow(s * s, j) / boost::math::factorial<double>(j);
  truncated *= std::exp(s * s);
  const double variance = expansionVariance(c, basis.norms())[0];
  EXPECT_NEAR(variance, truncated, 1e-13);
  EXPECT_NEAR(variance, (std::exp(s * s) - 1) * std::exp(s * s), 1e-9);
  // Evaluating the expansion reproduces the function up to the omitted terms j > r.
  const double x = 0.8;
  Eigen::VectorXd he(31);
  PolynomialFamily::hermite().evaluate(x, he);
  double omitted = 0;
  for (int j = r + 1; j <= 30; ++j)
    omitted += std::pow(s, j) * std::exp(0.5 * s * s) / boost::math::factorial<double>(j) * he[j];
  const Eigen::VectorXd at = evaluateExpansion(c, basis, Eigen::VectorXd::Constant(1, x));
  EXPECT_NEAR(at[0] + omitted, std::exp(s * x), 1e-14);
}

TEST(GalerkinProjection, MixedFamilyCovarianceMatchesClosedForm) {
  // xi1 ~ N(0,1) (Hermite), xi2 ~ U[-1,1] (Legendre).
  // F = (2 + 3 xi1 + xi2,  xi1 xi2 + xi2^2,  exp(xi1) sin(xi2) truncated).
  // Cov(F1, F1) = 9 + 1/3; Cov(F2, F2) = E[xi1^2 xi2^2] + Var(xi2^2) = 1/3 + (1/5 - 1/9);
  // Cov(F1, F2) = E[(3 xi1 + xi2)(xi1 xi2 + xi2^2 - 1/3)] = 3 E[xi1^2 xi2] + E[xi2^3] = 0.
  const std::vector<PolynomialFamily> fam = {PolynomialFamily::hermite(), PolynomialFamily::legendre()};
  const PolynomialBasis basis(fam, 2);
  const TensorQuadrature rule(fam, 3);
  const Eigen::MatrixXd c = project(
      [](const Eigen::Ref<const Eigen::VectorXd>& xi, Eigen::Ref<Eigen::VectorXd> out) {
        out[0] = 2 + 3 * xi[0] + xi[1];
        out[1] = xi[0] * xi[1] + xi[1] * xi[1];
      },
      2, basis, rule);
  const Eigen::VectorXd mean = expansionMean(c);
  EXPECT_NEAR(mean[0], 2.0, 1e-15);
  EXPECT_NEAR(mean[1], 1.0 / 3.0, 1e-15);
  const Eigen::MatrixXd cov = expansionCovariance(c, basis.norms());
  EXPECT_NEAR(cov(0, 0), 9.0 + 1.0 / 3.0, 1e-13);
  EXPECT_NEAR(cov(1, 1), 1.0 / 3.0 + 1.0 / 5.0 - 1.0 / 9.0, 1e-14);
  EXPECT_NEAR(cov(0, 1), 0.0, 1e-14);
  EXPECT_NEAR(cov(1, 0), cov(0, 1), 0.0);
  const Eigen::VectorXd var = expansionVariance(c, basis.norms());
  EXPECT_NEAR(var[0], cov(0, 0), 1e-14);
  EXPECT_NEAR(var[1], cov(1, 1), 1e-14);
}

TEST(GalerkinProjection, ProjectorMatrixMatchesFunctionForm) {
  const std::vector<PolynomialFamily> fam = {PolynomialFamily::laguerre(1.0), PolynomialFamily::jacobi(0.5, 0.5)};
  const PolynomialBasis basis(fam, 3);
  const TensorQuadrature rule(fam, 5);
  const GalerkinProjector projector(basis, rule);
  Eigen::MatrixXd values(1, rule.size());
  for (int q = 0; q < rule.size(); ++q) values(0, q) = std::pow(rule.nodes()(0, q), 2) * rule.nodes()(1, q);
  const Eigen::MatrixXd c = projector.project(values);
  // The projection of a polynomial in the span is exact: evaluating it reproduces the polynomial.
  Eigen::Vector2d xi(2.5, -0.3);
  EXPECT_NEAR(evaluateExpansion(c, basis, xi)[0], 2.5 * 2.5 * -0.3, 1e-12);
  // Mean: E[x^2] E[y] with x ~ Gamma(2,1) (E[x^2] = 2*3 = 6), y ~ Jacobi(0.5,0.5) (mean 0);
  // variance: E[x^4] E[y^2] = (2*3*4*5) * 1/4 = 30 (Jacobi(1/2,1/2) is the semicircle law on
  // [-1, 1], E[y^2] = 1/4).
  EXPECT_NEAR(c(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(expansionVariance(c, basis.norms())[0], 30.0, 1e-11);
}

TEST(Moments, RejectsMismatchedSizes) {
  Eigen::MatrixXd c(2, 3);
  Eigen::VectorXd g(4);
  EXPECT_THROW(expansionCovariance(c, g), std::invalid_argument);
}
