// The deterministic constraints of the MPC CDDP baseline: values against the closed form, and
// gradients and Hessians against central finite differences of evaluate().
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "gpcddp/ddp/ball_obstacle_constraint.hpp"
#include "gpcddp/ddp/state_bound_constraint.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using gpcddp::ddp::BallObstacleConstraint;
using gpcddp::ddp::Constraint;
using gpcddp::ddp::ConstraintData;
using gpcddp::ddp::constraintValues;
using gpcddp::ddp::evaluateConstraint;
using gpcddp::ddp::StateBound;
using gpcddp::ddp::StateBoundConstraint;

// Central differences of g (gradient) and of the analytic gradient (Hessian).
void expectDerivativesMatchFiniteDifferences(const Constraint& c, const VectorXd& x) {
  const int n = static_cast<int>(x.size()), rows = c.count();
  const VectorXd u = VectorXd::Zero(1);
  const auto dData = evaluateConstraint(c, 1, x, u);
  const ConstraintData& d = *dData;
  const double h = 1e-6;
  VectorXd gp(rows), gm(rows);
  for (int j = 0; j < n; ++j) {
    VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    gp = constraintValues(c, 1, xp, u);
    gm = constraintValues(c, 1, xm, u);
    const auto dp = evaluateConstraint(c, 1, xp, u), dm = evaluateConstraint(c, 1, xm, u);
    for (int r = 0; r < rows; ++r) {
      EXPECT_NEAR(d.gx(r, j), (gp[r] - gm[r]) / (2 * h), 1e-7) << "row " << r << " x" << j;
      for (int i = 0; i < n; ++i)
        EXPECT_NEAR(d.gxx[r](i, j), (dp->gx(r, i) - dm->gx(r, i)) / (2 * h), 1e-6)
            << "row " << r << " (" << i << "," << j << ")";
    }
  }
  for (int r = 0; r < rows; ++r) {
    EXPECT_TRUE(d.gxx[r].isApprox(d.gxx[r].transpose(), 1e-14)) << "Hessian symmetric";
    EXPECT_EQ(d.gu.row(r).norm(), 0.0);
  }
}

TEST(BallObstacleConstraint, ValueIsRadiusMinusDistance) {
  const BallObstacleConstraint disc({0, 1}, (VectorXd(2) << 1.0, 2.0).finished(), 0.5);
  VectorXd x(3), g(1);
  x << 4.0, 6.0, 9.0;  // 3-4-5 triangle from the centre; x[2] is not a position
  g = constraintValues(disc, 1, x, VectorXd::Zero(1));
  EXPECT_NEAR(g[0], 0.5 - 5.0, 1e-12);
  x << 1.0, 2.3, 0.0;  // inside by 0.2 m: the violation is the penetration depth
  g = constraintValues(disc, 1, x, VectorXd::Zero(1));
  EXPECT_NEAR(g[0], 0.2, 1e-9);
}

TEST(BallObstacleConstraint, DerivativesMatchFiniteDifferencesIn2DAnd3D) {
  const BallObstacleConstraint disc({0, 2}, (VectorXd(2) << 0.3, -0.4).finished(), 0.5);
  expectDerivativesMatchFiniteDifferences(disc, (VectorXd(3) << 1.1, 7.0, 0.2).finished());
  const BallObstacleConstraint sphere({1, 2, 3}, (VectorXd(3) << 0.0, 1.0, 2.0).finished(), 0.4);
  expectDerivativesMatchFiniteDifferences(sphere, (VectorXd(4) << 5.0, 0.3, 1.2, 2.9).finished());
}

TEST(BallObstacleConstraint, FiniteAtTheCentre) {
  const BallObstacleConstraint disc({0, 1}, VectorXd::Zero(2), 0.5);
  const auto dData = evaluateConstraint(disc, 1, VectorXd::Zero(2), VectorXd::Zero(1));
  const ConstraintData& d = *dData;
  EXPECT_TRUE(d.gx.allFinite());
  EXPECT_TRUE(d.gxx[0].allFinite());
  VectorXd g(1);
  g = constraintValues(disc, 1, VectorXd::Zero(2), VectorXd::Zero(1));
  EXPECT_NEAR(g[0], 0.5, 1e-5);
}

TEST(StateBoundConstraint, ValuesAndDerivatives) {
  const StateBoundConstraint bounds({StateBound{1, -0.5, 0.7}, StateBound{3, -1.0, 1.0}});
  VectorXd x(4), g(4);
  x << 9.0, 0.9, 9.0, -1.2;
  g = constraintValues(bounds, 1, x, VectorXd::Zero(1));
  EXPECT_NEAR(g[0], 0.9 - 0.7, 1e-15);
  EXPECT_NEAR(g[1], -0.5 - 0.9, 1e-15);
  EXPECT_NEAR(g[2], -1.2 - 1.0, 1e-15);
  EXPECT_NEAR(g[3], -1.0 + 1.2, 1e-15);
  expectDerivativesMatchFiniteDifferences(bounds, x);
}

TEST(StateBoundConstraint, RejectsEmptyOrInvertedBounds) {
  EXPECT_THROW(StateBoundConstraint({}), std::invalid_argument);
  EXPECT_THROW(StateBoundConstraint({StateBound{0, 1.0, 1.0}}), std::invalid_argument);
  EXPECT_THROW(StateBoundConstraint({StateBound{-1, 0.0, 1.0}}), std::invalid_argument);
}

// Narrowed by a margin on both sides; a bound not wider than twice the margin is refused.
TEST(StateBoundConstraint, TightenedBoundsNarrowByTheMargin) {
  const auto t =
      gpcddp::ddp::tightenedStateBounds({StateBound{1, -0.5, 0.7}, StateBound{3, -1.0, 1.0}}, 0.25);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].state, 1);
  EXPECT_DOUBLE_EQ(t[0].lower, -0.25);
  EXPECT_DOUBLE_EQ(t[0].upper, 0.45);
  EXPECT_DOUBLE_EQ(t[1].lower, -0.75);
  EXPECT_DOUBLE_EQ(t[1].upper, 0.75);
  EXPECT_THROW(gpcddp::ddp::tightenedStateBounds({StateBound{0, 0.0, 0.5}}, 0.25),
               std::invalid_argument);
}

}  // namespace
