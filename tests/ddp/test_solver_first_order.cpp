// The solver's first-order tests against independent computations: the reported stationarity is
// the projected gradient of the augmented-Lagrangian merit (checked by central differences of a
// merit evaluated here from the problem's parts), a Converged result meets both tolerances, a
// solve that cannot make progress ends Stalled, not Converged, and a first iterate whose gradient
// is small only relative to a huge cost (a goal far out of reach) is not Converged.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "../support/forwarding_dynamics.hpp"
#include "../support/reference_problems.hpp"
#include "gpcddp/ddp/constrained_ddp_solver.hpp"
#include "gpcddp/ddp/linear_dynamics.hpp"
#include "gpcddp/ddp/phr_penalty.hpp"

using namespace gpcddp::ddp;

namespace {

// The merit of controls U (m x N) from x0 with multipliers lambda and penalties mu, from the
// problem's dynamics, cost and constraints (no solver code).
double merit(const OptimalControlProblem& p, const VectorXd& x0, const MatrixXd& U,
             const MatrixXd& lambda, const MatrixXd& mu) {
  auto data = p.dynamics->createData();
  VectorXd x = x0;
  double total = 0.0;
  for (int k = 0; k <= p.horizon; ++k) {
    const VectorXd u = k < p.horizon ? VectorXd(U.col(k)) : VectorXd::Zero(U.rows());
    total += costValue(*p.cost, k, p.horizon, x, u);
    int row = 0;
    for (const auto& c : p.constraints) {
      const bool active = c->dependsOnControl() ? k < p.horizon : k >= 1;
      if (active) {
        const VectorXd g =
            constraintValues(*c, k, x, c->dependsOnControl() ? u : VectorXd::Zero(U.rows()));
        for (int i = 0; i < c->count(); ++i)
          total += PhrPenalty::value(lambda(row + i, k), mu(row + i, k), g[i]);
      }
      row += c->count();
    }
    if (k < p.horizon) {
      p.dynamics->calc(*data, x, u);
      x = data->xNext;
    }
  }
  return total;
}

// A dynamics model whose control Jacobian has the wrong sign: every DDP step goes uphill.
class WrongSignControlJacobian final : public gpcddp::testing::ForwardingDynamics {
 public:
  using ForwardingDynamics::ForwardingDynamics;
  void calcDiff(DynamicsData& d, const ConstVectorRef& x, const ConstVectorRef& u) const override {
    ForwardingDynamics::calcDiff(d, x, u);
    d.fu = -d.fu;
  }
  bool hasHessianProduct() const override { return false; }
};

}  // namespace

TEST(SolverFirstOrder, StationarityIsTheProjectedMeritGradient) {
  const std::vector<gpcddp::testing::CircleObstacle> obstacles = {{1.5, 1.5, 0.5},
                                                                  {0.6, 1.6, 0.35}};
  const OptimalControlProblem p = gpcddp::testing::robotProblem(obstacles, {3, 3, 0}, 100.0, 30);
  SolverOptions options;
  options.maxIterations = 0;  // report the initial nominal's measures only
  ConstrainedDdpSolver solver(p, options);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U01(-1, 1);
  MatrixXd U(2, 30);
  for (Eigen::Index i = 0; i < U.size(); ++i) U.data()[i] = 20.0 + 0.5 * U01(rng);  // ~straight
  U.col(3).setConstant(100.0);                           // at the upper bound (straight on, faster)
  U.col(20).setConstant(-100.0);                         // at the lower bound (backwards)
  const VectorXd x0 = Eigen::Vector3d(0.0, 0.0, 0.785);  // towards the first obstacle
  const SolverResult& r = solver.solve(x0, U);
  ASSERT_EQ(r.status, SolverStatus::MaxIterations);
  ASSERT_GT(r.maxViolation, 0.0) << "the obstacles should be hit, so the penalty counts";
  // Central differences of the merit with the solve's multipliers (0) and penalties.
  const double h = 1e-5;
  double expected = 0.0;
  for (int k = 0; k < 30; ++k)
    for (int i = 0; i < 2; ++i) {
      MatrixXd up = U, down = U;
      up(i, k) += h;
      down(i, k) -= h;
      const double g = (merit(p, x0, up, r.multipliers, r.penalties) -
                        merit(p, x0, down, r.multipliers, r.penalties)) /
                       (2 * h);
      const bool blocked = (U(i, k) >= 100.0 && g < 0.0) || (U(i, k) <= -100.0 && g > 0.0);
      if (!blocked) expected = std::max(expected, std::abs(g));
    }
  EXPECT_NEAR(r.stationarity, expected, 1e-5 * (1.0 + expected));
  EXPECT_NEAR(r.merit, merit(p, x0, U, r.multipliers, r.penalties), 1e-9 * std::abs(r.merit));
}

