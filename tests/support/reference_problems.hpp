#pragma once
// The deterministic reference problems shared by the DDP tests and benchmarks: the wheeled robot
// (mean parameters 0.2 m) to (3, 3) around circular obstacles, and the quadrotor from (3, -3, 3)
// to the origin past one sphere.
#include <memory>
#include <vector>

#include "gpcddp/ddp/ball_obstacle_constraint.hpp"
#include "gpcddp/ddp/gpc/chance_constraint.hpp"
#include "gpcddp/ddp/gpc/gpc_cost.hpp"
#include "gpcddp/ddp/gpc/gpc_dynamics.hpp"
#include "gpcddp/ddp/gpc/gpc_system.hpp"
#include "gpcddp/ddp/models/quadrotor.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"
#include "gpcddp/ddp/problem.hpp"
#include "gpcddp/ddp/quadratic_tracking_cost.hpp"

namespace gpcddp::testing {

struct CircleObstacle {
  double x, y, r;
};

/// Running weights (1, 1, 0), terminal (1000, 1000, 10), R = 1e-4 I, |u| <= uMax, dt = 0.02.
inline ddp::OptimalControlProblem robotProblem(const std::vector<CircleObstacle>& obstacles,
                                               const Eigen::Vector3d& goal, double uMax = 100.0,
                                               int horizon = 60) {
  using Eigen::MatrixXd;
  ddp::OptimalControlProblem p;
  p.dynamics = std::make_shared<ddp::FixedParameterDynamics>(
      std::make_shared<ddp::WheeledRobot>(0.02), Eigen::Vector3d(0.2, 0.2, 0.2));
  const MatrixXd a = Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal();
  const MatrixXd af = Eigen::Vector3d(1000.0, 1000.0, 10.0).asDiagonal();
  p.cost =
      std::make_shared<ddp::QuadraticTrackingCost>(a, af, 1e-4 * MatrixXd::Identity(2, 2), goal);
  for (const auto& o : obstacles)
    p.constraints.push_back(std::make_shared<ddp::BallObstacleConstraint>(
        std::vector<int>{0, 1}, Eigen::Vector2d(o.x, o.y), o.r));
  p.controlLower = Eigen::VectorXd::Constant(2, -uMax);
  p.controlUpper = Eigen::VectorXd::Constant(2, uMax);
  p.horizon = horizon;
  return p;
}

/// Mean drag and lift, N = 100, 0 <= u <= 3 N, one sphere of radius 0.5 at (1.5, -1.5, 1.5).
inline ddp::OptimalControlProblem quadrotorProblem() {
  using Eigen::MatrixXd;
  using Eigen::VectorXd;
  ddp::OptimalControlProblem p;
  p.dynamics = std::make_shared<ddp::FixedParameterDynamics>(
      std::make_shared<ddp::Quadrotor>(0.02),
      Eigen::Vector2d(ddp::Quadrotor::kMeanDrag, ddp::Quadrotor::kMeanLift));
  VectorXd wRun = VectorXd::Zero(12), wEnd = VectorXd::Zero(12);
  wRun.head(3).setConstant(1.0);
  wEnd.head(3).setConstant(1000.0);
  wEnd.segment(3, 9).setConstant(100.0);
  p.cost = std::make_shared<ddp::QuadraticTrackingCost>(
      MatrixXd(wRun.asDiagonal()), MatrixXd(wEnd.asDiagonal()), 0.1 * MatrixXd::Identity(4, 4),
      VectorXd::Zero(12));
  p.constraints.push_back(std::make_shared<ddp::BallObstacleConstraint>(
      std::vector<int>{0, 1, 2}, Eigen::Vector3d(1.5, -1.5, 1.5), 0.5));
  p.controlLower = VectorXd::Zero(4);
  p.controlUpper = VectorXd::Constant(4, 3.0);
  p.horizon = 100;
  return p;
}

inline Eigen::VectorXd quadrotorStart() {
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(12);
  x0.head(3) << 3, -3, 3;
  return x0;
}

/// The quadrotor's gPC system with the paper's uncertainty: k_d, k_l uniform within mean ± mean/3,
/// r = 2 (n(K+1) = 72), 3 Gauss points per germ.
inline std::shared_ptr<ddp::GpcSystem> paperQuadrotorGpcSystem() {
  const double kd = ddp::Quadrotor::kMeanDrag, kl = ddp::Quadrotor::kMeanLift;
  return std::make_shared<ddp::GpcSystem>(
      std::make_shared<ddp::Quadrotor>(0.02),
      std::vector<uq::RandomVariable>{uq::RandomVariable::uniformAround(kd, kd / 3),
                                      uq::RandomVariable::uniformAround(kl, kl / 3)},
      std::vector<ddp::UncertainInitialState>{}, ddp::GpcSettings{2, {3, 3}});
}

/// One receding-horizon cycle of the robot's gPC problem: paper uncertainty (d, r_R, r_L normal,
/// variance 1.5e-3), r = 2 with 3 Gauss points per germ, H = 10, the demo's weights, and one
/// obstacle of radius 0.15 at (1.3, 1.0) whose chance constraint (p = 0.95) is active at the
/// solution from robotCycleStart() with robotCycleControls(). dynamics: GpcDynamics if null.
inline ddp::OptimalControlProblem robotGpcCycleProblem(
    const std::shared_ptr<const ddp::GpcSystem>& system,
    std::shared_ptr<const ddp::DynamicsModel> dynamics = nullptr) {
  using Eigen::MatrixXd;
  using Eigen::VectorXd;
  const int H = 10;
  ddp::OptimalControlProblem p;
  p.dynamics = dynamics ? std::move(dynamics) : std::make_shared<ddp::GpcDynamics>(system);
  p.cost = ddp::makeExpectedCost(*system, Eigen::Vector3d(10, 10, 0).asDiagonal(),
                                 Eigen::Vector3d(100, 100, 0).asDiagonal(),
                                 5e-3 * MatrixXd::Identity(2, 2), Eigen::Vector3d(3, 3, 0));
  p.constraints.push_back(std::make_shared<ddp::GpcChanceConstraints>(
      system, std::vector<int>{0, 1},
      std::vector<ddp::BallObstacle>{{Eigen::Vector2d(1.3, 1.0), 0.15}}, 0.95,
      std::make_shared<ddp::GaussianScaling>()));
  p.controlLower = VectorXd::Constant(2, -100);
  p.controlUpper = VectorXd::Constant(2, 100);
  p.horizon = H;
  return p;
}

/// The robot's gPC system with the paper's uncertainty: d, r_R, r_L ~ Normal(0.2, 1.5e-3); by
/// default as in the demo, r = 2 (n(K+1) = 30) with 3 Gauss points per germ.
inline std::shared_ptr<ddp::GpcSystem> paperRobotGpcSystem(int degree = 2, int points = 3) {
  return std::make_shared<ddp::GpcSystem>(
      std::make_shared<ddp::WheeledRobot>(0.02),
      std::vector<uq::RandomVariable>(3, uq::RandomVariable::normalFromVariance(0.2, 1.5e-3)),
      std::vector<ddp::UncertainInitialState>{},
      ddp::GpcSettings{degree, std::vector<int>(3, points)});
}
/// Mid-course start of robotGpcCycleProblem: (0.5, 0.4) heading 0.8 rad, deterministic.
inline Eigen::VectorXd robotCycleStart(const ddp::GpcSystem& system) {
  return system.initialCoefficients(Eigen::Vector3d(0.5, 0.4, 0.8));
}
inline Eigen::MatrixXd robotCycleControls() {
  return Eigen::MatrixXd::Constant(2, 10, 20.0);
}

}  // namespace gpcddp::testing
