// Linear-quadratic problems: against the discrete Riccati recursion (unconstrained) and a dense
// projected-gradient solve of the condensed QP (box-constrained).
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "gpcddp/ddp/constrained_ddp_solver.hpp"
#include "gpcddp/ddp/linear_dynamics.hpp"
#include "gpcddp/ddp/quadratic_tracking_cost.hpp"

using namespace gpcddp::ddp;

namespace {

struct LqData {
  MatrixXd a, b, q, qf, r;
  VectorXd x0;
  int horizon;
};

LqData makeLq() {
  LqData d;
  d.a.resize(3, 3);
  d.a << 1.0, 0.1, 0.0, 0.0, 1.0, 0.1, 0.05, 0.0, 0.98;
  d.b.resize(3, 2);
  d.b << 0.0, 0.01, 0.1, 0.0, 0.02, 0.1;
  d.q = MatrixXd::Zero(3, 3);
  d.q.diagonal() << 1.0, 0.5, 0.2;
  d.qf = 10 * MatrixXd::Identity(3, 3);
  d.r = MatrixXd::Zero(2, 2);
  d.r.diagonal() << 0.1, 0.2;
  d.x0 = VectorXd(3);
  d.x0 << 1.0, -2.0, 0.5;
  d.horizon = 25;
  return d;
}

OptimalControlProblem makeProblem(const LqData& d, double bound) {
  OptimalControlProblem p;
  p.dynamics = std::make_shared<LinearDynamics>(d.a, d.b);
  p.cost = std::make_shared<QuadraticTrackingCost>(d.q, d.qf, d.r, MatrixXd::Zero(3, 1));
  p.controlLower = VectorXd::Constant(2, -bound);
  p.controlUpper = VectorXd::Constant(2, bound);
  p.horizon = d.horizon;
  return p;
}

}  // namespace

TEST(LinearQuadratic, OneIterationMatchesRiccati) {
  const LqData d = makeLq();
  ConstrainedDdpSolver solver(makeProblem(d, std::numeric_limits<double>::infinity()));
  const SolverResult& res = solver.solve(d.x0, MatrixXd::Zero(2, d.horizon));
  EXPECT_EQ(res.status, SolverStatus::Converged);
  EXPECT_EQ(res.iterations, 1);
  // Riccati: P_N = Qf, K_k = -(R + B'PB)^{-1} B'PA, P_k = Q + A'PA + A'PB K_k.
  std::vector<MatrixXd> gains(d.horizon);
  MatrixXd P = d.qf;
  for (int k = d.horizon - 1; k >= 0; --k) {
    gains[k] = -(d.r + d.b.transpose() * P * d.b).ldlt().solve(d.b.transpose() * P * d.a);
    P = d.q + d.a.transpose() * P * d.a + d.a.transpose() * P * d.b * gains[k];
    P = 0.5 * (P + P.transpose()).eval();
  }
  VectorXd x = d.x0;
  double cost = 0;
  for (int k = 0; k < d.horizon; ++k) {
    const VectorXd u = gains[k] * x;
    EXPECT_LT((res.controls.col(k) - u).cwiseAbs().maxCoeff(), 1e-9) << "k=" << k;
    EXPECT_LT((res.states.col(k) - x).cwiseAbs().maxCoeff(), 1e-9) << "k=" << k;
    EXPECT_LT((res.gains[k] - gains[k]).cwiseAbs().maxCoeff(), 1e-9) << "k=" << k;
    cost += 0.5 * x.dot(d.q * x) + 0.5 * u.dot(d.r * u);
    x = d.a * x + d.b * u;
  }
  cost += 0.5 * x.dot(d.qf * x);
  // Optimal cost = 1/2 x0' P_0 x0.
  EXPECT_NEAR(res.cost, 0.5 * d.x0.dot(P * d.x0), 1e-9);
  EXPECT_NEAR(res.cost, cost, 1e-9);
  EXPECT_EQ(res.maxViolation, 0.0);
}

TEST(LinearQuadratic, BoxConstrainedMatchesCondensedProjectedGradient) {
  const LqData d = makeLq();
  const double bound = 1.5;
  ConstrainedDdpSolver solver(makeProblem(d, bound));
  const SolverResult& res = solver.solve(d.x0, MatrixXd::Zero(2, d.horizon));
  EXPECT_EQ(res.status, SolverStatus::Converged);

  // Condensed QP in U (stacked u_0..u_{N-1}): x_k = A^k x0 + sum_j A^{k-1-j} B u_j.
  const int N = d.horizon, n = 3, m = 2;
  MatrixXd gamma = MatrixXd::Zero(n * (N + 1), m * N), phi(n * (N + 1), n);
  phi.topRows(n).setIdentity();
  for (int k = 1; k <= N; ++k) {
    phi.middleRows(n * k, n) = d.a * phi.middleRows(n * (k - 1), n);
    gamma.block(n * k, 0, n, m * N) = d.a * gamma.block(n * (k - 1), 0, n, m * N);
    gamma.block(n * k, m * (k - 1), n, m) = d.b;
  }
  MatrixXd qbar = MatrixXd::Zero(n * (N + 1), n * (N + 1));
  for (int k = 0; k < N; ++k) qbar.block(n * k, n * k, n, n) = d.q;
  qbar.block(n * N, n * N, n, n) = d.qf;
  MatrixXd rbar = MatrixXd::Zero(m * N, m * N);
  for (int k = 0; k < N; ++k) rbar.block(m * k, m * k, m, m) = d.r;
  const MatrixXd h = gamma.transpose() * qbar * gamma + rbar;
  const VectorXd g = gamma.transpose() * qbar * phi * d.x0;
  // Accelerated projected gradient (FISTA) to a projected-gradient residual of 1e-13.
  const double lipschitz = Eigen::SelfAdjointEigenSolver<MatrixXd>(h).eigenvalues().maxCoeff();
  VectorXd u = VectorXd::Zero(m * N), y = u, prev = u;
  double t = 1;
  for (int it = 0; it < 200000; ++it) {
    prev = u;
    u = (y - (h * y + g) / lipschitz).cwiseMax(-bound).cwiseMin(bound);
    const double tNext = 0.5 * (1 + std::sqrt(1 + 4 * t * t));
    y = u + ((t - 1) / tNext) * (u - prev);
    t = tNext;
    const VectorXd residual = u - (u - (h * u + g)).cwiseMax(-bound).cwiseMin(bound);
    if (residual.cwiseAbs().maxCoeff() < 1e-13) break;
  }
  int saturated = 0;
  for (int k = 0; k < N; ++k) {
    EXPECT_LT((res.controls.col(k) - u.segment(m * k, m)).cwiseAbs().maxCoeff(), 1e-6) << "k=" << k;
    saturated += (u.segment(m * k, m).cwiseAbs().array() > bound - 1e-9).count();
  }
  EXPECT_GT(saturated, 0) << "the bound must be active for this test to mean anything";
  EXPECT_LE(res.controls.cwiseAbs().maxCoeff(), bound);
  EXPECT_NEAR(res.cost,
              0.5 * u.dot(h * u) + g.dot(u) + 0.5 * d.x0.dot(phi.transpose() * qbar * phi * d.x0),
              1e-8);
}