TEST(SolverFirstOrder, ConvergedMeetsBothTolerancesAtTheReturnedPoint) {
  const std::vector<gpcddp::testing::CircleObstacle> obstacles = {{1.5, 1.5, 0.5}};
  const OptimalControlProblem p = gpcddp::testing::robotProblem(obstacles, {3, 3, 0});
  ConstrainedDdpSolver solver(p);
  const SolverResult& r = solver.solve(Eigen::Vector3d::Zero(), MatrixXd::Zero(2, 60));
  ASSERT_EQ(r.status, SolverStatus::Converged) << toString(r.status);
  const SolverOptions defaults;
  EXPECT_LE(r.maxViolation, defaults.constraintTolerance);
  EXPECT_LE(r.stationarity, defaults.stationarityTolerance * (1.0 + std::abs(r.cost)));
  EXPECT_NEAR(r.relativeStationarity, r.stationarity / (1.0 + std::abs(r.cost)), 1e-15);
  // The same measure from a fresh solve that starts at the returned controls and stops at once.
  SolverOptions once;
  once.maxIterations = 0;
  ConstrainedDdpSolver check(p, once);
  check.warmStartMultipliers(r.multipliers, r.penalties);
  const SolverResult& again = check.solve(Eigen::Vector3d::Zero(), r.controls);
  EXPECT_NEAR(again.stationarity, r.stationarity, 1e-9 * (1.0 + r.stationarity));
}

TEST(SolverFirstOrder, LargeMultipliersOfInactiveRowsDoNotFakeStationarity) {
  // A receding horizon carries the multipliers of a violation it has left: lambda = 1e6 with
  // mu = 1e7 on a disc 1.2 m off the way is inactive (lambda + mu g < 0) and adds the constant
  // -lambda^2 / (2 mu) = -5e4 per knot to the merit. Relative to 1 + |merit| a start near the
  // solution (its controls perturbed by 0.5) passed as stationary: 0 iterations, Converged. The
  // solve must return to the solution of the same problem solved cold.
  const std::vector<gpcddp::testing::CircleObstacle> obstacles = {{1.5, -1.5, 0.3}};
  const OptimalControlProblem p = gpcddp::testing::robotProblem(obstacles, {3, 0, 0}, 100.0, 30);
  const VectorXd x0 = Eigen::Vector3d::Zero();
  ConstrainedDdpSolver cold(p);
  const SolverResult coldResult = cold.solve(x0, MatrixXd::Zero(2, 30));
  ASSERT_EQ(coldResult.status, SolverStatus::Converged);
  MatrixXd start = coldResult.controls;
  for (int k = 0; k < 30; ++k) start(0, k) += 0.5 * std::sin(0.3 * k);
  start = start.cwiseMin(100.0).cwiseMax(-100.0);  // within the control box
  const MatrixXd lambda = MatrixXd::Constant(1, 31, 1e6), mu = MatrixXd::Constant(1, 31, 1e7);
  // The trap: at the start, the gradient is below 1e-6 (1 + |merit|) but not 1e-6 (1 + |cost|).
  SolverOptions once;
  once.maxIterations = 0;
  ConstrainedDdpSolver probe(p, once);
  probe.warmStartMultipliers(lambda, mu);
  const SolverResult& atStart = probe.solve(x0, start);
  EXPECT_NEAR(atStart.merit, merit(p, x0, start, lambda, mu), 1e-9 * std::abs(atStart.merit));
  EXPECT_LT(atStart.merit, -1e6);
  EXPECT_LT(atStart.stationarity, 1e-6 * (1.0 + std::abs(atStart.merit)));
  EXPECT_GT(atStart.stationarity, 1e-6 * (1.0 + std::abs(atStart.cost)));
  ConstrainedDdpSolver warm(p);
  warm.warmStartMultipliers(lambda, mu);
  const SolverResult& r = warm.solve(x0, start);
  EXPECT_GT(r.iterations, 0);
  EXPECT_EQ(r.status, SolverStatus::Converged) << toString(r.status);
  EXPECT_NEAR(r.cost, coldResult.cost, 1e-6 * coldResult.cost);
  EXPECT_LT((r.controls - coldResult.controls).cwiseAbs().maxCoeff(), 5e-3);
}

TEST(SolverFirstOrder, NoProgressEndsStalledNotConverged) {
  const std::vector<gpcddp::testing::CircleObstacle> obstacles = {};
  OptimalControlProblem p = gpcddp::testing::robotProblem(obstacles, {3, 3, 0});
  p.dynamics = std::make_shared<WrongSignControlJacobian>(p.dynamics);
  ConstrainedDdpSolver solver(p);
  const SolverResult& r = solver.solve(Eigen::Vector3d::Zero(), MatrixXd::Constant(2, 60, 10.0));
  EXPECT_EQ(r.status, SolverStatus::Stalled) << toString(r.status);
  EXPECT_GT(r.relativeStationarity, SolverOptions{}.stationarityTolerance);
  EXPECT_EQ(r.costHistory.size(), 1u) << "no step can be accepted";
}

