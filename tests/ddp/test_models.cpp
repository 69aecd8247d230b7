// Robot and quadrotor models: analytic Jacobians against central differences, closed-form steps.
#include <gtest/gtest.h>

#include <random>

#include "../support/default_combined_call_model.hpp"
#include "gpcddp/ddp/models/quadrotor.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"
#include "gpcddp/ddp/numdiff_model.hpp"

using namespace gpcddp::ddp;

namespace {

// The library's checker (ddp/numdiff_model.hpp): analytic Jacobians against central differences.
void expectJacobiansMatchFiniteDifferences(const ParametricModel& model, const VectorXd& x,
                                           const VectorXd& u, const VectorXd& zeta, double tol) {
  const DerivativeCheck c = checkDerivatives(model, x, u, zeta, VectorXd::Zero(model.stateSize()));
  EXPECT_LT(c.fx, tol);
  EXPECT_LT(c.fu, tol);
  EXPECT_LT(c.fzeta, tol);
  EXPECT_LT(c.combined, 1e-14);
}

// calcWithDiff() must give what calc() and calcDiff() give separately, to rounding (the
// gPC dynamics use it in calcDiff and calc() in calc); the base class's default (step +
// calcDiff) is checked through a model that does not override it.
void expectCombinedCallMatchesSeparateCalls(const ParametricModel& model, const VectorXd& x,
                                            const VectorXd& u, const VectorXd& zeta) {
  const int n = model.stateSize(), m = model.controlSize(), p = model.parameterSize();
  VectorXd next(n), nextCombined(n);
  MatrixXd fx(n, n), fu(n, m), fz(n, p), fxC(n, n), fuC(n, m);
  model.calc(x, u, zeta, next);
  model.calcDiff(x, u, zeta, fx, fu, fz);
  model.calcWithDiff(x, u, zeta, nextCombined, fxC, fuC);
  // A few ulps: the compiler may contract the inlined copies into fused multiply-adds differently.
  auto close = [](const MatrixXd& a, const MatrixXd& b) {
    return (a - b).cwiseAbs().maxCoeff() <= 1e-14 * (1.0 + b.cwiseAbs().maxCoeff());
  };
  EXPECT_TRUE(close(nextCombined, next));
  EXPECT_TRUE(close(fxC, fx));
  EXPECT_TRUE(close(fuC, fu));
  // df/dzeta is optional: without it (an empty fzeta) the other Jacobians are the same, exactly.
  MatrixXd fxN = MatrixXd::Constant(n, n, 7.0), fuN = MatrixXd::Constant(n, m, 7.0), none(0, 0);
  model.calcDiff(x, u, zeta, fxN, fuN, none);
  EXPECT_EQ(fxN, fx);
  EXPECT_EQ(fuN, fu);
}

// The Hessian product sum_i w_i d2f_i against central differences of the Jacobians' products
// (fx^T w, fu^T w) with respect to (x, u), by the library's checker.
void expectHessianProductMatchesFiniteDifferences(const ParametricModel& model, const VectorXd& x,
                                                  const VectorXd& u, const VectorXd& zeta,
                                                  const VectorXd& w, double tol) {
  ASSERT_TRUE(model.hasHessianProduct());
  const DerivativeCheck c = checkDerivatives(model, x, u, zeta, w);
  EXPECT_LT(c.hxx, tol);
  EXPECT_LT(c.hux, tol);
  EXPECT_LT(c.huu, tol);
  const int n = model.stateSize(), m = model.controlSize();
  MatrixXd hxx(n, n), hux(m, n), huu(m, m);
  model.calcHessianProduct(x, u, zeta, w, hxx, hux, huu);
  EXPECT_EQ(hxx, hxx.transpose());
}

}  // namespace

TEST(WheeledRobot, StepMatchesPaperEquations) {
  const WheeledRobot robot(0.02);
  const Eigen::Vector3d x(0.5, -0.2, 0.3), zeta(0.21, 0.19, 0.2);
  const Eigen::Vector2d u(30, 20);
  Eigen::VectorXd next(3);
  robot.calc(x, u, zeta, next);
  const double v = (0.19 * 30 + 0.2 * 20) / 2, w = (0.19 * 30 - 0.2 * 20) / (2 * 0.21);
  EXPECT_NEAR(next[0], 0.5 + v * std::cos(0.3) * 0.02, 1e-15);
  EXPECT_NEAR(next[1], -0.2 + v * std::sin(0.3) * 0.02, 1e-15);
  EXPECT_NEAR(next[2], 0.3 + w * 0.02, 1e-15);
}

TEST(WheeledRobot, JacobiansMatchFiniteDifferences) {
  const WheeledRobot robot(0.02);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d x(U(rng), U(rng), 3 * U(rng));
    const Eigen::Vector2d u(100 * U(rng), 100 * U(rng));
    const Eigen::Vector3d zeta(0.2 + 0.05 * U(rng), 0.2 + 0.05 * U(rng), 0.2 + 0.05 * U(rng));
    expectJacobiansMatchFiniteDifferences(robot, x, u, zeta, 1e-7);
  }
}

TEST(WheeledRobot, HessianProductMatchesFiniteDifferences) {
  const WheeledRobot robot(0.02);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d x(U(rng), U(rng), 3 * U(rng)), w(U(rng), U(rng), U(rng));
    const Eigen::Vector2d u(100 * U(rng), 100 * U(rng));
    const Eigen::Vector3d zeta(0.2 + 0.05 * U(rng), 0.2 + 0.05 * U(rng), 0.2 + 0.05 * U(rng));
    expectHessianProductMatchesFiniteDifferences(robot, x, u, zeta, w, 1e-7);
  }
}

