// The tracking cost against its formula evaluated entry by entry, for a weight with off-diagonal
// entries (the n x n product path) and a diagonal one (applied as its diagonal).
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "gpcddp/ddp/quadratic_tracking_cost.hpp"

using namespace gpcddp::ddp;

namespace {

double formula(const MatrixXd& a, const VectorXd& dx) {
  double sum = 0.0;
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j) sum += dx[i] * a(i, j) * dx[j];
  return 0.5 * sum;
}

VectorXd formulaGradient(const MatrixXd& a, const VectorXd& dx) {
  VectorXd g = VectorXd::Zero(a.rows());
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j) g[i] += a(i, j) * dx[j];
  return g;
}

void expectCostMatchesFormula(const MatrixXd& a, const MatrixXd& aFinal, const MatrixXd& r,
                              const VectorXd& uRef = VectorXd()) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-2, 2);
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(r.rows()), N = 4;
  MatrixXd desired(n, N + 1);
  for (int i = 0; i < desired.size(); ++i) desired.data()[i] = U(rng);
  QuadraticTrackingCost cost(a, aFinal, r, desired);
  const VectorXd reference = uRef.size() > 0 ? uRef : VectorXd(VectorXd::Zero(m));
  if (uRef.size() > 0) cost.setControlReference(uRef);
  const auto data = cost.createData(n, m);
  CostData& d = *data;
  for (int k = 0; k < N; ++k) {
    VectorXd x(n), u(m);
    for (int i = 0; i < n; ++i) x[i] = U(rng);
    for (int i = 0; i < m; ++i) u[i] = U(rng);
    const VectorXd dx = x - desired.col(k);
    const VectorXd du = u - reference;
    const double expected = formula(a, dx) + formula(r, du);
    EXPECT_NEAR(cost.running(k, x, u), expected, 1e-13 * (1.0 + std::abs(expected)));
    cost.calc(d, k, x, u);
    EXPECT_EQ(d.value, cost.running(k, x, u));
    cost.calcDiff(d, k, x, u);
    EXPECT_LT((d.lx - formulaGradient(a, dx)).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((d.lu - formulaGradient(r, du)).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_EQ(d.lxx, a);
    EXPECT_EQ(d.luu, r);
    EXPECT_EQ(d.lux, MatrixXd::Zero(m, n));
  }
  VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = U(rng);
  const VectorXd dx = x - desired.col(N);
  EXPECT_NEAR(cost.terminal(x), formula(aFinal, dx), 1e-13 * (1.0 + formula(aFinal, dx)));
  cost.calcTerminal(d, x);
  EXPECT_EQ(d.value, cost.terminal(x));
  cost.calcDiffTerminal(d, x);
  EXPECT_LT((d.lx - formulaGradient(aFinal, dx)).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_EQ(d.lxx, aFinal);
}

}  // namespace

TEST(QuadraticTrackingCost, DiagonalWeightsMatchTheFormula) {
  MatrixXd a = MatrixXd::Zero(5, 5), aFinal = MatrixXd::Zero(5, 5), r = MatrixXd::Zero(2, 2);
  a.diagonal() << 1.0, 0.0, 2.5, 3.0, 0.1;  // a zero weight too
  aFinal.diagonal() << 10.0, 20.0, 0.0, 5.0, 1.0;
  r.diagonal() << 0.01, 0.02;
  expectCostMatchesFormula(a, aFinal, r);
}

TEST(QuadraticTrackingCost, FullSymmetricWeightsMatchTheFormula) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  auto spd = [&](int n) {
    MatrixXd b(n, n);
    for (int i = 0; i < b.size(); ++i) b.data()[i] = U(rng);
    return MatrixXd(b * b.transpose() + 0.1 * MatrixXd::Identity(n, n));
  };
  expectCostMatchesFormula(spd(5), spd(5), spd(2));
}

// The control reference u_r: R weighs u - u_r (the formula with the shifted control), for the
// diagonal and the full weight paths; a wrong size or a non-finite entry is refused.
TEST(QuadraticTrackingCost, ControlReferenceShiftsTheControlTerm) {
  MatrixXd a = MatrixXd::Identity(3, 3), r = MatrixXd::Zero(2, 2);
  r.diagonal() << 0.1, 0.3;
  const VectorXd uRef = (VectorXd(2) << 1.14777, -0.5).finished();
  expectCostMatchesFormula(a, 10.0 * a, r, uRef);
  MatrixXd rFull(2, 2);
  rFull << 0.4, 0.1, 0.1, 0.2;
  expectCostMatchesFormula(a, 10.0 * a, rFull, uRef);

  QuadraticTrackingCost cost(a, a, r, VectorXd::Zero(3));
  // At u = u_r and x on the target the running cost and its control gradient vanish.
  cost.setControlReference(uRef);
  const auto data = cost.createData(3, 2);
  CostData& d = *data;
  EXPECT_EQ(cost.running(0, VectorXd::Zero(3), uRef), 0.0);
  cost.calc(d, 0, VectorXd::Zero(3), uRef);
  EXPECT_EQ(d.value, cost.running(0, VectorXd::Zero(3), uRef));
  cost.calcDiff(d, 0, VectorXd::Zero(3), uRef);
  EXPECT_EQ(d.lu, VectorXd::Zero(2));
  EXPECT_THROW(cost.setControlReference(VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(cost.setControlReference(
                   (VectorXd(2) << 0.0, std::numeric_limits<double>::quiet_NaN()).finished()),
               std::invalid_argument);
}
