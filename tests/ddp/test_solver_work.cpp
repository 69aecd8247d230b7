// What the solver evaluates: the dynamics Jacobians once per nominal trajectory (the initial one
// and each accepted step), not again when only the multipliers change.
#include <gtest/gtest.h>

#include "../support/forwarding_dynamics.hpp"
#include "../support/reference_problems.hpp"
#include "gpcddp/ddp/constrained_ddp_solver.hpp"

using namespace gpcddp::ddp;

namespace {

class CountingDynamics final : public gpcddp::testing::ForwardingDynamics {
 public:
  using ForwardingDynamics::ForwardingDynamics;
  void calcDiff(DynamicsData& d, const ConstVectorRef& x, const ConstVectorRef& u) const override {
    ++calcDiffCalls;
    ForwardingDynamics::calcDiff(d, x, u);
  }
  mutable long calcDiffCalls = 0;
};

}  // namespace

TEST(SolverWork, DynamicsJacobiansOncePerNominalTrajectory) {
  OptimalControlProblem p = gpcddp::testing::robotProblem({{1.5, 1.5, 0.5}}, {3, 3, 0});
  auto counting = std::make_shared<CountingDynamics>(p.dynamics);
  p.dynamics = counting;
  ConstrainedDdpSolver solver(p);
  const SolverResult& r = solver.solve(Eigen::Vector3d::Zero(), MatrixXd::Zero(2, p.horizon));
  ASSERT_EQ(r.status, SolverStatus::Converged);
  ASSERT_GT(r.outerIterations, 1) << "the test needs multiplier updates";
  // costHistory: the initial nominal and every accepted step.
  const long nominals = static_cast<long>(r.costHistory.size());
  EXPECT_EQ(counting->calcDiffCalls, nominals * p.horizon);
  // Derivative evaluations also count the multiplier updates (at most one per outer iteration
  // but the last; an outer iteration that only tightens the tolerance has none), which reuse
  // the Jacobians.
  const long updates = r.timing.derivativeEvaluations - nominals;
  EXPECT_GE(updates, 1);
  EXPECT_LE(updates, r.outerIterations - 1);
}
