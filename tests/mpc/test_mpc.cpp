// Receding-horizon building blocks: warm-start shifting, the gPC reset of each cycle, and the
// first control of a cycle against an independent gPC CDDP solve of the same problem.
#include <gtest/gtest.h>

#include <algorithm>
#include <initializer_list>

#include "gpcddp/ddp/ball_obstacle_constraint.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"
#include "gpcddp/ddp/quadratic_tracking_cost.hpp"
#include "gpcddp/gpc/gpc_mpc_controller.hpp"
#include "gpcddp/gpc/gpc_planner.hpp"
#include "gpcddp/gpc/measurement_noise.hpp"
#include "gpcddp/montecarlo/monte_carlo_scaling.hpp"
#include "gpcddp/mpc/plan_selection.hpp"

using namespace gpcddp;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
// Dynamic vectors from a list (assigning fixed-size temporaries to VectorXd trips a GCC 12
// -Warray-bounds false positive under AVX).
VectorXd vec(std::initializer_list<double> values) {
  VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

// The robot of the paper's Section IV-A with uncertain tread and wheel radii, r = 2, 3 Gauss
// points per germ (the noise germs' too), heading for (3, 3) past a disc at (1, 0.6).
std::shared_ptr<const ddp::GpcSystem> robotSystem(const VectorXd& noiseStd = VectorXd()) {
  std::vector<ddp::UncertainInitialState> noise = gpc::measurementNoiseStates(noiseStd);
  std::vector<int> points(3 + noise.size(), 3);
  return std::make_shared<ddp::GpcSystem>(
      std::make_shared<ddp::WheeledRobot>(0.02),
      std::vector(3, uq::RandomVariable::normalFromVariance(0.2, 1.5e-3)), std::move(noise),
      ddp::GpcSettings{2, points});
}

constexpr double kMargin = 1e-2;  // the back-off: radii grown by it, plans accepted within it

gpc::GpcProblemSettings robotSettings() {
  gpc::GpcProblemSettings s;
  s.stateWeight = Eigen::Vector3d(10, 10, 0).asDiagonal();
  s.terminalWeight = Eigen::Vector3d(100, 100, 0).asDiagonal();
  s.controlWeight = 5e-3 * MatrixXd::Identity(2, 2);
  s.target = vec({3, 3, 0});
  s.controlLower = VectorXd::Constant(2, -100);
  s.controlUpper = VectorXd::Constant(2, 100);
  s.positions = {0, 1};
  s.obstacles = {{vec({1.0, 0.6}), 0.3}};
  s.margin = kMargin;
  return s;
}

// The cycles' options for the margin: anytime solves and plans accepted within it.
ddp::SolverOptions cycleSolver() {
  ddp::SolverOptions o = gpc::recedingHorizonSolverOptions();
  o.anytimeTolerance = kMargin;
  return o;
}
mpc::RecedingHorizonOptions cycleOptions() {
  mpc::RecedingHorizonOptions o;
  o.acceptanceTolerance = kMargin;
  return o;
}

gpc::GpcMpcController robotController(std::shared_ptr<const ddp::GpcSystem> system,
                                      gpc::GpcProblemSettings settings = robotSettings(),
                                      const ddp::SolverResult* initialPlan = nullptr) {
  return gpc::GpcMpcController(gpc::GpcProblem(std::move(system), settings, 10), cycleSolver(),
                               MatrixXd::Zero(2, 10), MatrixXd::Zero(2, 10), cycleOptions(),
                               initialPlan);
}

// The predicted covariance at knot k of the controller's applied plan.
MatrixXd predictedCovariance(const gpc::GpcMpcController& c, int k) {
  return c.system().covariance(c.predictedStates().col(k));
}
}  // namespace

TEST(RecedingHorizon, ShiftColumnsDropsTheFirstAndRepeatsTheLast) {
  MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  MatrixXd expected(2, 3);
  expected << 2, 3, 3, 5, 6, 6;
  mpc::shiftColumnsInPlace(m);
  EXPECT_EQ(m, expected);
}