TEST(SolverFirstOrder, FarGoalFirstIterateIsNotDeclaredStationary) {
  // x_{k+1} = x_k + b u_k, |u| <= 1, cost sum_k q (x_k - g)^2 / 2 + r u_k^2 / 2 + qf (x_N - g)^2 /
  // 2 with a goal g far beyond the reach N b. The problem is convex; at u = 1 everywhere the
  // gradient dJ/du_k = r + b (sum_{j=k+1}^{N-1} q (x_j - g) + qf (x_N - g)) < 0 pushes against
  // the upper bound at every knot: u* = 1 is its solution (KKT). From u = 0 the cost is about
  // 15 g^2 and the gradient 2.9 g: relative to 1 + |cost| below 1e-6 once g > 2e5, which
  // "converged" the solve in 0 iterations, standing still.
  const int N = 20;
  const double b = 0.1, q = 1.0, qf = 10.0, r = 0.01;
  for (const double g : {1e6, 1e9}) {
    SCOPED_TRACE(g);
    OptimalControlProblem p;
    p.dynamics =
        std::make_shared<LinearDynamics>(MatrixXd::Identity(1, 1), MatrixXd::Constant(1, 1, b));
    p.cost = std::make_shared<QuadraticTrackingCost>(
        MatrixXd::Constant(1, 1, q), MatrixXd::Constant(1, 1, qf), MatrixXd::Constant(1, 1, r),
        MatrixXd::Constant(1, 1, g));
    p.controlLower = VectorXd::Constant(1, -1.0);
    p.controlUpper = VectorXd::Constant(1, 1.0);
    p.horizon = N;
    const VectorXd x0 = VectorXd::Zero(1);
    // The trap: the initial nominal's gradient relative to 1 + |cost|.
    SolverOptions once;
    once.maxIterations = 0;
    ConstrainedDdpSolver probe(p, once);
    const SolverResult& start = probe.solve(x0, MatrixXd::Zero(1, N));
    EXPECT_LT(start.relativeStationarity, 1e-6);
    EXPECT_NE(start.status, SolverStatus::Converged);
    // The KKT conditions at u = 1, computed here: every component pushes against the bound.
    double costAtBound = 0.0;
    for (int k = 0; k < N; ++k) {
      double gradient = r;
      for (int j = k + 1; j <= N; ++j) gradient += b * (j < N ? q : qf) * (b * j - g);
      EXPECT_LT(gradient, 0.0) << k;
      costAtBound += 0.5 * q * (b * k - g) * (b * k - g) + 0.5 * r;
    }
    costAtBound += 0.5 * qf * (b * N - g) * (b * N - g);
    ConstrainedDdpSolver solver(p);
    const SolverResult& res = solver.solve(x0, MatrixXd::Zero(1, N));
    EXPECT_GT(res.iterations, 0);
    EXPECT_EQ(res.status, SolverStatus::Converged) << toString(res.status);
    EXPECT_EQ(res.controls, MatrixXd::Ones(1, N));
    EXPECT_NEAR(res.cost, costAtBound, 1e-12 * costAtBound);
    EXPECT_LT(res.cost, start.cost);
  }
}

TEST(SolverFirstOrder, RobotFromStandstillTowardsAFarGoalTakesAStep) {
  // The robot 1.2 s from a goal (10^4, 10^4) m away, at most 20 m/s: from standstill the
  // gradient relative to the cost (~1e11) is 2e-7 and the solve "converged" in 0 iterations,
  // standing still. It must take a step: its cost below the standstill's, computed here, and
  // its end no farther than the 24 m its top speed allows.
  const std::vector<gpcddp::testing::CircleObstacle> none = {};
  const OptimalControlProblem p = gpcddp::testing::robotProblem(none, {1e4, 1e4, 0}, 100.0, 60);
  const VectorXd x0 = Eigen::Vector3d::Zero();
  const double standing = merit(p, x0, MatrixXd::Zero(2, 60), MatrixXd(), MatrixXd());
  SolverOptions once;
  once.maxIterations = 0;
  ConstrainedDdpSolver probe(p, once);
  const SolverResult& start = probe.solve(x0, MatrixXd::Zero(2, 60));
  EXPECT_LT(start.relativeStationarity, 1e-6);  // the trap
  EXPECT_NEAR(start.cost, standing, 1e-12 * standing);
  ConstrainedDdpSolver solver(p);
  const SolverResult& res = solver.solve(x0, MatrixXd::Zero(2, 60));
  EXPECT_GT(res.iterations, 0) << toString(res.status);
  EXPECT_LT(res.cost, standing);
  EXPECT_GT(res.states.col(60).head(2).norm(), 0.0);
  EXPECT_LE(res.states.col(60).head(2).norm(), 24.0 + 1e-9);
}
