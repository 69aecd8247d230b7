// The gPC problem builder: what it makes of its settings (the parts of the problem, the back-off,
// the default s(p) source, the target handle).
#include <gtest/gtest.h>

#include <initializer_list>
#include <stdexcept>

#include "gpcddp/ddp/gpc/state_bound_chance_constraint.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"
#include "gpcddp/gpc/gpc_problem.hpp"
#include "gpcddp/gpc/measurement_noise.hpp"

using namespace gpcddp;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// A named namespace: the unity build (sanitized CI) joins this file with tests/mpc/test_mpc.cpp,
// whose anonymous namespace has its own vec().
namespace gpc_problem_test {

// Dynamic vectors from a list (assigning fixed-size temporaries to VectorXd trips a GCC 12
// -Warray-bounds false positive under AVX).
VectorXd vec(std::initializer_list<double> values) {
  VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

std::shared_ptr<const ddp::GpcSystem> robot() {
  return std::make_shared<ddp::GpcSystem>(
      std::make_shared<ddp::WheeledRobot>(0.02),
      std::vector(3, uq::RandomVariable::normalFromVariance(0.2, 1.5e-3)),
      std::vector<ddp::UncertainInitialState>{}, ddp::GpcSettings{2, {3, 3, 3}});
}

gpc::GpcProblemSettings settings() {
  gpc::GpcProblemSettings s;
  s.stateWeight = MatrixXd::Identity(3, 3);
  s.terminalWeight = 10 * MatrixXd::Identity(3, 3);
  s.controlWeight = 1e-2 * MatrixXd::Identity(2, 2);
  s.target = vec({3, 3, 0});
  s.controlLower = VectorXd::Constant(2, -10);
  s.controlUpper = VectorXd::Constant(2, 10);
  s.positions = {0, 1};
  s.obstacles = {{vec({1.0, 0.6}), 0.3}};
  s.stateBounds = {{2, -1.0, 1.0}};
  s.probability = 0.9;
  return s;
}


TEST(GpcProblem, AssemblesTheExpandedProblemWithTheBackOff) {
  gpc::GpcProblemSettings s = settings();
  s.margin = 0.05;
  s.scalingRelaxation = 0.5;
  s.boundOrder = 0;
  const gpc::GpcProblem p(robot(), s, 12);
  EXPECT_NO_THROW(p.problem().validate());
  EXPECT_EQ(p.horizon(), 12);
  EXPECT_EQ(p.problem().stateSize(), 30);         // n (K+1) = 3 x 10
  ASSERT_EQ(p.problem().constraints.size(), 2u);  // the obstacles, then the state bounds
  ASSERT_NE(p.constraints(), nullptr);
  EXPECT_EQ(p.problem().constraints[0], p.constraints());
  EXPECT_DOUBLE_EQ(p.constraints()->obstacles()[0].radius, 0.35);  // grown by the margin
  EXPECT_EQ(p.constraints()->probability(), 0.9);
  EXPECT_EQ(p.constraints()->scalingRelaxation(), 0.5);
  EXPECT_EQ(p.constraints()->boundOrder(), 0);
  // Without a source: chi2inv(p, dim), shared with the constraints.
  EXPECT_NE(dynamic_cast<const ddp::GaussianScaling*>(p.scaling().get()), nullptr);
  EXPECT_NE(dynamic_cast<const ddp::GpcStateBoundConstraints*>(p.problem().constraints[1].get()),
            nullptr);
  EXPECT_EQ(p.problem().controlUpper, VectorXd::Constant(2, 10));
}

TEST(GpcProblem, SetTargetMovesTheMeanTermsOfTheExpectedCost) {
  gpc::GpcProblemSettings s = settings();
  s.obstacles.clear();
  s.stateBounds.clear();
  gpc::GpcProblem p(robot(), s, 5);
  EXPECT_EQ(p.constraints(), nullptr);
  EXPECT_EQ(p.scaling(), nullptr);
  EXPECT_TRUE(p.problem().constraints.empty());
  // The cost of standing at the target is the control cost only.
  const ddp::GpcSystem& system = p.system();
  const VectorXd at = system.deterministicCoefficients(vec({1, 2, 0}));
  const VectorXd u = VectorXd::Zero(2);
  const double away = ddp::costValue(*p.problem().cost, 0, 5, at, u);
  p.setTarget(vec({1, 2, 0}));
  EXPECT_GT(away, 0.0);
  EXPECT_EQ(ddp::costValue(*p.problem().cost, 0, 5, at, u), 0.0);
  EXPECT_THROW(p.setTarget(VectorXd::Zero(2)), std::invalid_argument);
  // Moved, the handles still reach the problem's parts.
  gpc::GpcProblem moved = std::move(p);
  moved.setTarget(vec({3, 3, 0}));
  EXPECT_EQ(ddp::costValue(*moved.problem().cost, 0, 5, at, u), away);
}

TEST(GpcProblem, MeasurementNoiseGermsForTheNoisyStatesOnly) {
  const auto states = gpc::measurementNoiseStates(vec({0.0, 0.02, 0.1}));
  ASSERT_EQ(states.size(), 2u);
  EXPECT_EQ(states[0].stateIndex, 1);
  EXPECT_EQ(states[1].stateIndex, 2);
  EXPECT_DOUBLE_EQ(states[1].variable.variance(), 0.01);
  EXPECT_EQ(states[0].variable.mean(), 0.0);
  EXPECT_TRUE(gpc::measurementNoiseStates(VectorXd()).empty());
}

}  // namespace gpc_problem_test