TEST(RecedingHorizon, FirstCycleMatchesAnIndependentGpcCddpSolveAndResetsTheSpread) {
  const auto system = robotSystem();
  gpc::GpcMpcController controller = robotController(system);
  const VectorXd x = vec({0.1, -0.05, 0.2});
  const VectorXd u = controller.control(x);
  // The same problem solved directly, on the first cycle's budget.
  gpc::GpcPlanner planner(gpc::GpcProblem(system, robotSettings(), 10),
                          gpc::recedingHorizonSolverOptions());
  planner.solver().options().maxIterations = mpc::RecedingHorizonOptions{}.firstMaxIterations;
  const ddp::SolverResult& r =
      planner.solve(system->deterministicCoefficients(x), MatrixXd::Zero(2, 10));
  EXPECT_EQ(u, r.controls.col(0));
  // The reset: the prediction starts at the measurement with no spread.
  EXPECT_EQ(system->mean(controller.predictedStates().col(0)), x);
  EXPECT_EQ(predictedCovariance(controller, 0).norm(), 0.0);
  EXPECT_GT(predictedCovariance(controller, 10).trace(), 0.0);
  // Second cycle from a new measurement: again zero spread at its start.
  controller.control(vec({0.15, -0.04, 0.25}));
  EXPECT_EQ(predictedCovariance(controller, 0).norm(), 0.0);
  EXPECT_EQ(system->mean(controller.predictedStates().col(0)), vec({0.15, -0.04, 0.25}));
  EXPECT_EQ(controller.loop().cycles(), 2);
}

// The plan made before the start refreshes s(p) along its own iterates (as the open-loop plan),
// and the first cycle starts from its controls and multipliers: from the same state it then
// converges at once. (Refreshed once, on the cold start's standstill, where s = 0, the plan
// ignored the uncertainty and the first cycle took 12 iterations.) A Monte Carlo s(p): one germ
// table, shared by the plan's estimator and every controller's.
TEST(RecedingHorizon, PlanBeforeStartWarmStartsTheFirstCycle) {
  const auto system = robotSystem();
  montecarlo::MonteCarloScalingOptions cycles;
  cycles.samples = 4096;
  cycles.randomizations = 16;
  cycles.reuseTolerance = 1e-2;
  cycles.varianceFloor = 1e-2;
  cycles.parallel = false;
  cycles.reuseNeighbours = true;  // a receding horizon's shift
  cycles.reuseGenerations = 4;
  const auto germs = std::make_shared<montecarlo::MonteCarloScaling>(*system, cycles, 5);
  montecarlo::MonteCarloScalingOptions once = cycles;  // the plan refreshes at every step
  once.reuseNeighbours = false;
  once.reuseGenerations = montecarlo::MonteCarloScalingOptions{}.reuseGenerations;
  gpc::GpcProblemSettings settings = robotSettings();
  settings.scalingRelaxation = 0.3;
  settings.scaling = std::make_shared<montecarlo::MonteCarloScaling>(*germs, once);
  gpc::GpcProblem planProblem(system, settings, 10);
  const ddp::SolverResult plan =
      gpc::planBeforeStart(planProblem, VectorXd::Zero(3), MatrixXd::Zero(2, 10), cycleSolver(),
                           mpc::RecedingHorizonOptions{}.firstMaxIterations);
  VectorXd u[2];
  for (int realization : {0, 1}) {
    settings.scaling = std::make_shared<montecarlo::MonteCarloScaling>(*germs, cycles);
    gpc::GpcMpcController controller = robotController(system, settings, &plan);
    u[realization] = controller.control(VectorXd::Zero(3));
    EXPECT_EQ(controller.lastResult().status, ddp::SolverStatus::Converged);
    EXPECT_LE(controller.lastResult().iterations, 3);
  }
  // Another realization's controller shares the germ table: the same first control.
  EXPECT_EQ(u[0], u[1]);
}

