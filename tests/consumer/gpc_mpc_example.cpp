// The gPC MPC example of docs/library.md: everything below this comment is in docs/library.md
// verbatim (run_consumer_test.cmake compares them). The robot with uncertain tread and wheel
// radii, its own two discs, the plant stepped here with parameters off the mean; exits 1 unless
// it ends within 0.1 m of the goal, never inside a disc.
#include <algorithm>
#include <cstdio>
#include <gpcddp/ddp/models/wheeled_robot.hpp>
#include <gpcddp/gpc/gpc_mpc_controller.hpp>
using namespace gpcddp;

int main() {
  const auto robot = std::make_shared<ddp::WheeledRobot>(/*dt=*/0.02);     // x = (x, y, theta)
  const auto wheel = uq::RandomVariable::normalFromVariance(0.2, 1.5e-3);  // d, r_R, r_L [m]
  const auto system = std::make_shared<ddp::GpcSystem>(
      robot, std::vector(3, wheel), std::vector<ddp::UncertainInitialState>{},
      ddp::GpcSettings{/*degree r=*/2, /*Gauss points=*/{3, 3, 3}});
  gpc::GpcProblemSettings s;
  s.stateWeight = Eigen::Vector3d(10, 10, 0).asDiagonal();       // A
  s.terminalWeight = Eigen::Vector3d(100, 100, 0).asDiagonal();  // A_f
  s.controlWeight = 5e-3 * Eigen::Matrix2d::Identity();          // R
  s.target = Eigen::Vector3d(3, 3, 0);                           // x^d
  s.controlLower = Eigen::Vector2d(-100, -100);                  // wheel speeds [rad/s]
  s.controlUpper = Eigen::Vector2d(100, 100);
  s.positions = {0, 1};  // z = (x, y)
  s.obstacles = {{Eigen::Vector2d(1.3, 0.8), 0.3}, {Eigen::Vector2d(1.8, 2.4), 0.3}};
  s.probability = 0.95;  // P[outside each disc]; s(p): chi2inv(p, 2) without a source
  s.margin = 1e-2;       // back-off [m]: radii grown by it, plans accepted within it
  ddp::SolverOptions solver = gpc::recedingHorizonSolverOptions();  // s(p) once per solve
  solver.maxIterations = 15;
  solver.penaltyInit = 100;
  const mpc::RecedingHorizonOptions cycle{.acceptanceTolerance = s.margin};
  const int H = 10;
  const Eigen::MatrixXd standstill = Eigen::MatrixXd::Zero(2, H);  // first guess and fallback
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3), next(3);
  gpc::GpcProblem first(system, s, H);  // the plan before the start, on a problem of its own
  const ddp::SolverResult plan = gpc::planBeforeStart(first, x, standstill, solver, 200);
  gpc::GpcMpcController controller(gpc::GpcProblem(system, s, H), solver, standstill, standstill,
                                   cycle, &plan);
  const Eigen::Vector3d truth(0.19, 0.205, 0.198);  // the plant's d, r_R, r_L
  double clearance = 1e9;                           // the closest approach to a disc's edge [m]
  for (int k = 0; k < 80; ++k) {
    const Eigen::VectorXd& u = controller.control(x);  // measured = true state here
    robot->calc(x, u, truth, next);
    x = next;
    for (const auto& o : s.obstacles)
      clearance = std::min(clearance, (x.head(2) - o.center).norm() - o.radius);
  }
  std::printf("x = (%.3f, %.3f), closest approach %.3f m\n", x[0], x[1], clearance);
  return (x.head(2) - s.target.head(2)).norm() < 0.1 && clearance > 0.0 ? 0 : 1;
}
