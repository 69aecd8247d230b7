// The block-structured backward pass against the dense one on the same gPC problem: the solver
// with the gPC dynamics as they are, and with their Jacobian block structure hidden.
#include <gtest/gtest.h>

#include "gpcddp/ddp/constrained_ddp_solver.hpp"
#include "gpcddp/ddp/gpc/chance_constraint.hpp"
#include "gpcddp/ddp/gpc/gpc_cost.hpp"
#include "gpcddp/ddp/gpc/gpc_dynamics.hpp"
#include "gpcddp/ddp/jacobian_blocks.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"

using namespace gpcddp::ddp;
using gpcddp::uq::RandomVariable;

namespace {

// The gPC dynamics with their Jacobian block structure hidden: the solver then takes its dense
// products, the reference for the block-structured backward pass.
class StructureHidingDynamics final : public DynamicsModel {
 public:
  explicit StructureHidingDynamics(std::shared_ptr<const DynamicsModel> inner)
      : inner_(std::move(inner)) {}
  int stateSize() const override { return inner_->stateSize(); }
  int controlSize() const override { return inner_->controlSize(); }
  std::unique_ptr<DynamicsData> createData() const override { return inner_->createData(); }
  void calc(DynamicsData& d, const ConstVectorRef& x, const ConstVectorRef& u) const override {
    inner_->calc(d, x, u);
  }
  void calcDiff(DynamicsData& d, const ConstVectorRef& x, const ConstVectorRef& u) const override {
    inner_->calcDiff(d, x, u);
    d.fxBlocks = JacobianBlocks();
  }

 private:
  std::shared_ptr<const DynamicsModel> inner_;
};

}  // namespace

TEST(GpcCddp, BlockStructuredBackwardPassGivesTheDenseSolution) {
  // A receding-horizon-sized robot problem (H = 10) from mid-course, with an obstacle whose
  // chance constraint is active at the solution.
  const auto system = std::make_shared<GpcSystem>(
      std::make_shared<WheeledRobot>(0.02),
      std::vector<RandomVariable>(3, RandomVariable::normalFromVariance(0.2, 1.5e-3)),
      std::vector<UncertainInitialState>{}, GpcSettings{2, {3, 3, 3}});
  const int N = 10;
  auto constraints = std::make_shared<GpcChanceConstraints>(
      system, std::vector<int>{0, 1}, std::vector<BallObstacle>{{Eigen::Vector2d(1.3, 1.0), 0.15}},
      0.95, std::make_shared<GaussianScaling>(), N);
  auto solve = [&](std::shared_ptr<const DynamicsModel> dynamics) {
    OptimalControlProblem p;
    p.dynamics = std::move(dynamics);
    p.cost = makeExpectedCost(*system, Eigen::Vector3d(10, 10, 0).asDiagonal(),
                              Eigen::Vector3d(100, 100, 0).asDiagonal(),
                              5e-3 * MatrixXd::Identity(2, 2), Eigen::Vector3d(3, 3, 0));
    p.constraints.push_back(constraints);
    p.controlLower = VectorXd::Constant(2, -100);
    p.controlUpper = VectorXd::Constant(2, 100);
    p.horizon = N;
    ConstrainedDdpSolver solver(p);
    return solver.solve(system->initialCoefficients(Eigen::Vector3d(0.5, 0.4, 0.8)),
                        MatrixXd::Constant(2, N, 20.0));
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