TEST(RecedingHorizon, MeasurementNoiseResetCarriesTheNoiseCovariance) {
  const auto system = robotSystem(vec({0.01, 0.02, 0.0}));
  ASSERT_EQ(system->germDimension(), 5);  // 3 parameters, 2 noisy states
  gpc::GpcMpcController controller = robotController(system);
  const VectorXd u = controller.control(vec({0.1, 0.1, 0.3}));
  const MatrixXd cov = predictedCovariance(controller, 0);
  EXPECT_NEAR(cov(0, 0), 1e-4, 1e-15);
  EXPECT_NEAR(cov(1, 1), 4e-4, 1e-15);
  EXPECT_EQ(cov(2, 2), 0.0);
  EXPECT_TRUE(u.allFinite());
}

namespace {

// The deterministic robot heading for a disc 0.6 m ahead (nominal parameters, H = 10).
ddp::OptimalControlProblem discAhead() {
  ddp::OptimalControlProblem p;
  p.dynamics = std::make_shared<ddp::FixedParameterDynamics>(
      std::make_shared<ddp::WheeledRobot>(0.02), Eigen::Vector3d(0.2, 0.2, 0.2));
  p.cost = std::make_shared<ddp::QuadraticTrackingCost>(
      MatrixXd(Eigen::Vector3d(10, 10, 0).asDiagonal()),
      MatrixXd(Eigen::Vector3d(100, 100, 0).asDiagonal()), 5e-3 * MatrixXd::Identity(2, 2),
      vec({3, 0, 0}));
  p.constraints.push_back(
      std::make_shared<ddp::BallObstacleConstraint>(std::vector<int>{0, 1}, vec({0.8, 0}), 0.2));
  p.controlLower = VectorXd::Constant(2, -100);
  p.controlUpper = VectorXd::Constant(2, 100);
  p.horizon = 10;
  return p;
}

}  // namespace

TEST(PlanSelection, AppliesTheSolveWhenFeasibleElseTheSafeAlternatives) {
  const VectorXd x0 = VectorXd::Zero(3);
  const MatrixXd standstill = MatrixXd::Zero(2, 10), full = MatrixXd::Constant(2, 10, 100.0);
  mpc::PlanSelector selector(3, 2, 10);
  // A solve that converges: its plan.
  {
    ddp::ConstrainedDdpSolver solver(discAhead());
    solver.solve(x0, standstill);
    ASSERT_EQ(solver.result().status, ddp::SolverStatus::Converged);
    EXPECT_EQ(selector.select(solver, x0, &standstill, 10, standstill, 1e-4),
              mpc::CycleOutcome::Converged);
    EXPECT_EQ(selector.controls(), solver.result().controls);
  }
  // One iteration from full speed into the disc: infeasible. The previous plan (standstill) is
  // feasible and applied; without one, the safe control is; with neither, the least violating.
  ddp::SolverOptions once;
  once.maxIterations = 1;
  ddp::ConstrainedDdpSolver solver(discAhead(), once);
  solver.solve(x0, full);
  ASSERT_GT(solver.result().maxViolation, 1e-2);
  EXPECT_EQ(selector.select(solver, x0, &standstill, 10, full, 1e-4),
            mpc::CycleOutcome::PreviousPlan);
  EXPECT_EQ(selector.controls(), standstill);
  EXPECT_EQ(selector.plannedKnots(), 10);
  EXPECT_EQ(selector.states().col(10), x0) << "its predicted trajectory: standing still";
  // The same previous plan with 4 planned knots left keeps them; with none left it is no
  // candidate at all, and the safe control (here infeasible: full speed) is not applied either.
  solver.solve(x0, full);
  EXPECT_EQ(selector.select(solver, x0, &standstill, 4, full, 1e-4),
            mpc::CycleOutcome::PreviousPlan);
  EXPECT_EQ(selector.plannedKnots(), 4);
  solver.solve(x0, full);
  EXPECT_EQ(selector.select(solver, x0, &standstill, 0, full, 1e-4),
            mpc::CycleOutcome::LeastViolation);
  EXPECT_NE(selector.controls(), standstill);
  solver.solve(x0, full);
  EXPECT_EQ(selector.select(solver, x0, &full, 10, standstill, 1e-4),
            mpc::CycleOutcome::SafeControl);
  EXPECT_EQ(selector.controls(), standstill);
  EXPECT_EQ(selector.select(solver, x0, nullptr, 0, standstill, 1e-4),
            mpc::CycleOutcome::SafeControl);
  // Everything infeasible: the candidate with the least predicted violation, reported.
  const MatrixXd half = MatrixXd::Constant(2, 10, 60.0);
  solver.solve(x0, full);
  const double solveViolation = solver.result().maxViolation;
  const double halfViolation = solver.violationOf(x0, half);
  const double fullViolation = solver.violationOf(x0, full);
  solver.solve(x0, full);
  const mpc::CycleOutcome outcome = selector.select(solver, x0, &half, 10, full, 1e-4);
  EXPECT_EQ(outcome, mpc::CycleOutcome::LeastViolation);
  EXPECT_NEAR(selector.violation(), std::min({solveViolation, halfViolation, fullViolation}),
              1e-12);
}

