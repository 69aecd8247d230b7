// The library's receding-horizon controller (mpc/receding_horizon_controller.hpp) on problems
// with an independent answer: on a linear-quadratic problem every cycle's control is the
// finite-horizon LQR feedback of the measured state (Riccati recursion over H), whatever the
// warm start; the reset policy defines the solve's initial state; the budgets, the shifted warm
// starts and the refusals.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <limits>

#include "../support/reference_problems.hpp"
#include "gpcddp/ddp/linear_dynamics.hpp"
#include "gpcddp/ddp/quadratic_tracking_cost.hpp"
#include "gpcddp/mpc/receding_horizon_controller.hpp"

namespace {

using namespace gpcddp;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr int kH = 12;

// A double integrator per axis (dt 0.1), tracking the origin.
ddp::OptimalControlProblem lqProblem(MatrixXd& A, MatrixXd& B, MatrixXd& Q, MatrixXd& R) {
  const double dt = 0.1;
  A = MatrixXd::Identity(4, 4);
  A(0, 2) = A(1, 3) = dt;
  B = MatrixXd::Zero(4, 2);
  B(2, 0) = B(3, 1) = dt;
  Q = VectorXd((VectorXd(4) << 10, 5, 1, 1).finished()).asDiagonal();
  R = 0.1 * MatrixXd::Identity(2, 2);
  ddp::OptimalControlProblem p;
  p.dynamics = std::make_shared<ddp::LinearDynamics>(A, B);
  p.cost = std::make_shared<ddp::QuadraticTrackingCost>(Q, 10 * Q, R, VectorXd::Zero(4));
  const double inf = std::numeric_limits<double>::infinity();
  p.controlLower = VectorXd::Constant(2, -inf);
  p.controlUpper = VectorXd::Constant(2, inf);
  p.horizon = kH;
  return p;
}

// u_0 = K_0 x of the H-step LQR: P_H = Qf, K_k = -(R + B'PB)^{-1} B'PA, P_k = Q + A'PA + A'PB K.
MatrixXd firstLqrGain(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R) {
  MatrixXd P = 10 * Q, K;
  for (int k = kH - 1; k >= 0; --k) {
    K = -(R + B.transpose() * P * B).inverse() * B.transpose() * P * A;
    P = Q + A.transpose() * P * A + A.transpose() * P * B * K;
  }
  return K;
}

TEST(RecedingHorizonController, EveryCycleAppliesTheFiniteHorizonLqrFeedback) {
  MatrixXd A, B, Q, R;
  mpc::RecedingHorizonController controller(lqProblem(A, B, Q, R), ddp::SolverOptions{},
                                            mpc::identityReset(), MatrixXd::Zero(2, kH),
                                            MatrixXd::Zero(2, kH));
  const MatrixXd K = firstLqrGain(A, B, Q, R);
  VectorXd x = (VectorXd(4) << 1.0, -2.0, 0.5, 0.3).finished();
  for (int cycle = 0; cycle < 5; ++cycle) {
    const VectorXd u = controller.control(x);
    const VectorXd expected = K * x;
    EXPECT_LT((u - expected).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + expected.norm()))
        << "cycle " << cycle << ": " << u.transpose() << " vs " << expected.transpose();
    EXPECT_EQ(controller.outcome(), mpc::CycleOutcome::Converged);
    EXPECT_EQ(controller.initialState(), x);
    // The plan's first prediction is the measured state, its next one A x + B u.
    EXPECT_LT((controller.predictedStates().col(1) - (A * x + B * u)).norm(), 1e-12);
    x = A * x + B * u + (VectorXd(4) << 0.02, -0.01, 0.0, 0.01).finished();  // a disturbance
  }
  EXPECT_EQ(controller.cycles(), 5);
  EXPECT_EQ(controller.status(), 0);
}

TEST(RecedingHorizonController, TheResetPolicyDefinesTheSolvesInitialState) {
  MatrixXd A, B, Q, R;
  const VectorXd offset = (VectorXd(4) << 0.5, 0.0, 0.0, -0.2).finished();
  int calls = 0;
  mpc::RecedingHorizonController controller(
      lqProblem(A, B, Q, R), ddp::SolverOptions{},
      [&](const VectorXd& measured, VectorXd& initial) {
        ++calls;
        initial = measured + offset;  // e.g. an estimator's correction
      },
      MatrixXd::Zero(2, kH), MatrixXd::Zero(2, kH));
  const VectorXd x = (VectorXd(4) << 1.0, 1.0, 0.0, 0.0).finished();
  const VectorXd u = controller.control(x);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(controller.initialState(), x + offset);
  const VectorXd expected = firstLqrGain(A, B, Q, R) * (x + offset);
  EXPECT_LT((u - expected).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + expected.norm()));
}

