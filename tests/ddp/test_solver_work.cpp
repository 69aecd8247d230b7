// What the solver evaluates: the dynamics Jacobians once per nominal trajectory (the initial one
// and each accepted step), not again when only the multipliers change.
#include <gtest/gtest.h>

#include "../support/reference_problems.hpp"
#include "gpcddp/ddp/constrained_ddp_solver.hpp"

using namespace gpcddp::ddp;

namespace {

class CountingDynamics final : public DynamicsModel {
 public:
  explicit CountingDynamics(std::shared_ptr<const DynamicsModel> inner)
      : inner_(std::move(inner)) {}
  int stateSize() const override { return inner_->stateSize(); }
  int controlSize() const override { return inner_->controlSize(); }
  std::unique_ptr<DynamicsData> createData() const override { return inner_->createData(); }
  void calc(DynamicsData& d, const ConstVectorRef& x, const ConstVectorRef& u) const override {
    inner_->calc(d, x, u);
  }
  void calcDiff(DynamicsData& d, const ConstVectorRef& x, const ConstVectorRef& u) const override {
    ++calcDiffCalls;
    inner_->calcDiff(d, x, u);
  }
  mutable long calcDiffCalls = 0;

 private:
  std::shared_ptr<const DynamicsModel> inner_;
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