TEST(PlanSelection, WithoutSelectionTheSolveIsAppliedWhateverItsViolation) {
  // The paper's receding horizon: the solve's plan, its outcome named as select() would.
  const VectorXd x0 = VectorXd::Zero(3);
  const MatrixXd standstill = MatrixXd::Zero(2, 10), full = MatrixXd::Constant(2, 10, 100.0);
  mpc::PlanSelector selector(3, 2, 10);
  ddp::ConstrainedDdpSolver converged(discAhead());
  converged.solve(x0, standstill);
  ASSERT_EQ(converged.result().status, ddp::SolverStatus::Converged);
  EXPECT_EQ(selector.takeSolve(converged, 1e-4), mpc::CycleOutcome::Converged);
  ddp::SolverOptions once;
  once.maxIterations = 1;
  ddp::ConstrainedDdpSolver solver(discAhead(), once);
  solver.solve(x0, full);
  const double violation = solver.result().maxViolation;
  ASSERT_GT(violation, 1e-2);
  EXPECT_EQ(selector.takeSolve(solver, 1e-4), mpc::CycleOutcome::LeastViolation);
  EXPECT_EQ(selector.controls(), solver.result().controls) << "applied although infeasible";
  EXPECT_EQ(selector.violation(), violation);
  EXPECT_EQ(selector.plannedKnots(), 10);
  // Within a tolerance above its violation the same plan is a feasible one at the budget.
  EXPECT_EQ(selector.takeSolve(solver, 2.0 * violation), mpc::CycleOutcome::FeasibleAtBudget);
  // The controller without selection applies its one-iteration solve from full speed into the
  // disc (infeasible, where selection would stand still on the safe control).
  for (bool select : {true, false}) {
    mpc::RecedingHorizonOptions cycle;
    cycle.firstMaxIterations = 1;
    cycle.selectPlans = select;
    mpc::RecedingHorizonController controller(discAhead(), once, mpc::identityReset(), full,
                                              standstill, cycle);
    const VectorXd u = controller.control(x0);
    EXPECT_EQ(controller.outcome(),
              select ? mpc::CycleOutcome::SafeControl : mpc::CycleOutcome::LeastViolation);
    EXPECT_EQ(u, select ? VectorXd(standstill.col(0))
                        : VectorXd(controller.lastResult().controls.col(0)));
    EXPECT_GT(u.norm(), select ? -1.0 : 1.0);
  }
}

