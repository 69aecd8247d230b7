// What the solver evaluates: the dynamics Jacobians and the constraint derivatives once per
// nominal trajectory (the initial one and each accepted step), not again when only the
// multipliers change.
#include <gtest/gtest.h>

#include <vector>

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

// Forwards to a constraint, counting its derivative evaluations and those repeated at a knot's
// previous state (the same nominal: multiplier updates keep it).
class CountingConstraint final : public Constraint {
 public:
  CountingConstraint(std::shared_ptr<Constraint> inner, int horizon)
      : calls(horizon + 1, 0), lastState(horizon + 1), inner_(std::move(inner)) {}
  int count() const override { return inner_->count(); }
  bool dependsOnControl() const override { return inner_->dependsOnControl(); }
  std::unique_ptr<ConstraintData> createData(int n, int m) const override {
    return inner_->createData(n, m);
  }
  void calc(ConstraintData& data, int k, const ConstVectorRef& x,
            const ConstVectorRef& u) const override {
    inner_->calc(data, k, x, u);
  }
  void calcDiff(ConstraintData& data, int k, const ConstVectorRef& x,
                const ConstVectorRef& u) const override {
    ++calls[k];
    if (lastState[k].size() == x.size() && lastState[k] == x) ++repeats;
    lastState[k] = x;
    inner_->calcDiff(data, k, x, u);
  }
  void onNominalTrajectory(const ConstMatrixRef& states, const ConstMatrixRef& controls) override {
    ++refreshes;
    inner_->onNominalTrajectory(states, controls);
  }
  void onNominalStep(const ConstMatrixRef& states, const ConstMatrixRef& controls) override {
    ++steps;
    inner_->onNominalStep(states, controls);
  }
  long refreshes = 0, steps = 0;
  mutable std::vector<long> calls;
  mutable std::vector<Eigen::VectorXd> lastState;
  mutable long repeats = 0;

 private:
  std::shared_ptr<Constraint> inner_;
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

TEST(SolverWork, ConstraintDerivativesOncePerNominalTrajectory) {
  OptimalControlProblem p = gpcddp::testing::robotProblem({{1.5, 1.5, 0.5}}, {3, 3, 0});
  ASSERT_EQ(p.constraints.size(), 1u);
  auto counting = std::make_shared<CountingConstraint>(p.constraints[0], p.horizon);
  p.constraints[0] = counting;
  ConstrainedDdpSolver solver(p);
  const SolverResult& r = solver.solve(Eigen::Vector3d::Zero(), MatrixXd::Zero(2, p.horizon));
  ASSERT_EQ(r.status, SolverStatus::Converged);
  ASSERT_GT(r.timing.derivativeEvaluations, static_cast<int>(r.costHistory.size()))
      << "the test needs multiplier updates";
  // A knot's derivatives are evaluated only where its penalty is not flat, and then once per
  // nominal: the multiplier updates reuse them (re-weighting only the penalty terms).
  long total = 0;
  for (long c : counting->calls) total += c;
  EXPECT_GT(total, 0);
  EXPECT_EQ(counting->repeats, 0);
}

// SolverOptions::refreshConstants: the constraints' trajectory constants are refreshed on the
// initial nominal and then at every accepted step, after every subproblem, or never again; at
// every step, the initial nominal is a step too (onNominalStep: a relaxed refresh continues from
// the constraint's current constants).
TEST(SolverWork, TheRefreshPolicyDecidesWhenConstraintConstantsAreRefreshed) {
  using Refresh = SolverOptions::ConstantsRefresh;
  for (Refresh policy : {Refresh::EveryStep, Refresh::EverySubproblem, Refresh::OncePerSolve}) {
    SCOPED_TRACE(static_cast<int>(policy));
    OptimalControlProblem p = gpcddp::testing::robotProblem({{1.5, 1.5, 0.5}}, {3, 3, 0});
    auto counting = std::make_shared<CountingConstraint>(p.constraints[0], p.horizon);
    p.constraints[0] = counting;
    SolverOptions o;
    o.refreshConstants = policy;
    ConstrainedDdpSolver solver(p, o);
    const SolverResult& r = solver.solve(Eigen::Vector3d::Zero(), MatrixXd::Zero(2, p.horizon));
    ASSERT_EQ(r.status, SolverStatus::Converged);
    ASSERT_GT(r.outerIterations, 1);
    const long nominals = static_cast<long>(r.costHistory.size());  // initial + accepted steps
    switch (policy) {
      case Refresh::EveryStep:
        EXPECT_EQ(counting->steps, nominals);
        EXPECT_EQ(counting->refreshes, 0);
        break;
      case Refresh::EverySubproblem:
        EXPECT_EQ(counting->refreshes, 1 + r.outerIterations);
        EXPECT_EQ(counting->steps, 0);
        break;
      case Refresh::OncePerSolve:
        EXPECT_EQ(counting->refreshes, 1);
        EXPECT_EQ(counting->steps, 0);
        break;
    }
  }
}
