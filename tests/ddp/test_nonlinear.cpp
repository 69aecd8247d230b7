// Nonlinear problems: the wheeled robot around circular obstacles, the quadrotor to a target,
// bad starts and infeasible problems.
#include <gtest/gtest.h>

#include "../support/reference_problems.hpp"
#include "gpcddp/ddp/ball_obstacle_constraint.hpp"
#include "gpcddp/ddp/constrained_ddp_solver.hpp"
#include "gpcddp/ddp/gpc/chance_constraint.hpp"
#include "gpcddp/ddp/models/quadrotor.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"
#include "gpcddp/ddp/quadratic_tracking_cost.hpp"

using namespace gpcddp::ddp;

namespace {

using Obstacle = gpcddp::testing::CircleObstacle;
using gpcddp::testing::quadrotorProblem;
using gpcddp::testing::quadrotorStart;
using gpcddp::testing::robotProblem;

double minClearance(const MatrixXd& states, const std::vector<Obstacle>& obstacles) {
  double worst = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 1; k < states.cols(); ++k)
    for (const auto& o : obstacles)
      worst = std::min(worst, std::hypot(states(0, k) - o.x, states(1, k) - o.y) - o.r);
  return worst;
}

}  // namespace

TEST(NonlinearDdp, RobotReachesGoalAroundObstacles) {
  const std::vector<Obstacle> obstacles = {{1.5, 1.5, 0.5}, {0.6, 1.6, 0.35}, {2.4, 1.2, 0.3}};
  ConstrainedDdpSolver solver(robotProblem(obstacles, {3, 3, 0}));
  const SolverResult& res = solver.solve(Eigen::Vector3d::Zero(), MatrixXd::Zero(2, 60));
  EXPECT_EQ(res.status, SolverStatus::Converged) << toString(res.status);
  EXPECT_LE(res.maxViolation, 1e-4);
  // g = r^2 - |z - c|^2 <= 1e-4 means the clearance is >= about -1e-4 / (2 r).
  EXPECT_GT(minClearance(res.states, obstacles), -2e-4);
  EXPECT_LT(std::hypot(res.states(0, 60) - 3, res.states(1, 60) - 3), 0.05);
  EXPECT_LE(res.controls.cwiseAbs().maxCoeff(), 100.0);
  // The straight line through (1.5, 1.5) is blocked: the constraint must be doing work.
  EXPECT_GT(res.multipliers.maxCoeff(), 0.0);
  // The cost history is finite and the final cost is below the first one.
  EXPECT_LT(res.costHistory.back(), res.costHistory.front());
}

TEST(NonlinearDdp, RobotFromSaturatedControls) {
  const std::vector<Obstacle> obstacles = {{1.5, 1.5, 0.5}};
  ConstrainedDdpSolver solver(robotProblem(obstacles, {3, 3, 0}));
  const SolverResult& res = solver.solve(Eigen::Vector3d::Zero(), MatrixXd::Constant(2, 60, 100.0));
  EXPECT_EQ(res.status, SolverStatus::Converged) << toString(res.status);
  EXPECT_LE(res.maxViolation, 1e-4);
  EXPECT_LT(std::hypot(res.states(0, 60) - 3, res.states(1, 60) - 3), 0.05);
}

TEST(NonlinearDdp, GoalInsideObstacleStopsAtItsBoundary) {
  const std::vector<Obstacle> obstacles = {{3.0, 3.0, 0.5}};
  ConstrainedDdpSolver solver(robotProblem(obstacles, {3, 3, 0}));
  const SolverResult& res = solver.solve(Eigen::Vector3d::Zero(), MatrixXd::Zero(2, 60));
  EXPECT_EQ(res.status, SolverStatus::Converged) << toString(res.status);
  EXPECT_TRUE(res.states.allFinite());
  EXPECT_LE(res.maxViolation, 1e-4);
  // Closest admissible point: on the circle, toward the start: distance to goal = radius.
  EXPECT_NEAR(std::hypot(res.states(0, 60) - 3, res.states(1, 60) - 3), 0.5, 2e-3);
}

TEST(NonlinearDdp, TrulyInfeasibleProblemReportsInfeasible) {
  // Start at the centre of a 1 m obstacle with wheel speeds limited to 1 rad/s: in 60 steps of
  // 0.02 s the robot moves at most 0.24 m, so every x_k, k >= 1, is inside.
  const std::vector<Obstacle> obstacles = {{0.0, 0.0, 1.0}};
  OptimalControlProblem p = robotProblem(obstacles, {3, 3, 0}, /*uMax=*/1.0);
  SolverOptions options;
  options.maxIterations = 300;
  ConstrainedDdpSolver solver(p, options);
  const SolverResult& res = solver.solve(Eigen::Vector3d::Zero(), MatrixXd::Zero(2, 60));
  EXPECT_EQ(res.status, SolverStatus::Infeasible) << toString(res.status);
  EXPECT_TRUE(res.states.allFinite());
  EXPECT_TRUE(res.controls.allFinite());
  EXPECT_TRUE(std::isfinite(res.cost));
  EXPECT_GT(res.maxViolation, 0.5);
}