TEST(Quadrotor, HoverIsAnEquilibriumAtNominalParameters) {
  const Quadrotor quad(0.02);
  VectorXd x = VectorXd::Zero(12);
  x.head(3) << 3, -3, 3;
  const VectorXd u = VectorXd::Constant(4, Quadrotor::hoverForce());
  const Eigen::Vector2d zeta(Quadrotor::kMeanDrag, Quadrotor::kMeanLift);
  VectorXd next(12);
  quad.calc(x, u, zeta, next);
  EXPECT_LT((next - x).cwiseAbs().maxCoeff(), 1e-15);
  // 10 % more lift: vertical acceleration 0.1 g, nothing else moves.
  quad.calc(x, u, Eigen::Vector2d(Quadrotor::kMeanDrag, 1.1 * Quadrotor::kMeanLift), next);
  EXPECT_NEAR(next[8], 0.1 * 9.81 * 0.02, 1e-14);
  // Differential rotor 3 vs 1: pitch acceleration l dF / Iyy; yaw from drag k_d/k_l (u1 + u3 - u2 -
  // u4).
  VectorXd uPitch = u;
  uPitch[2] += 0.1;
  uPitch[0] -= 0.1;
  quad.calc(x, uPitch, zeta, next);
  EXPECT_NEAR(next[10], 0.225 * 0.2 / 4.856e-3 * 0.02, 1e-13);
  EXPECT_NEAR(next[11], 0.0, 1e-15);
  VectorXd uYaw = u;
  uYaw[0] += 0.1;
  uYaw[1] -= 0.1;
  uYaw[2] += 0.1;
  uYaw[3] -= 0.1;
  quad.calc(x, uYaw, zeta, next);
  EXPECT_NEAR(next[11], (1.140e-7 / 2.980e-6) * 0.4 / 8.801e-3 * 0.02, 1e-13);
}

TEST(Quadrotor, JacobiansMatchFiniteDifferences) {
  const Quadrotor quad(0.02);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    VectorXd x(12), u(4);
    for (int i = 0; i < 12; ++i) x[i] = U(rng);
    x.segment(3, 3) *= 0.6;  // angles away from the theta = pi/2 singularity
    for (int i = 0; i < 4; ++i) u[i] = 1.5 + 1.5 * U(rng);
    const Eigen::Vector2d zeta(Quadrotor::kMeanDrag * (1 + 0.3 * U(rng)),
                               Quadrotor::kMeanLift * (1 + 0.3 * U(rng)));
    expectJacobiansMatchFiniteDifferences(quad, x, u, zeta, 1e-7);
  }
}

TEST(Quadrotor, HessianProductMatchesFiniteDifferences) {
  const Quadrotor quad(0.02);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    VectorXd x(12), u(4), w(12);
    for (int i = 0; i < 12; ++i) x[i] = U(rng);
    for (int i = 0; i < 12; ++i) w[i] = U(rng);
    x.segment(3, 3) *= 1.2;  // tilted, still away from the theta = pi/2 singularity
    for (int i = 0; i < 4; ++i) u[i] = 1.5 + 1.5 * U(rng);
    const Eigen::Vector2d zeta(Quadrotor::kMeanDrag * (1 + 0.3 * U(rng)),
                               Quadrotor::kMeanLift * (1 + 0.3 * U(rng)));
    expectHessianProductMatchesFiniteDifferences(quad, x, u, zeta, w, 1e-7);
  }
}

TEST(Models, RejectBadTimeStep) {
  EXPECT_THROW(WheeledRobot(0.0), std::invalid_argument);
  EXPECT_THROW(Quadrotor(-0.1), std::invalid_argument);
}

TEST(ParametricModels, CombinedStepAndJacobiansEqualTheSeparateCalls) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  const WheeledRobot robot(0.02);
  const Quadrotor quad(0.02);
  for (int trial = 0; trial < 50; ++trial) {
    VectorXd x(3), u(2), zeta(3);
    for (int i = 0; i < 3; ++i) x[i] = 2 * U(rng);
    u << 40 * U(rng), 40 * U(rng);
    zeta << 0.2 + 0.02 * U(rng), 0.2 + 0.02 * U(rng), 0.2 + 0.02 * U(rng);
    expectCombinedCallMatchesSeparateCalls(robot, x, u, zeta);
    VectorXd xq(12), uq(4), zq(2);
    for (int i = 0; i < 12; ++i) xq[i] = 0.5 * U(rng);
    for (int i = 0; i < 4; ++i) uq[i] = 1.5 + U(rng);
    zq << Quadrotor::kMeanDrag * (1 + 0.1 * U(rng)), Quadrotor::kMeanLift * (1 + 0.1 * U(rng));
    expectCombinedCallMatchesSeparateCalls(quad, xq, uq, zq);
    // The default, on both (its df/dzeta scratch resized between them).
    expectCombinedCallMatchesSeparateCalls(
        gpcddp::testing::DefaultCombinedCallModel(std::make_shared<WheeledRobot>(robot)), x, u,
        zeta);
    expectCombinedCallMatchesSeparateCalls(
        gpcddp::testing::DefaultCombinedCallModel(std::make_shared<Quadrotor>(quad)), xq, uq, zq);
  }
}
