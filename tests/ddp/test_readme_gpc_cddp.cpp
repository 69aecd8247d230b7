// The README's gPC CDDP example, verbatim, with its result checked: converged by the first-order
// tests, the chance constraint met at every knot (recomputed here), the mean near the goal.
#include <gtest/gtest.h>

#include <cmath>

#include <gpcddp/ddp/constrained_ddp_solver.hpp>
#include <gpcddp/ddp/gpc/chance_constraint.hpp>
#include <gpcddp/ddp/gpc/gpc_cost.hpp>
#include <gpcddp/ddp/gpc/gpc_dynamics.hpp>
#include <gpcddp/ddp/models/wheeled_robot.hpp>

TEST(ReadmeExample, GpcCddpOfTheRobot) {
  using namespace gpcddp::ddp;
  // --- the README's lines ---
  const auto wheel = gpcddp::uq::RandomVariable::normalFromVariance(0.2, 1.5e-3);  // d, r_R, r_L
  auto system = std::make_shared<GpcSystem>(
      std::make_shared<WheeledRobot>(/*dt=*/0.02), std::vector(3, wheel),
      std::vector<UncertainInitialState>{}, GpcSettings{2, {3, 3, 3}});
  OptimalControlProblem p;
  p.dynamics = std::make_shared<GpcDynamics>(system);  // F, its Jacobians and Hessian products
  p.cost = makeExpectedCost(*system, Eigen::Vector3d(10, 10, 0).asDiagonal(),  // E[l]: A, A_f, R
                            Eigen::Vector3d(100, 100, 0).asDiagonal(),
                            5e-3 * Eigen::Matrix2d::Identity(), Eigen::Vector3d(3, 3, 0));
  p.constraints.push_back(std::make_shared<GpcChanceConstraints>(
      system, std::vector<int>{0, 1}, std::vector<BallObstacle>{{Eigen::Vector2d(1.0, 0.8), 0.3}},
      /*p=*/0.95,
      std::make_shared<GaussianScaling>()));            // P[outside the disc] >= 0.95
  p.controlLower = Eigen::VectorXd::Constant(2, -100);  // |u| <= 100 rad/s
  p.controlUpper = Eigen::VectorXd::Constant(2, 100);
  p.horizon = 60;
  ConstrainedDdpSolver solver(p);
  const SolverResult& plan = solver.solve(system->initialCoefficients(Eigen::Vector3d::Zero()),
                                          Eigen::MatrixXd::Zero(2, 60));
  // plan.status, plan.controls (2 x 60), plan.states (30 x 61), system->mean(plan.states.col(k))
  // --- end ---
  EXPECT_EQ(plan.status, SolverStatus::Converged) << toString(plan.status);
  EXPECT_LE(plan.relativeStationarity, SolverOptions{}.stationarityTolerance);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
  for (int k = 1; k <= 60; ++k) {
    const Eigen::VectorXd g = constraintValues(*p.constraints[0], k, plan.states.col(k), u);
    EXPECT_LE(g[0], SolverOptions{}.constraintTolerance) << "knot " << k;
  }
  // The open-loop plan trades the expected cost's variance term against arriving: it ends short
  // of the goal (the paper's observation), but well on its way.
  const Eigen::VectorXd mean = system->mean(plan.states.col(60));
  EXPECT_LT(std::hypot(mean[0] - 3, mean[1] - 3), 1.0);
}
