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

TEST(GpcCddp, BlockStructuredBackwardPassGivesTheDenseStep) {
  // The same iterations with and without the block structure: the first backward passes and
  // line searches agree to rounding (the products differ only in summation order), so after a
  // few iterations the controls, gains and feedforward terms do too.
  using namespace gpcddp::testing;
  const auto system = paperRobotGpcSystem();
  auto solve = [&](std::shared_ptr<const DynamicsModel> dynamics) {
    SolverOptions options;
    options.maxIterations = 3;
    ConstrainedDdpSolver solver(robotGpcCycleProblem(system, std::move(dynamics)), options);
    return solver.solve(robotCycleStart(*system), robotCycleControls());
  };
  const auto gpc = std::make_shared<GpcDynamics>(system);
  const SolverResult blocks = solve(gpc);
  const SolverResult dense = solve(std::make_shared<StructureHidingDynamics>(gpc));
  ASSERT_EQ(blocks.iterations, 3);
  ASSERT_EQ(dense.iterations, 3);
  EXPECT_GT(blocks.multipliers.maxCoeff() + blocks.maxViolation, 0.0)
      << "the chance constraint should matter";
  EXPECT_NEAR(blocks.cost, dense.cost, 1e-10 * std::abs(dense.cost));
  EXPECT_LT((blocks.controls - dense.controls).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((blocks.feedforward - dense.feedforward).cwiseAbs().maxCoeff(), 1e-8);
  for (std::size_t k = 0; k < blocks.gains.size(); ++k)
    EXPECT_LT((blocks.gains[k] - dense.gains[k]).cwiseAbs().maxCoeff(),
              1e-8 * (1.0 + dense.gains[k].cwiseAbs().maxCoeff()));
}