TEST(PlanSelection, FallbackShareCountsPreviousPlanSafeControlAndLeastViolation) {
  // 10 cycles: 5 converged, 2 feasible at the budget, 1 of each fallback kind.
  EXPECT_DOUBLE_EQ(mpc::fallbackShare({5, 2, 1, 1, 1}), 0.3);
  EXPECT_DOUBLE_EQ(mpc::fallbackShare({4, 0, 0, 0, 0}), 0.0);
  EXPECT_EQ(mpc::fallbackShare({0, 0, 0, 0, 0}), 0.0);  // no cycles
}

TEST(PlanSelection, LongestFallbackRunCountsConsecutiveFallbacksOnly) {
  using O = mpc::CycleOutcome;
  auto codes = [](std::initializer_list<O> list) {
    Eigen::VectorXi v(static_cast<Eigen::Index>(list.size()));
    Eigen::Index i = 0;
    for (O o : list) v[i++] = static_cast<int>(o);
    return v;
  };
  EXPECT_EQ(mpc::longestFallbackRun(Eigen::VectorXi()), 0);
  EXPECT_EQ(mpc::longestFallbackRun(codes({O::Converged, O::FeasibleAtBudget})), 0);
  // 2 + 3 in a row, separated by a converged cycle: 3 (all three fallback kinds count).
  EXPECT_EQ(
      mpc::longestFallbackRun(codes({O::PreviousPlan, O::SafeControl, O::Converged, O::PreviousPlan,
                                     O::LeastViolation, O::SafeControl, O::FeasibleAtBudget})),
      3);
  EXPECT_FALSE(mpc::isFallback(O::FeasibleAtBudget));
  EXPECT_TRUE(mpc::isFallback(O::LeastViolation));
}

