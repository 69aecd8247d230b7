// gPC CDDP (the constrained DDP on the gPC-expanded system, full horizon) for both models with
// the paper's uncertainty settings: converges and meets every chance constraint.
#include <gtest/gtest.h>

#include "../support/reference_problems.hpp"
#include "gpcddp/ddp/constrained_ddp_solver.hpp"
#include "gpcddp/ddp/gpc/chance_constraint.hpp"
#include "gpcddp/ddp/gpc/gpc_cost.hpp"
#include "gpcddp/ddp/gpc/gpc_dynamics.hpp"
#include "gpcddp/ddp/models/quadrotor.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"

using namespace gpcddp::ddp;
using gpcddp::uq::RandomVariable;

TEST(GpcCddp, RobotWithPaperUncertaintyMeetsChanceConstraints) {
  const auto system = std::make_shared<GpcSystem>(
      std::make_shared<WheeledRobot>(0.02),
      std::vector<RandomVariable>(3, RandomVariable::normalFromVariance(0.2, 1.5e-3)),
      std::vector<UncertainInitialState>{}, GpcSettings{2, {}});
  ASSERT_EQ(system->terms(), 10);
  const int N = 60;
  auto constraints = std::make_shared<GpcChanceConstraints>(
      system, std::vector<int>{0, 1},
      std::vector<BallObstacle>{{Eigen::Vector2d(1.0, 0.8), 0.3}, {Eigen::Vector2d(2.0, 2.6), 0.2}},
      0.95, std::make_shared<GaussianScaling>());
  OptimalControlProblem p;
  p.dynamics = std::make_shared<GpcDynamics>(system);
  p.cost = makeExpectedCost(*system, Eigen::Vector3d(1, 1, 0).asDiagonal(),
                            Eigen::Vector3d(1000, 1000, 10).asDiagonal(),
                            1e-4 * MatrixXd::Identity(2, 2), Eigen::Vector3d(3, 3, 0));
  p.constraints.push_back(constraints);
  p.controlLower = VectorXd::Constant(2, -100);
  p.controlUpper = VectorXd::Constant(2, 100);
  p.horizon = N;
  SolverOptions options;
  options.maxIterations = 1000;  // the open-loop plan under growing variance needs a few hundred
  ConstrainedDdpSolver solver(p, options);
  const VectorXd X0 = system->initialCoefficients(Eigen::Vector3d::Zero());
  const SolverResult& res = solver.solve(X0, MatrixXd::Zero(2, N));
  EXPECT_EQ(res.status, SolverStatus::Converged) << toString(res.status);
  EXPECT_LE(res.maxViolation, 1e-4);
  // Every knot's G from scratch (independent of the solver's bookkeeping).
  VectorXd g(2);
  double worst = -1e9;
  for (int k = 1; k <= N; ++k) {
    g = constraintValues(*constraints, k, res.states.col(k), VectorXd::Zero(2));
    worst = std::max(worst, g.maxCoeff());
  }
  EXPECT_LE(worst, 1e-4);
  // The mean makes progress toward the goal and the variance is visible in the plan.
  const Eigen::Vector3d mean = system->mean(res.states.col(N));
  EXPECT_LT((mean.head(2) - Eigen::Vector2d(3, 3)).norm(), 1.0);
  EXPECT_GT(system->covariance(res.states.col(N), {0, 1}).trace(), 1e-4);
}

