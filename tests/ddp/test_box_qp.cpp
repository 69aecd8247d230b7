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

TEST(BoxQp, SolveFreeSolvesTheFreeBlockAndZeroesTheClamped) {
  // The gain system of the backward pass: H_ff Y_f = R_f, Y_c = 0, against an LDLT solve of the
  // free block alone, for m = 1..4 and both all-free and partly clamped solutions.
  std::mt19937 rng(21);
  std::normal_distribution<double> N01;
  for (int m = 1; m <= 4; ++m)
    for (int trial = 0; trial < 20; ++trial) {
      MatrixXd a(m, m);
      for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = N01(rng);
      const MatrixXd h = a * a.transpose() + 0.5 * MatrixXd::Identity(m, m);
      VectorXd q(m);
      for (int i = 0; i < m; ++i) q[i] = 3.0 * N01(rng);
      // Half of the trials with a box tight enough to clamp some variables.
      const double bound = trial % 2 == 0 ? 1e3 : 0.3;
      const VectorXd lo = VectorXd::Constant(m, -bound), up = VectorXd::Constant(m, bound);
      BoxQpSolver qp(m);
      VectorXd x = VectorXd::Zero(m);
      ASSERT_NE(qp.solve(h, q, lo, up, x).status,
                gpcddp::ddp::BoxQpResult::Status::HessianNotPositiveDefinite);
      MatrixXd rhs(m, 30);
      for (Eigen::Index i = 0; i < rhs.size(); ++i) rhs.data()[i] = N01(rng);
      MatrixXd y = rhs;
      qp.solveFree(y);
      std::vector<int> freeIdx;
      for (int i = 0; i < m; ++i)
        if (qp.freeMask()[i] != 0.0) freeIdx.push_back(i);
      const int f = static_cast<int>(freeIdx.size());
      MatrixXd expected = MatrixXd::Zero(m, 30);
      if (f > 0) {
        MatrixXd hff(f, f), rf(f, 30);
        for (int i = 0; i < f; ++i) {
          rf.row(i) = rhs.row(freeIdx[i]);
          for (int j = 0; j < f; ++j) hff(i, j) = h(freeIdx[i], freeIdx[j]);
        }
        const MatrixXd yf = hff.ldlt().solve(rf);
        for (int i = 0; i < f; ++i) expected.row(freeIdx[i]) = yf.row(i);
      }
      EXPECT_LT((y - expected).cwiseAbs().maxCoeff(),
                1e-12 * (1.0 + expected.cwiseAbs().maxCoeff()))
          << "m = " << m << ", " << f << " free";
    }
}
