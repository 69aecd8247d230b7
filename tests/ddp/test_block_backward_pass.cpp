// The block-structured backward pass against the dense one on the same gPC problem: the solver
// with the gPC dynamics as they are, and with their Jacobian block structure hidden.
#include <gtest/gtest.h>

#include "../support/forwarding_dynamics.hpp"
#include "../support/reference_problems.hpp"
#include "gpcddp/ddp/constrained_ddp_solver.hpp"
#include "gpcddp/ddp/jacobian_blocks.hpp"

using namespace gpcddp::ddp;

namespace {

// The solver then takes its dense products: the reference for the block-structured ones.
class StructureHidingDynamics final : public gpcddp::testing::ForwardingDynamics {
 public:
  using ForwardingDynamics::ForwardingDynamics;
  void calcDiff(DynamicsData& d, const ConstVectorRef& x, const ConstVectorRef& u) const override {
    ForwardingDynamics::calcDiff(d, x, u);
    d.fxBlocks = JacobianBlocks();
  }
};

}  // namespace

TEST(GpcCddp, BlockStructuredBackwardPassGivesTheDenseSolution) {
  using namespace gpcddp::testing;
  const auto system = paperRobotGpcSystem();
  auto solve = [&](std::shared_ptr<const DynamicsModel> dynamics) {
    ConstrainedDdpSolver solver(robotGpcCycleProblem(system, std::move(dynamics)));
    return solver.solve(robotCycleStart(*system), robotCycleControls());
  };
  const auto gpc = std::make_shared<GpcDynamics>(system);
  const SolverResult blocks = solve(gpc);
  const SolverResult dense = solve(std::make_shared<StructureHidingDynamics>(gpc));
  ASSERT_EQ(blocks.status, SolverStatus::Converged) << toString(blocks.status);
  ASSERT_EQ(dense.status, SolverStatus::Converged) << toString(dense.status);
  EXPECT_GT(blocks.multipliers.maxCoeff(), 0.0) << "the chance constraint should be active";
  EXPECT_NEAR(blocks.cost, dense.cost, 1e-10 * std::abs(dense.cost));
  EXPECT_LT((blocks.controls - dense.controls).cwiseAbs().maxCoeff(), 1e-8);
}
