// Sobol' indices from gPC coefficients against closed forms: the Ishigami function (Legendre,
// the standard benchmark of sensitivity analysis), an additive sum of independent terms in mixed
// families (exact at its degree), a pure interaction, a deterministic output, bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "gpcddp/uq/uq.hpp"

namespace {

using namespace gpcddp::uq;
using Eigen::MatrixXd;
using Eigen::VectorXd;

TEST(SobolIndices, IshigamiFunctionMatchesItsClosedForm) {
  // f = sin x1 + a sin^2 x2 + b x3^4 sin x1, x_k ~ U(-pi, pi) (Ishigami and Homma 1990):
  // V1 = (1 + b pi^4 / 5)^2 / 2, V2 = a^2 / 8, V13 = b^2 pi^8 (1/18 - 1/50), V = V1 + V2 + V13.
  const double a = 7.0, b = 0.1, pi = M_PI;
  const double v1 = 0.5 * std::pow(1.0 + b * std::pow(pi, 4) / 5.0, 2), v2 = a * a / 8.0;
  const double v13 = b * b * std::pow(pi, 8) * (1.0 / 18.0 - 1.0 / 50.0), v = v1 + v2 + v13;
  const std::vector<PolynomialFamily> families(3, PolynomialFamily::legendre());
  const PolynomialBasis basis(families, 16);
  const TensorQuadrature rule(families, 20);
  const MatrixXd c = project(
      [&](const Eigen::Ref<const VectorXd>& xi, Eigen::Ref<VectorXd> out) {
        const double x1 = pi * xi[0], x2 = pi * xi[1], x3 = pi * xi[2];
        out[0] = std::sin(x1) + a * std::pow(std::sin(x2), 2) + b * std::pow(x3, 4) * std::sin(x1);
      },
      1, basis, rule);
  const SobolIndices s = sobolIndices(c, basis);
  // The expansion's variance converges to V, its indices to the function's (to 1e-6 at r = 16).
  EXPECT_NEAR(expansionVariance(c, basis.norms())[0], v, 1e-5 * v);
  EXPECT_NEAR(s.first(0, 0), v1 / v, 1e-6);
  EXPECT_NEAR(s.first(0, 1), v2 / v, 1e-6);
  EXPECT_NEAR(s.first(0, 2), 0.0, 1e-6);
  EXPECT_NEAR(s.total(0, 0), (v1 + v13) / v, 1e-6);
  EXPECT_NEAR(s.total(0, 1), v2 / v, 1e-6);
  EXPECT_NEAR(s.total(0, 2), v13 / v, 1e-6);
}

TEST(SobolIndices, AdditiveTermsInMixedFamiliesAreExact) {
  // f = 2 xi1 + 3 xi2^2 + 1, xi1 ~ N(0, 1) (Hermite), xi2 ~ U(-1, 1) (Legendre):
  // VAR(2 xi1) = 4, VAR(3 xi2^2) = 9 (1/5 - 1/9) = 0.8; additive, so first = total.
  // The second output, g = xi1 xi2, is a pure interaction: first 0, total 1 for both.
  const std::vector<PolynomialFamily> families = {PolynomialFamily::hermite(),
                                                  PolynomialFamily::legendre()};
  const PolynomialBasis basis(families, 3);
  const TensorQuadrature rule(families, 4);
  const MatrixXd c = project(
      [](const Eigen::Ref<const VectorXd>& xi, Eigen::Ref<VectorXd> out) {
        out[0] = 2.0 * xi[0] + 3.0 * xi[1] * xi[1] + 1.0;
        out[1] = xi[0] * xi[1];
        out[2] = 5.0;  // deterministic
      },
      3, basis, rule);
  const SobolIndices s = sobolIndices(c, basis);
  EXPECT_NEAR(s.first(0, 0), 4.0 / 4.8, 1e-14);
  EXPECT_NEAR(s.first(0, 1), 0.8 / 4.8, 1e-14);
  EXPECT_NEAR(s.total(0, 0), 4.0 / 4.8, 1e-14);
  EXPECT_NEAR(s.total(0, 1), 0.8 / 4.8, 1e-14);
  EXPECT_NEAR(s.first(1, 0), 0.0, 1e-14);
  EXPECT_NEAR(s.first(1, 1), 0.0, 1e-14);
  EXPECT_NEAR(s.total(1, 0), 1.0, 1e-14);
  EXPECT_NEAR(s.total(1, 1), 1.0, 1e-14);
  // No variance: 0 everywhere, never NaN.
  EXPECT_EQ(s.first.row(2).norm(), 0.0);
  EXPECT_EQ(s.total.row(2).norm(), 0.0);
  EXPECT_TRUE(s.first.allFinite() && s.total.allFinite());
}

TEST(SobolIndices, RefusesMismatchedOrNonFiniteCoefficients) {
  const PolynomialBasis basis(std::vector<PolynomialFamily>(2, PolynomialFamily::hermite()), 2);
  EXPECT_THROW(sobolIndices(MatrixXd::Zero(1, basis.size() + 1), basis), std::invalid_argument);
  MatrixXd c = MatrixXd::Ones(1, basis.size());
  c(0, 3) = std::nan("");
  EXPECT_THROW(sobolIndices(c, basis), std::invalid_argument);
}

}  // namespace
