// Projected-Newton box QP against a brute-force enumeration of every active set.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "gpcddp/ddp/box_qp.hpp"

using Eigen::MatrixXd;
using Eigen::VectorXd;
using gpcddp::ddp::BoxQpSolver;

namespace {

// Tries all 3^m patterns (free / at lower / at upper), keeps the feasible KKT point.
VectorXd bruteForceBoxQp(const MatrixXd& h, const VectorXd& q, const VectorXd& lo,
                         const VectorXd& up) {
  const int m = static_cast<int>(q.size());
  int patterns = 1;
  for (int i = 0; i < m; ++i) patterns *= 3;
  double best = std::numeric_limits<double>::infinity();
  VectorXd bestX = VectorXd::Zero(m);
  for (int pat = 0; pat < patterns; ++pat) {
    VectorXd x(m);
    std::vector<int> freeIdx;
    int code = pat;
    for (int i = 0; i < m; ++i, code /= 3) {
      const int s = code % 3;
      if (s == 0) freeIdx.push_back(i);
      x[i] = s == 1 ? lo[i] : s == 2 ? up[i] : 0.0;
    }
    const int f = static_cast<int>(freeIdx.size());
    if (f > 0) {
      MatrixXd hff(f, f);
      VectorXd rhs(f);
      for (int a = 0; a < f; ++a) {
        rhs[a] = -q[freeIdx[a]];
        for (int j = 0; j < m; ++j)
          if (std::find(freeIdx.begin(), freeIdx.end(), j) == freeIdx.end())
            rhs[a] -= h(freeIdx[a], j) * x[j];
        for (int b = 0; b < f; ++b) hff(a, b) = h(freeIdx[a], freeIdx[b]);
      }
      const VectorXd xf = hff.ldlt().solve(rhs);
      for (int a = 0; a < f; ++a) x[freeIdx[a]] = xf[a];
    }
    if (((x - lo).array() < -1e-12).any() || ((x - up).array() > 1e-12).any()) continue;
    const double value = 0.5 * x.dot(h * x) + q.dot(x);
    if (value < best) {
      best = value;
      bestX = x;
    }
  }
  return bestX;
}

}  // namespace

TEST(BoxQp, MatchesBruteForceOnRandomProblems) {
  std::mt19937 rng(3);
  std::normal_distribution<double> N01;
  for (int m = 1; m <= 5; ++m) {
    for (int trial = 0; trial < 40; ++trial) {
      MatrixXd a(m, m);
      for (int i = 0; i < m * m; ++i) a.data()[i] = N01(rng);
      const MatrixXd h = a * a.transpose() + 0.1 * MatrixXd::Identity(m, m);
      VectorXd q(m), lo(m), up(m);
      for (int i = 0; i < m; ++i) {
        q[i] = 3 * N01(rng);
        lo[i] = -std::abs(N01(rng));
        up[i] = std::abs(N01(rng));
      }
      BoxQpSolver qp(m);
      VectorXd x = VectorXd::Zero(m);
      const auto res = qp.solve(h, q, lo, up, x);
      EXPECT_NE(res.status, gpcddp::ddp::BoxQpResult::Status::HessianNotPositiveDefinite);
      const VectorXd ref = bruteForceBoxQp(h, q, lo, up);
      EXPECT_LT((x - ref).cwiseAbs().maxCoeff(), 1e-9) << "m=" << m << " trial=" << trial;
      // The free-subspace solve gives the unconstrained Newton step restricted to free rows.
      for (int i = 0; i < m; ++i) {
        const bool atBound = std::abs(x[i] - lo[i]) < 1e-12 || std::abs(x[i] - up[i]) < 1e-12;
        if (qp.freeMask()[i] == 1.0) {
          EXPECT_FALSE(atBound && std::abs((h * x + q)[i]) > 1e-8);
        }
      }
    }
  }
}

TEST(BoxQp, DetectsIndefiniteHessian) {
  BoxQpSolver qp(2);
  MatrixXd h(2, 2);
  h << 1, 0, 0, -1;
  VectorXd x = VectorXd::Zero(2);
  const auto res = qp.solve(h, VectorXd::Constant(2, 0.1), VectorXd::Constant(2, -1),
                            VectorXd::Constant(2, 1), x);
  EXPECT_EQ(res.status, gpcddp::ddp::BoxQpResult::Status::HessianNotPositiveDefinite);
}