TEST(NonlinearDdp, QuadrotorFliesFromHoverToTargetAroundAnObstacle) {
  ConstrainedDdpSolver solver(quadrotorProblem());
  const SolverResult& res =
      solver.solve(quadrotorStart(), MatrixXd::Constant(4, 100, Quadrotor::hoverForce()));
  EXPECT_EQ(res.status, SolverStatus::Converged) << toString(res.status);
  EXPECT_LE(res.maxViolation, 1e-4);
  EXPECT_LT(res.states.col(100).head(3).norm(), 0.1);
  EXPECT_LT(res.states.col(100).tail(6).norm(), 0.2);
  EXPECT_GE(res.controls.minCoeff(), 0.0);
  EXPECT_LE(res.controls.maxCoeff(), 3.0);
}

TEST(NonlinearDdp, QuadrotorFromZeroControlsEndsWithAClearStatus) {
  // All-zero rotor forces: a 2 s free fall, far from anything useful. The solver may stop in a
  // poor local solution, but it must say how it ended, keep every number finite and the bounds
  // met, and improve on the start.
  ConstrainedDdpSolver solver(quadrotorProblem());
  const SolverResult& res = solver.solve(quadrotorStart(), MatrixXd::Zero(4, 100));
  EXPECT_TRUE(res.status == SolverStatus::Converged || res.status == SolverStatus::MaxIterations ||
              res.status == SolverStatus::Stalled || res.status == SolverStatus::Infeasible)
      << toString(res.status);
  EXPECT_TRUE(res.states.allFinite());
  EXPECT_TRUE(res.controls.allFinite());
  EXPECT_GE(res.controls.minCoeff(), 0.0);
  EXPECT_LE(res.controls.maxCoeff(), 3.0);
  EXPECT_LT(res.costHistory.back(), 0.1 * res.costHistory.front());
  if (res.status == SolverStatus::Converged) {
    EXPECT_LE(res.maxViolation, 1e-4);
  }
}

namespace {
// Returns NaN once the first state coordinate exceeds a threshold (a model blowing up).
class BlowUpDynamics final : public DynamicsModel {
 public:
  explicit BlowUpDynamics(double threshold) : threshold_(threshold) {}
  int stateSize() const override { return 1; }
  int controlSize() const override { return 1; }
  void calc(DynamicsData& d, const ConstVectorRef& x, const ConstVectorRef& u) const override {
    d.xNext[0] = x[0] > threshold_ ? std::numeric_limits<double>::quiet_NaN() : x[0] + u[0];
  }
  void calcDiff(DynamicsData& d, const ConstVectorRef& x, const ConstVectorRef& u) const override {
    calc(d, x, u);
    d.fx(0, 0) = 1.0;
    d.fu(0, 0) = 1.0;
  }

 private:
  double threshold_;
};
}  // namespace

TEST(NonlinearDdp, NonFiniteModelOutputIsAStatusNotANumber) {
  OptimalControlProblem p;
  p.dynamics = std::make_shared<BlowUpDynamics>(0.5);
  p.cost =
      std::make_shared<QuadraticTrackingCost>(MatrixXd::Identity(1, 1), MatrixXd::Identity(1, 1),
                                              MatrixXd::Identity(1, 1), VectorXd::Constant(1, 5.0));
  p.controlLower = VectorXd::Constant(1, -10);
  p.controlUpper = VectorXd::Constant(1, 10);
  p.horizon = 10;
  ConstrainedDdpSolver solver(p);
  // Start already blowing up: nothing can be evaluated.
  const SolverResult& bad = solver.solve(VectorXd::Constant(1, 1.0), MatrixXd::Zero(1, 10));
  EXPECT_EQ(bad.status, SolverStatus::NumericalFailure);
  // From a finite start, trial steps that blow up are rejected; the result stays finite.
  const SolverResult& res = solver.solve(VectorXd::Zero(1), MatrixXd::Zero(1, 10));
  EXPECT_NE(res.status, SolverStatus::NumericalFailure);
  EXPECT_TRUE(res.states.allFinite());
  EXPECT_TRUE(res.controls.allFinite());
  EXPECT_TRUE(std::isfinite(res.cost));
  EXPECT_LE(res.states.maxCoeff(), 0.5 + 10.0);
}