// A warm start from a plan into the disc ends its 9-iteration solve outside the cycle's
// tolerance; the cycle then solves again cold from the safe control, and its plan is exactly an
// independent solver's cold solve from there (within the tolerance). Without the restart the
// cycle keeps the warm solve (and falls back).
TEST(RecedingHorizon, AnInfeasibleWarmStartIsSolvedAgainColdFromTheSafeControl) {
  const VectorXd x0 = VectorXd::Zero(3);
  const MatrixXd standstill = MatrixXd::Zero(2, 10), full = MatrixXd::Constant(2, 10, 100.0);
  ddp::SolverOptions once;
  once.maxIterations = 9;
  const double tolerance = 1e-2;
  ddp::ConstrainedDdpSolver warm(discAhead(), once), cold(discAhead(), once);
  warm.solve(x0, full);
  cold.solve(x0, standstill);
  ASSERT_GT(warm.result().maxViolation, 5 * tolerance);
  ASSERT_LE(cold.result().maxViolation, tolerance);
  ddp::SolverResult planBeforeStart;  // the previous plan: full speed, fresh multipliers
  planBeforeStart.controls = full;
  planBeforeStart.multipliers = MatrixXd::Zero(1, 11);
  planBeforeStart.penalties = MatrixXd::Constant(1, 11, once.penaltyInit);
  for (bool restart : {true, false}) {
    mpc::RecedingHorizonOptions cycle;
    cycle.acceptanceTolerance = tolerance;
    cycle.restartInfeasible = restart;
    mpc::RecedingHorizonController controller(discAhead(), once, mpc::identityReset(), full,
                                              standstill, cycle, &planBeforeStart);
    controller.control(x0);
    const ddp::SolverResult& expected = restart ? cold.result() : warm.result();
    EXPECT_EQ(controller.lastResult().controls, expected.controls) << restart;
    EXPECT_EQ(controller.lastResult().maxViolation, expected.maxViolation) << restart;
    EXPECT_EQ(controller.restarts(), restart ? 1 : 0);
    EXPECT_EQ(controller.cycleIterations(),
              warm.result().iterations + (restart ? cold.result().iterations : 0));
    if (restart) {
      EXPECT_FALSE(mpc::isFallback(controller.outcome()));
      EXPECT_EQ(controller.plan(), cold.result().controls);
    } else {
      EXPECT_EQ(controller.outcome(), mpc::CycleOutcome::SafeControl);
    }
    // The next cycle starts from the solve whose plan was kept.
    MatrixXd next = expected.controls;
    mpc::shiftColumnsInPlace(next);
    EXPECT_EQ(controller.warmStart().controls(), next);
  }
  // A restart that ends outside the tolerance too (budget 1) leaves the cycle as it was: it
  // falls back (standing still) and the next cycle starts from the warm-started solve.
  ddp::SolverOptions one = once;
  one.maxIterations = 1;
  ddp::ConstrainedDdpSolver warmOnce(discAhead(), one), coldOnce(discAhead(), one);
  warmOnce.solve(x0, full);
  coldOnce.solve(x0, standstill);
  ASSERT_GT(coldOnce.result().maxViolation, tolerance);
  ASSERT_LT(coldOnce.result().maxViolation, warmOnce.result().maxViolation);
  {
    mpc::RecedingHorizonOptions cycle;
    cycle.acceptanceTolerance = tolerance;
    mpc::RecedingHorizonController controller(discAhead(), one, mpc::identityReset(), full,
                                              standstill, cycle, &planBeforeStart);
    controller.control(x0);
    EXPECT_EQ(controller.restarts(), 1);
    EXPECT_EQ(controller.lastResult().controls, coldOnce.result().controls);
    EXPECT_EQ(controller.outcome(), mpc::CycleOutcome::SafeControl);
    MatrixXd next = warmOnce.result().controls;
    mpc::shiftColumnsInPlace(next);
    EXPECT_EQ(controller.warmStart().controls(), next);
  }
  // The first cycle without a previous plan starts cold already: no second solve.
  mpc::RecedingHorizonOptions firstCold;
  firstCold.firstMaxIterations = once.maxIterations;
  firstCold.acceptanceTolerance = tolerance;
  mpc::RecedingHorizonController controller(discAhead(), once, mpc::identityReset(), full,
                                            standstill, firstCold);
  controller.control(x0);
  EXPECT_EQ(controller.restarts(), 0);
  EXPECT_EQ(controller.lastResult().controls, warm.result().controls);
}

// The replaced warm solve's plan is the first candidate after the cycle's own: applied when
// feasible (a solve's plan, all knots planned), and when everything violates, if least.
TEST(PlanSelection, AnEarlierPlanOfTheCycleIsACandidate) {
  const VectorXd x0 = VectorXd::Zero(3);
  const MatrixXd standstill = MatrixXd::Zero(2, 10), full = MatrixXd::Constant(2, 10, 100.0),
                 half = MatrixXd::Constant(2, 10, 60.0);
  ddp::SolverOptions once;
  once.maxIterations = 1;
  ddp::ConstrainedDdpSolver solver(discAhead(), once);
  mpc::PlanSelector selector(3, 2, 10);
  solver.solve(x0, full);
  EXPECT_EQ(selector.select(solver, x0, &full, 10, full, 1e-4, &standstill),
            mpc::CycleOutcome::FeasibleAtBudget);
  EXPECT_EQ(selector.controls(), standstill);
  EXPECT_EQ(selector.plannedKnots(), 10);
  const double halfViolation = solver.violationOf(x0, half);
  solver.solve(x0, full);
  ASSERT_LT(halfViolation, solver.result().maxViolation);
  EXPECT_EQ(selector.select(solver, x0, nullptr, 0, full, 1e-4, &half),
            mpc::CycleOutcome::LeastViolation);
  EXPECT_EQ(selector.controls(), half);
  EXPECT_NEAR(selector.violation(), halfViolation, 1e-12);
}