TEST(GpcCddp, QuadrotorWithUniformLiftAndDragMeetsChanceConstraints) {
  const auto system = gpcddp::testing::paperQuadrotorGpcSystem();
  ASSERT_EQ(system->expandedSize(), 72);
  const int N = 25;  // the paper's MPC horizon H: the problem each gPC MPC CDDP cycle solves
  auto constraints = std::make_shared<GpcChanceConstraints>(
      system, std::vector<int>{0, 1, 2},
      std::vector<BallObstacle>{{(VectorXd(3) << 2.6, -2.5, 2.6).finished(), 0.3}}, 0.95,
      std::make_shared<GaussianScaling>());
  VectorXd wRun = VectorXd::Zero(12), wEnd = VectorXd::Constant(12, 100.0);
  wRun.head(3).setConstant(1.0);
  wEnd.head(3).setConstant(1000.0);
  OptimalControlProblem p;
  p.dynamics = std::make_shared<GpcDynamics>(system);
  p.cost = makeExpectedCost(*system, wRun.asDiagonal(), wEnd.asDiagonal(),
                            0.1 * MatrixXd::Identity(4, 4), VectorXd::Zero(12));
  p.constraints.push_back(constraints);
  p.controlLower = VectorXd::Zero(4);
  p.controlUpper = VectorXd::Constant(4, 3.0);
  p.horizon = N;
  ConstrainedDdpSolver solver(p);
  VectorXd x0 = VectorXd::Zero(12);
  x0.head(3) << 3, -3, 3;
  const SolverResult& res = solver.solve(system->initialCoefficients(x0),
                                         MatrixXd::Constant(4, N, Quadrotor::hoverForce()));
  EXPECT_EQ(res.status, SolverStatus::Converged) << toString(res.status);
  EXPECT_LE(res.maxViolation, 1e-4);
  // The lift uncertainty (+-33 %) makes the open-loop spread metres wide, which pushes the mean
  // away from the obstacle (the paper's Fig. 3a); the plan is nevertheless safe and finite.
  EXPECT_TRUE(res.states.allFinite());
  VectorXd g(1);
  for (int k = 1; k <= N; ++k) {
    g = constraintValues(*constraints, k, res.states.col(k), VectorXd::Zero(4));
    EXPECT_LE(g[0], 1e-4) << "k=" << k;
  }
  EXPECT_GE(res.controls.minCoeff(), 0.0);
  EXPECT_LE(res.controls.maxCoeff(), 3.0);
}

TEST(GpcCost, BothExpectedCostFormsMatchTheirDefinitions) {
  const auto system = std::make_shared<GpcSystem>(
      std::make_shared<WheeledRobot>(0.02),
      std::vector<RandomVariable>(3, RandomVariable::normalFromVariance(0.2, 1.5e-3)),
      std::vector<UncertainInitialState>{}, GpcSettings{2, {3, 3, 3}});
  const int K1 = system->terms();
  VectorXd X(system->expandedSize());
  for (int i = 0; i < X.size(); ++i) X[i] = 0.1 * std::sin(1.0 + i);
  // Dynamic sizes throughout: GCC 12 reports a false -Warray-bounds for fixed-size operands
  // mixed into these expressions under AVX.
  VectorXd goal(3);
  goal << 3, 3, 0;
  MatrixXd A = MatrixXd::Zero(3, 3);
  A.diagonal() << 2.0, 3.0, 0.5;
  const MatrixXd R = 1e-2 * MatrixXd::Identity(2, 2);
  const Eigen::Vector2d u(4, -2);
  // E[1/2 (x - xd)^T A (x - xd)] from the mean and covariance: 1/2 (m - xd)^T A (m - xd) + 1/2 tr(A
  // Sigma).
  const VectorXd mean = system->mean(X);
  const MatrixXd cov = system->covariance(X);
  const double expected =
      0.5 * (mean - goal).dot(A * (mean - goal)) + 0.5 * (A * cov).trace() + 0.5 * u.dot(R * u);
  const auto cost = makeExpectedCost(*system, A, A, R, goal);
  EXPECT_NEAR(cost->running(0, X, u), expected, 1e-12);
  // Per-moment weights a_ij: 1/2 sum_ij a_ij (X_ij - Xd_ij)^2 gamma_j.
  MatrixXd a(3, K1);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < K1; ++j) a(i, j) = 1.0 + i + 0.5 * j;
  double moment = 0.5 * u.dot(R * u);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < K1; ++j) {
      const double e = X[system->index(i, j)] - (j == 0 ? goal[i] : 0.0);
      moment += 0.5 * a(i, j) * e * e * system->basis().norms()[j];
    }
  const auto weighted = makeMomentWeightedCost(*system, a, a, R, goal);
  EXPECT_NEAR(weighted->running(0, X, u), moment, 1e-12);
  // With a_ij = A_ii for every j the two forms agree (A diagonal).
  MatrixXd same(3, K1);
  for (int i = 0; i < 3; ++i) same.row(i).setConstant(A(i, i));
  EXPECT_NEAR(makeMomentWeightedCost(*system, same, same, R, goal)->running(0, X, u), expected,
              1e-12);
}