TEST(NonlinearDdp, WarmStartFromTheSolutionConvergesImmediately) {
  const std::vector<Obstacle> obstacles = {{1.5, 1.5, 0.5}, {0.6, 1.6, 0.35}};
  ConstrainedDdpSolver solver(robotProblem(obstacles, {3, 3, 0}));
  std::vector<IterationInfo> log;
  solver.setCallback([&](const IterationInfo& info) { log.push_back(info); });
  const SolverResult first = solver.solve(Eigen::Vector3d::Zero(), MatrixXd::Zero(2, 60));
  ASSERT_EQ(first.status, SolverStatus::Converged);
  ASSERT_FALSE(log.empty());
  for (std::size_t i = 1; i < log.size(); ++i)
    EXPECT_EQ(log[i].iteration, log[i - 1].iteration + 1);
  EXPECT_EQ(log.back().iteration, first.iterations);
  solver.warmStartMultipliers(first.multipliers, first.penalties);
  const SolverResult& again = solver.solve(Eigen::Vector3d::Zero(), first.controls);
  EXPECT_EQ(again.status, SolverStatus::Converged);
  EXPECT_LE(again.iterations, 3);
  EXPECT_NEAR(again.cost, first.cost, 1e-4 * first.cost);
}

TEST(NonlinearDdp, ProblemValidationNamesTheField) {
  OptimalControlProblem p = robotProblem({}, {3, 3, 0});
  p.horizon = 0;
  try {
    ConstrainedDdpSolver solver(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("horizon"), std::string::npos);
  }
  p = robotProblem({}, {3, 3, 0});
  p.controlLower[1] = 200;
  EXPECT_THROW(ConstrainedDdpSolver{p}, std::invalid_argument);
}

// Every component's sizes against the problem's (state n, control m, horizon N): a mismatch is
// refused when the solver is built, naming the component, instead of indexing past its data.
TEST(NonlinearDdp, ProblemChecksTheSizesOfEveryComponent) {
  auto message = [](const OptimalControlProblem& p) {
    try {
      ConstrainedDdpSolver solver(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  OptimalControlProblem p = robotProblem({}, {3, 3, 0});
  p.constraints.push_back(
      std::make_shared<BallObstacleConstraint>(std::vector<int>{0, 5}, Eigen::Vector2d(1, 1), 0.2));
  EXPECT_EQ(message(p),
            "problem: constraints[0]: BallObstacleConstraint: position index 5 is out of range for "
            "a state of size 3");
  p = robotProblem({}, {3, 3, 0});
  p.cost = std::make_shared<QuadraticTrackingCost>(
      Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Identity(3, 3),
      Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Zero(3, 1));
  EXPECT_EQ(message(p),
            "QuadraticTrackingCost: R (control weight) has size 3, the problem needs 2");
  p = robotProblem({}, {3, 3, 0});
  p.cost = std::make_shared<QuadraticTrackingCost>(
      Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Identity(3, 3),
      Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(3, 31));
  EXPECT_EQ(message(p),
            "QuadraticTrackingCost: the desired trajectory has 31 columns: 1, or at least N + 1 = "
            "61");
  // gPC chance constraints: on another system's expanded state, or with s(p) for another horizon
  // (the constraint has no horizon of its own: its s(p) follows the trajectories it is given).
  const auto robot = gpcddp::testing::paperRobotGpcSystem();
  OptimalControlProblem g = gpcddp::testing::robotGpcCycleProblem(robot);
  EXPECT_EQ(message(g), "accepted");
  auto chance = std::static_pointer_cast<GpcChanceConstraints>(g.constraints[0]);
  chance->setScaling(Eigen::VectorXd::Constant(31, 6.0));
  EXPECT_EQ(message(g),
            "problem: constraints[0]: GpcChanceConstraints: s(p) holds 31 knots, the problem's "
            "horizon N = 10 has 11");
  chance->setScaling(Eigen::VectorXd::Constant(11, 6.0));
  EXPECT_EQ(message(g), "accepted");
  g.constraints.push_back(std::make_shared<GpcChanceConstraints>(
      gpcddp::testing::paperQuadrotorGpcSystem(), std::vector<int>{0, 1, 2},
      std::vector<BallObstacle>{{Eigen::Vector3d(1, 1, 1), 0.3}}, 0.95,
      std::make_shared<GaussianScaling>()));
  EXPECT_EQ(
      message(g),
      "problem: constraints[1]: GpcChanceConstraints: built for an expanded state of size 72, "
      "the problem's state has size 30");
}
