// The library's numerical differences: the wrapper's Jacobians against the models' analytic ones,
// the checker catching wrong and unwritten derivatives, and a gPC CDDP solve over the wrapper
// reaching the analytic model's solution.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "../support/reference_problems.hpp"
#include "gpcddp/ddp/constrained_ddp_solver.hpp"
#include "gpcddp/ddp/gpc/gpc_dynamics.hpp"
#include "gpcddp/ddp/models/quadrotor.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"
#include "gpcddp/ddp/numdiff_model.hpp"

using namespace gpcddp::ddp;

namespace {

// The robot's sizes, names and calc(), for the test models below to vary its Jacobians.
class RobotStep : public ParametricModel {
 public:
  int stateSize() const override { return 3; }
  int controlSize() const override { return 2; }
  int parameterSize() const override { return 3; }
  std::vector<std::string> parameterNames() const override { return robot_.parameterNames(); }
  std::vector<std::string> stateNames() const override { return robot_.stateNames(); }
  void calc(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& z,
            VectorRef next) const override {
    robot_.calc(x, u, z, next);
  }

 protected:
  WheeledRobot robot_{0.02};
};

// The robot with calc() alone: its Jacobians come from the wrapper.
class StepOnlyRobot final : public RobotStep {};

// The robot with one Jacobian entry wrong by `error`, or (error = 0) with fx written only where
// it is non-zero at the nominal point (the stale-entry mistake the contract forbids).
class FaultyRobot final : public RobotStep {
 public:
  explicit FaultyRobot(double error) : error_(error) {}
  void calcDiff(const ConstVectorRef& x, const ConstVectorRef& u, const ConstVectorRef& z,
                MatrixRef fx, MatrixRef fu, MatrixRef fz) const override {
    if (error_ != 0.0) {
      robot_.calcDiff(x, u, z, fx, fu, fz);
      fx(0, 2) += error_;
      return;
    }
    MatrixXd full(3, 3);
    robot_.calcDiff(x, u, z, full, fu, fz);
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        if (full(i, j) != 0.0) fx(i, j) = full(i, j);
  }

 private:
  double error_;
};

}  // namespace

