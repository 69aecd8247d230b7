// Solver options that promise a behaviour, each held to it: parallelDerivatives gives the same
// numbers for any thread count, and useConstraintHessians = false (Gauss–Newton on the
// constraints' penalty) still reaches the same first-order point.
#include <gtest/gtest.h>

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
