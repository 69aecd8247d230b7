// Solver options that promise a behaviour, each held to it: parallelDerivatives gives the same
// numbers for any thread count, and useConstraintHessians = false (Gauss–Newton on the
// constraints' penalty) still reaches the same first-order point.
#include <gtest/gtest.h>

#include <cmath>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "../support/reference_problems.hpp"
#include "gpcddp/ddp/constrained_ddp_solver.hpp"

using namespace gpcddp::ddp;
using gpcddp::testing::paperRobotGpcSystem;
using gpcddp::testing::robotCycleControls;
using gpcddp::testing::robotCycleStart;
using gpcddp::testing::robotGpcCycleProblem;

namespace {

// The robot's gPC cycle (its chance constraint active at the solution), solved with `options`
// inside an arena of `threads` workers.
SolverResult solveCycle(const SolverOptions& options, int threads) {
  const auto system = paperRobotGpcSystem();
  ConstrainedDdpSolver solver(robotGpcCycleProblem(system), options);
  SolverResult result;
  tbb::task_arena arena(threads);
  arena.execute([&] { result = solver.solve(robotCycleStart(*system), robotCycleControls()); });
  return result;
}

}  // namespace

TEST(SolverOptions, ParallelDerivativesGiveTheSameNumbersForAnyThreadCount) {
  SolverOptions serial;
  SolverOptions parallel;
  parallel.parallelDerivatives = true;
  const SolverResult reference = solveCycle(serial, 1);
  ASSERT_EQ(reference.status, SolverStatus::Converged) << toString(reference.status);
  ASSERT_GT(reference.iterations, 1);
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    const SolverResult r = solveCycle(parallel, threads);
    // Bitwise: every knot is evaluated by one thread into its own data.
    EXPECT_EQ(r.status, reference.status);
    EXPECT_EQ(r.iterations, reference.iterations);
    EXPECT_EQ(r.states, reference.states);
    EXPECT_EQ(r.controls, reference.controls);
    EXPECT_EQ(r.multipliers, reference.multipliers);
    EXPECT_EQ(r.cost, reference.cost);
  }
}

TEST(SolverOptions, GaussNewtonConstraintHessiansReachTheSameFirstOrderPoint) {
  SolverOptions exact;
  SolverOptions gaussNewton;
  gaussNewton.useConstraintHessians = false;
  const SolverResult a = solveCycle(exact, 1), b = solveCycle(gaussNewton, 1);
  ASSERT_EQ(a.status, SolverStatus::Converged) << toString(a.status);
  ASSERT_EQ(b.status, SolverStatus::Converged) << toString(b.status);
  // The chance constraint is active there: its multiplier is positive in both solutions.
  EXPECT_GT(a.multipliers.maxCoeff(), 0.0);
  EXPECT_GT(b.multipliers.maxCoeff(), 0.0);
  // The same stationary point, to the tolerances (the controls less so: the cost is flat along
  // some of them, weight 5e-3) ...
  EXPECT_NEAR(b.cost, a.cost, 1e-5 * std::abs(a.cost));
  EXPECT_LT((b.states - a.states).cwiseAbs().maxCoeff(), 1e-2);
  EXPECT_LE(b.maxViolation, exact.constraintTolerance);
  // ... reached on another path: the exact Hessians of the penalty take fewer iterations (24
  // against 54 here).
  EXPECT_LT(a.iterations, b.iterations);
}

// maxWallTime is a hard budget: an elapsed time above it before the first iteration ends the
// solve there (MaxIterations, the initial nominal returned); a budget far above the solve's time
// changes nothing, bit for bit.
TEST(SolverOptions, WallTimeBudgetEndsTheSolveOnItsCurrentIterate) {
  SolverOptions none;
  const SolverResult reference = solveCycle(none, 1);
  ASSERT_EQ(reference.status, SolverStatus::Converged) << toString(reference.status);
  SolverOptions spent;
  spent.maxWallTime = 1e-300;  // elapsed before the first iteration, on any machine
  const SolverResult stopped = solveCycle(spent, 1);
  EXPECT_EQ(stopped.status, SolverStatus::MaxIterations);
  EXPECT_EQ(stopped.iterations, 0);
  EXPECT_EQ(stopped.controls, robotCycleControls());
  SolverOptions generous;
  generous.maxWallTime = 1e6;
  const SolverResult same = solveCycle(generous, 1);
  EXPECT_EQ(same.status, reference.status);
  EXPECT_EQ(same.iterations, reference.iterations);
  EXPECT_EQ(same.controls, reference.controls);
}