TEST(NumDiffModel, GivesAModelWithStepAloneItsJacobians) {
  const Eigen::Vector3d x(0.3, -0.1, 0.7), z(0.21, 0.19, 0.2);
  const Eigen::Vector2d u(30, 20);
  MatrixXd fx(3, 3), fu(3, 2), fz(3, 3), nfx(3, 3), nfu(3, 2), nfz(3, 3);
  EXPECT_THROW(StepOnlyRobot().calcDiff(x, u, z, fx, fu, fz), std::logic_error);
  WheeledRobot(0.02).calcDiff(x, u, z, fx, fu, fz);
  NumDiffModel(std::make_shared<StepOnlyRobot>()).calcDiff(x, u, z, nfx, nfu, nfz);
  EXPECT_LT((nfx - fx).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((nfu - fu).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((nfz - fz).cwiseAbs().maxCoeff(), 1e-6 * (1 + fz.cwiseAbs().maxCoeff()));
}

TEST(NumDiffModel, JacobiansMatchTheAnalyticOnes) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  const auto robot = std::make_shared<WheeledRobot>(0.02);
  const auto quad = std::make_shared<Quadrotor>(0.02);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector3d x(U(rng), U(rng), 3 * U(rng)), z(0.2 + 0.05 * U(rng), 0.2, 0.21);
    const Eigen::Vector2d u(100 * U(rng), 100 * U(rng));
    const NumDiffModel numeric(robot);
    MatrixXd fx(3, 3), fu(3, 2), fz(3, 3), nfx(3, 3), nfu(3, 2), nfz(3, 3);
    robot->calcDiff(x, u, z, fx, fu, fz);
    numeric.calcDiff(x, u, z, nfx, nfu, nfz);
    EXPECT_LT((nfx - fx).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((nfu - fu).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((nfz - fz).cwiseAbs().maxCoeff(), 1e-6 * (1 + fz.cwiseAbs().maxCoeff()));
    VectorXd xq(12), uq = VectorXd::Constant(4, 1.2 + 0.5 * U(rng));
    for (int i = 0; i < 12; ++i) xq[i] = 0.5 * U(rng);
    const Eigen::Vector2d zq(Quadrotor::kMeanDrag, Quadrotor::kMeanLift);
    MatrixXd qx(12, 12), qu(12, 4), qz(12, 2), nqx(12, 12), nqu(12, 4), none(0, 0);
    quad->calcDiff(xq, uq, zq, qx, qu, qz);
    NumDiffModel(quad).calcDiff(xq, uq, zq, nqx, nqu, none);  // df/dzeta not asked for
    EXPECT_LT((nqx - qx).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((nqu - qu).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST(NumDiffModel, CheckerFindsWrongAndUnwrittenDerivatives) {
  const Eigen::Vector3d x(0.3, -0.1, 0.7), z(0.21, 0.19, 0.2), w(0.5, -1.0, 0.25);
  const Eigen::Vector2d u(30, 20);
  const DerivativeCheck good = checkDerivatives(WheeledRobot(0.02), x, u, z, w);
  EXPECT_LT(good.worst(), 1e-8);
  EXPECT_GE(good.hxx, 0.0);  // checked: the robot has Hessian products
  const DerivativeCheck wrong = checkDerivatives(FaultyRobot(1e-4), x, u, z, w);
  EXPECT_NEAR(wrong.fx, 1e-4, 1e-8);
  EXPECT_LT(wrong.fu, 1e-8);
  EXPECT_EQ(wrong.hxx, -1.0);  // not checked: no Hessian products
  const DerivativeCheck stale = checkDerivatives(FaultyRobot(0.0), x, u, z, w);
  EXPECT_EQ(stale.fx, std::numeric_limits<double>::infinity());
  EXPECT_THROW(checkDerivatives(WheeledRobot(0.02), x, Eigen::Vector3d::Zero(), z, w),
               std::invalid_argument);
  EXPECT_THROW(NumDiffModel(nullptr), std::invalid_argument);
  EXPECT_THROW(NumDiffModel(std::make_shared<WheeledRobot>(0.02), 0.0), std::invalid_argument);
}

// The robot's gPC cycle over the wrapper (Gauss–Newton DDP, no Hessian products) reaches the
// analytic model's first-order point.
TEST(NumDiffModel, GpcCddpOverTheWrapperReachesTheAnalyticSolution) {
  auto systemOver = [](std::shared_ptr<const ParametricModel> model) {
    return std::make_shared<GpcSystem>(
        std::move(model),
        std::vector<gpcddp::uq::RandomVariable>(
            3, gpcddp::uq::RandomVariable::normalFromVariance(0.2, 1.5e-3)),
        std::vector<UncertainInitialState>{}, GpcSettings{2, {3, 3, 3}});
  };
  const auto analytic = systemOver(std::make_shared<WheeledRobot>(0.02));
  const auto numeric =
      systemOver(std::make_shared<NumDiffModel>(std::make_shared<WheeledRobot>(0.02)));
  ConstrainedDdpSolver a(gpcddp::testing::robotGpcCycleProblem(analytic));
  ConstrainedDdpSolver b(gpcddp::testing::robotGpcCycleProblem(numeric));
  const SolverResult ra =
      a.solve(gpcddp::testing::robotCycleStart(*analytic), gpcddp::testing::robotCycleControls());
  const SolverResult rb =
      b.solve(gpcddp::testing::robotCycleStart(*numeric), gpcddp::testing::robotCycleControls());
  ASSERT_EQ(ra.status, SolverStatus::Converged) << toString(ra.status);
  ASSERT_EQ(rb.status, SolverStatus::Converged) << toString(rb.status);
  EXPECT_NEAR(rb.cost, ra.cost, 1e-5 * std::abs(ra.cost));
  EXPECT_LT((rb.states - ra.states).cwiseAbs().maxCoeff(), 1e-2);
}
