// gpc_quadrature_study: how many Gauss points per germ dimension the robot's gPC propagation
// needs. Propagates the paper's robot (d, r_R, r_L ~ N(0.2, 1.5e-3), degree r) for 60 knots
// under a fixed control sequence (about 2 m/s, slowly varying turn rate, the one of the
// propagation test) with 2..12 points per dimension, and prints the position standard deviation
// at knots 20 and 60 relative to the 12-point rule.
//
//   gpc_quadrature_study [--degree R] [--speed V]

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>

#include "gpcddp/apps/usage_error.hpp"
#include "gpcddp/ddp/gpc/gpc_dynamics.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"

namespace {

using namespace gpcddp::ddp;
using gpcddp::uq::RandomVariable;

struct Spread {
  double knot20 = 0, knot60 = 0;
};

Spread positionStd(int degree, int points, double speed) {
  const auto system = std::make_shared<GpcSystem>(
      std::make_shared<WheeledRobot>(0.02),
      std::vector<RandomVariable>(3, RandomVariable::normalFromVariance(0.2, 1.5e-3)),
      std::vector<UncertainInitialState>{}, GpcSettings{degree, std::vector<int>(3, points)});
  const GpcDynamics f(system);
  auto data = f.createData();
  Eigen::VectorXd X = system->initialCoefficients(Eigen::Vector3d::Zero());
  Spread s;
  const double base = speed / 0.2;  // wheel speed for the requested forward speed
  for (int k = 1; k <= 60; ++k) {
    const Eigen::Vector2d u(base + 0.5 + std::sin(0.1 * (k - 1)), base - 0.5);
    f.calc(*data, X, u);
    X = data->xNext;
    const Eigen::MatrixXd cov = system->covariance(X, {0, 1});
    const double sd = std::sqrt(cov.trace());
    if (k == 20) s.knot20 = sd;
    if (k == 60) s.knot60 = sd;
  }
  return s;
}

int run(int argc, char** argv) {
  CLI::App app{"Quadrature convergence study of the robot's gPC propagation"};
  int degree = 2;
  double speed = 2.0;
  app.add_option("--degree", degree, "total degree r (1..4)")
      ->check(gpcddp::apps::decimalIntegerCheck);
  app.add_option("--speed", speed, "forward speed [m/s] (0.1..6)");
  if (!gpcddp::apps::parseCommandLine(app, argc, argv)) return 0;
  if (degree < 1 || degree > 4) throw gpcddp::apps::UsageError("--degree must be in 1..4");
  if (!(speed >= 0.1 && speed <= 6.0))
    throw gpcddp::apps::UsageError("--speed must be in [0.1, 6]");
  const Spread reference = positionStd(degree, 12, speed);
  std::printf(
      "degree r = %d, speed %.1f m/s; sqrt(trace Sigma_xy): 12-point reference %.5f m (knot 20), "
      "%.5f m (knot 60)\n",
      degree, speed, reference.knot20, reference.knot60);
  std::printf(
      "| points per dimension | nodes | rel. error knot 20 | rel. error knot 60 "
      "|\n|---|---|---|---|\n");
  for (int p = 2; p <= 10; ++p) {
    const Spread s = positionStd(degree, p, speed);
    std::printf("| %d | %d | %.2e | %.2e |\n", p, p * p * p,
                std::abs(s.knot20 / reference.knot20 - 1),
                std::abs(s.knot60 / reference.knot60 - 1));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return gpcddp::apps::runGuarded("gpc_quadrature_study", [&] { return run(argc, argv); });
}
