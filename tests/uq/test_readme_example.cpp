// The uq example of docs/library.md, verbatim, with its results checked against closed forms.
#include <gtest/gtest.h>

#include <gpcddp/uq/uq.hpp>

using namespace gpcddp::uq;

TEST(ReadmeExample, RobotVelocityMoments) {
  // d, r_R, r_L ~ Normal(0.2, variance 1.5e-3), as in the paper's wheeled robot.
  const auto d = RandomVariable::normalFromVariance(0.2, 1.5e-3);
  const std::vector<PolynomialFamily> families(3, d.family());       // Hermite x 3
  const PolynomialBasis basis(families, /*degree r=*/2);              // K+1 = 10 terms
  const TensorQuadrature rule(families, /*points per dimension=*/4);  // 64 nodes

  // Project F(xi) = (v, omega) of the robot at wheel speeds u = (20, 10) onto the basis.
  const Eigen::MatrixXd coeffs = project(
      [&](const Eigen::Ref<const Eigen::VectorXd>& xi, Eigen::Ref<Eigen::VectorXd> out) {
        const double tread = d.toPhysical(xi[0]), rR = d.toPhysical(xi[1]), rL = d.toPhysical(xi[2]);
        out[0] = 0.5 * (rR * 20 + rL * 10);
        out[1] = (rR * 20 - rL * 10) / (2 * tread);
      },
      2, basis, rule);
  const Eigen::VectorXd mean = expansionMean(coeffs);                     // x_i0
  const Eigen::MatrixXd cov = expansionCovariance(coeffs, basis.norms());  // sum_j x_ij x_gj gamma_j

  ASSERT_EQ(basis.size(), 10);
  ASSERT_EQ(rule.size(), 64);
  // v is linear in the radii: E[v] = 3, Var[v] = (10^2 + 5^2) * 1.5e-3 exactly.
  EXPECT_NEAR(mean[0], 3.0, 1e-14);
  EXPECT_NEAR(cov(0, 0), 125 * 1.5e-3, 1e-14);
  // Cov(v, omega) = E[(10 dR + 5 dL)(20 r_R - 10 r_L)] E[1/(2d)] = 150 sigma^2 E[1/d] / 2, and
  // E[1/d] = (1/mu)(1 + s^2 + 3 s^4 + 15 s^6 + ...) with s = sigma/mu (Gaussian moments).
  const double s2 = 1.5e-3 / 0.04;
  const double halfCov = 0.5 * 150 * 1.5e-3 * 5.0;
  EXPECT_NEAR(cov(0, 1), halfCov * (1 + s2 + 3 * s2 * s2), halfCov * 2 * 15 * s2 * s2 * s2);
}