// The first cycle without a plan runs on firstMaxIterations, the next ones on the solver's
// budget, each from the previous plan shifted by one knot.
TEST(RecedingHorizonController, FirstCycleBudgetThenWarmStartsFromTheShiftedPlan) {
  ddp::SolverOptions options;
  options.maxIterations = 50;
  mpc::RecedingHorizonOptions cycle;
  cycle.firstMaxIterations = 2;
  ddp::OptimalControlProblem p =
      gpcddp::testing::robotProblem({{1.0, 0.6, 0.3}}, Eigen::Vector3d(2.0, 1.0, 0.0), 100.0, kH);
  mpc::RecedingHorizonController controller(std::move(p), options, mpc::identityReset(),
                                            MatrixXd::Zero(2, kH), MatrixXd::Zero(2, kH), cycle);
  VectorXd x = VectorXd::Zero(3);
  controller.control(x);
  EXPECT_LE(controller.lastResult().iterations, 2);
  EXPECT_EQ(controller.lastResult().status, ddp::SolverStatus::MaxIterations);
  const MatrixXd firstPlan = controller.plan();
  controller.control(x);  // the same state: the shifted plan is a good start, 50 iterations
  EXPECT_GT(controller.lastResult().iterations, 2);
  EXPECT_EQ(controller.lastResult().status, ddp::SolverStatus::Converged);
  EXPECT_EQ(controller.solver().options().maxIterations, 50);
  // WarmStart itself: the solve's controls shifted by one knot, the last column repeated (the
  // next initial guess); the applied plan shifted, its end the safe control.
  const MatrixXd safe = MatrixXd::Constant(2, kH, -0.5);
  mpc::WarmStart warm(firstPlan, 0, safe);
  EXPECT_EQ(warm.appliedKnots(), kH);
  ddp::SolverResult r = controller.lastResult();
  warm.shiftFrom(firstPlan, kH, r);
  EXPECT_EQ(warm.applied().leftCols(kH - 1), firstPlan.rightCols(kH - 1));
  EXPECT_EQ(warm.applied().col(kH - 1), safe.col(kH - 1));
  EXPECT_EQ(warm.appliedKnots(), kH - 1);
  EXPECT_EQ(warm.controls().leftCols(kH - 1), r.controls.rightCols(kH - 1));
  EXPECT_EQ(warm.controls().col(kH - 1), r.controls.col(kH - 1));
}

// A plan applied as the fallback cycle after cycle is used up knot by knot: after H - 1 shifts
// one planned knot is left, after H none, and every knot past them is the safe control.
TEST(RecedingHorizonController, AFallbackPlanRunsOutAfterItsHorizon) {
  MatrixXd plan(2, kH);
  for (int k = 0; k < kH; ++k) plan.col(k) << k + 1.0, -(k + 1.0);
  const MatrixXd safe = MatrixXd::Zero(2, kH);
  mpc::WarmStart warm(plan, 0, safe);
  ddp::SolverResult r;
  r.controls = plan;
  for (int shifts = 1; shifts <= kH + 2; ++shifts) {
    // The previous plan applied again: it keeps the knots it has left.
    warm.shiftFrom(shifts == 1 ? plan : MatrixXd(warm.applied()),
                   shifts == 1 ? kH : warm.appliedKnots(), r);
    const int left = std::max(0, kH - shifts);
    ASSERT_EQ(warm.appliedKnots(), left) << shifts;
    for (int k = 0; k < kH; ++k)
      EXPECT_EQ(warm.applied()(0, k), k < left ? k + 1.0 + shifts : 0.0) << shifts << " " << k;
  }
}

TEST(RecedingHorizonController, RefusesControlsOfTheWrongShapeAndANullReset) {
  MatrixXd A, B, Q, R;
  auto make = [&](const MatrixXd& initial, const MatrixXd& safe, mpc::ResetPolicy reset) {
    mpc::RecedingHorizonController c(lqProblem(A, B, Q, R), ddp::SolverOptions{}, std::move(reset),
                                     initial, safe);
  };
  try {
    make(MatrixXd::Zero(2, kH - 1), MatrixXd::Zero(2, kH), mpc::identityReset());
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("initialControls must be 2 x 12"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(make(MatrixXd::Zero(2, kH), MatrixXd::Zero(3, kH), mpc::identityReset()),
               std::invalid_argument);
  EXPECT_THROW(make(MatrixXd::Zero(2, kH), MatrixXd::Zero(2, kH), nullptr), std::invalid_argument);
  // Non-finite controls, a safe control outside the bounds, no iterations.
  MatrixXd nan = MatrixXd::Zero(2, kH);
  nan(1, 3) = std::nan("");
  EXPECT_THROW(make(nan, MatrixXd::Zero(2, kH), mpc::identityReset()), std::invalid_argument);
  {
    ddp::OptimalControlProblem bounded = lqProblem(A, B, Q, R);
    bounded.controlLower = VectorXd::Constant(2, -1.0);
    bounded.controlUpper = VectorXd::Constant(2, 1.0);
    try {
      mpc::RecedingHorizonController c(bounded, ddp::SolverOptions{}, mpc::identityReset(),
                                       MatrixXd::Zero(2, kH), MatrixXd::Constant(2, kH, -5.0));
      FAIL() << "a safe control outside the bounds was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("leaves the control bounds"), std::string::npos)
          << e.what();
    }
  }
  ddp::SolverOptions none;
  none.maxIterations = 0;
  EXPECT_THROW(mpc::RecedingHorizonController(lqProblem(A, B, Q, R), none, mpc::identityReset(),
                                              MatrixXd::Zero(2, kH), MatrixXd::Zero(2, kH)),
               std::invalid_argument);
  // A reset that gives a state of another size is refused at the cycle.
  mpc::RecedingHorizonController c(
      lqProblem(A, B, Q, R), ddp::SolverOptions{},
      [](const VectorXd&, VectorXd& initial) { initial = VectorXd::Zero(3); },
      MatrixXd::Zero(2, kH), MatrixXd::Zero(2, kH));
  EXPECT_THROW(c.control(VectorXd::Zero(4)), std::invalid_argument);
}

}  // namespace