// keepFeasibility: started from a feasible plan, every iterate stays feasible, so a solve cut
// short by its iteration budget ends on a feasible plan (docs/limitations.md: a solve run to the
// end with it may stall on the constraint's boundary above the optimum).
TEST(SolverOptions, KeepFeasibilityEndsEveryBudgetOnAFeasiblePlan) {
  SolverOptions plain;
  const SolverResult solution = solveCycle(plain, 1);
  ASSERT_EQ(solution.status, SolverStatus::Converged);
  const auto system = paperRobotGpcSystem();
  int infeasibleWithout = 0;
  for (int budget : {1, 2, 3, 5, 8}) {
    SCOPED_TRACE("budget " + std::to_string(budget));
    SolverOptions kept;
    kept.keepFeasibility = true;
    kept.maxIterations = budget;
    ConstrainedDdpSolver solver(robotGpcCycleProblem(system), kept);
    // A feasible start: the converged plan, perturbed.
    const Eigen::MatrixXd start = solution.controls * 0.97;
    const double startViolation = solver.violationOf(robotCycleStart(*system), start);
    ASSERT_LE(startViolation, kept.constraintTolerance);
    const SolverResult& r = solver.solve(robotCycleStart(*system), start);
    EXPECT_LE(r.maxViolation, kept.constraintTolerance);
    // Without it the same budget's iterate leaves the feasible set.
    SolverOptions free = kept;
    free.keepFeasibility = false;
    ConstrainedDdpSolver unkept(robotGpcCycleProblem(system), free);
    infeasibleWithout +=
        unkept.solve(robotCycleStart(*system), start).maxViolation > kept.constraintTolerance;
  }
  EXPECT_GE(infeasibleWithout, 1);
}

// The anytime rule: from a feasible start, a solve cut short by its budget returns a plan within
// the anytime tolerance whatever the budget (the same problem without it leaves the feasible set
// for some budget: the test above), and the plan returned is consistent: its rollout is the
// returned trajectory and its violation the reported one.
TEST(SolverOptions, AnytimeRuleReturnsTheLastIterateWithinItsTolerance) {
  const SolverResult solution = solveCycle(SolverOptions{}, 1);
  ASSERT_EQ(solution.status, SolverStatus::Converged);
  const auto system = paperRobotGpcSystem();
  const Eigen::MatrixXd start = solution.controls * 0.97;
  int infeasibleWithout = 0;
  for (int budget : {1, 2, 3, 5, 8}) {
    SCOPED_TRACE("budget " + std::to_string(budget));
    SolverOptions anytime;
    anytime.maxIterations = budget;
    anytime.anytimeTolerance = anytime.constraintTolerance;
    ConstrainedDdpSolver solver(robotGpcCycleProblem(system), anytime);
    const SolverResult r = solver.solve(robotCycleStart(*system), start);
    EXPECT_LE(r.maxViolation, anytime.anytimeTolerance);
    EXPECT_TRUE(std::isfinite(r.stationarity));
    const double rolled = solver.violationOf(robotCycleStart(*system), r.controls);
    EXPECT_NEAR(rolled, r.maxViolation, 1e-12);
    EXPECT_EQ(solver.candidateStates(), r.states);
    SolverOptions plain = anytime;
    plain.anytimeTolerance = 0.0;
    ConstrainedDdpSolver without(robotGpcCycleProblem(system), plain);
    infeasibleWithout +=
        without.solve(robotCycleStart(*system), start).maxViolation > anytime.anytimeTolerance;
  }
  EXPECT_GE(infeasibleWithout, 1);
}
