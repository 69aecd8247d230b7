// Chance constraint G = (r + sqrt(s l(Sigma) + eps^2))^2 - |zbar - c|^2, l = lambda_max or its
// Schatten-norm bound: value against an independent 2x2 closed form, gradient and Hessian against
// finite differences for both, and the degenerate cases (Sigma = 0, near zero, repeated
// eigenvalues).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <random>

#include "../support/reference_problems.hpp"
#include "finite_difference.hpp"
#include "gpcddp/ddp/gpc/chance_constraint.hpp"
#include "gpcddp/ddp/models/quadrotor.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"

using namespace gpcddp::ddp;
using gpcddp::testing::centralDifference;
using gpcddp::uq::RandomVariable;

namespace {

using gpcddp::testing::paperRobotGpcSystem;

GpcChanceConstraints robotConstraints(const std::shared_ptr<GpcSystem>& system, double eps = 1e-4,
                                      int boundOrder = GpcChanceConstraints::kDefaultBoundOrder) {
  GpcChanceConstraints c(system, {0, 1},
                         {{Eigen::Vector2d(1.0, 0.5), 0.3}, {Eigen::Vector2d(-0.5, 0.2), 0.2}},
                         0.95, std::make_shared<GaussianScaling>(), eps);
  c.setBoundOrder(boundOrder);
  return c;
}

VectorXd randomCoefficients(const GpcSystem& system, std::mt19937& rng, double spread) {
  std::normal_distribution<double> N01;
  VectorXd X(system.expandedSize());
  for (int i = 0; i < X.size(); ++i) X[i] = (i % system.terms() == 0 ? 1.0 : spread) * N01(rng);
  return X;
}

void expectDerivativesMatch(const GpcChanceConstraints& c, const VectorXd& X, double h,
                            double tolGrad, double tolHess) {
  const int n = static_cast<int>(X.size()), rows = c.count();
  const VectorXd u = VectorXd::Zero(2);
  const auto dData = evaluateConstraint(c, 3, X, u);
  const ConstraintData& d = *dData;
  const MatrixXd fd = centralDifference(
      [&](const VectorXd& xx, VectorXd& g) { g = constraintValues(c, 3, xx, u); }, X, rows, h);
  EXPECT_LT((d.gx - fd).cwiseAbs().maxCoeff(), tolGrad) << "analytic\n" << d.gx << "\nfd\n" << fd;
  for (int row = 0; row < rows; ++row) {
    const MatrixXd fdH = centralDifference(
        [&](const VectorXd& xx, VectorXd& grad) {
          grad = evaluateConstraint(c, 3, xx, u)->gx.row(row).transpose();
        },
        X, n, h);
    EXPECT_LT((d.gxx[row] - fdH).cwiseAbs().maxCoeff(), tolHess) << "row " << row;
    EXPECT_LT((d.gxx[row] - d.gxx[row].transpose()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

}  // namespace

TEST(ChanceConstraint, ValueMatchesClosedFormEigenvalues) {
  const auto system = paperRobotGpcSystem();
  std::mt19937 rng(1);
  const VectorXd X = randomCoefficients(*system, rng, 0.1);
  const MatrixXd sigma = system->covariance(X, {0, 1});
  // 2x2 eigenvalues in closed form.
  const double tr = sigma.trace(), det = sigma.determinant();
  const double lambdaMax = 0.5 * tr + std::sqrt(0.25 * tr * tr - det);
  const double lambdaMin = tr - lambdaMax;
  const double s = GaussianScaling::chiSquareQuantile(0.95, 2);
  EXPECT_NEAR(s, 5.991464547107979, 1e-12);  // published chi2inv(0.95, 2)
  const double schatten8 = std::pow(std::pow(lambdaMax, 8) + std::pow(lambdaMin, 8), 1.0 / 8);
  EXPECT_GE(schatten8, lambdaMax);
  EXPECT_LE(schatten8, std::pow(2.0, 1.0 / 8) * lambdaMax);
  for (const auto& [order, bound] : {std::pair{0, lambdaMax}, std::pair{8, schatten8}}) {
    auto c = robotConstraints(system, 1e-4, order);
    const double rho = std::sqrt(s * bound + 1e-8);
    const Eigen::Vector2d mean(X[system->index(0, 0)], X[system->index(1, 0)]);
    const double d0 = (mean - Eigen::Vector2d(1.0, 0.5)).norm(),
                 d1 = (mean - Eigen::Vector2d(-0.5, 0.2)).norm();
    VectorXd g(2);
    g = constraintValues(c, 3, X, VectorXd::Zero(2));  // the distance form (default)
    EXPECT_NEAR(g[0], 0.3 + rho - d0, 1e-12) << "order " << order;
    EXPECT_NEAR(g[1], 0.2 + rho - d1, 1e-12) << "order " << order;
    c.setForm(ObstacleForm::Squared);
    g = constraintValues(c, 3, X, VectorXd::Zero(2));
    EXPECT_NEAR(g[0], std::pow(0.3 + rho, 2) - d0 * d0, 1e-12) << "order " << order;
    EXPECT_NEAR(g[1], std::pow(0.2 + rho, 2) - d1 * d1, 1e-12) << "order " << order;
    EXPECT_NEAR(c.confidenceRadius(3, X), rho, 1e-14) << "order " << order;
  }
}

TEST(ChanceConstraint, GradientAndHessianMatchFiniteDifferences) {
  const auto system = paperRobotGpcSystem();
  for (const ObstacleForm form : {ObstacleForm::Distance, ObstacleForm::Squared})
    for (int order : {0, 2, 8}) {
      auto c = robotConstraints(system, 1e-4, order);
      c.setForm(form);
      std::mt19937 rng(2);
      for (int trial = 0; trial < 5; ++trial)
        expectDerivativesMatch(c, randomCoefficients(*system, rng, 0.1), 1e-6, 1e-7, 1e-5);
    }
}

TEST(ChanceConstraint, SchattenBoundIsSmoothWhereLambdaMaxIsRepeated) {
  // Sigma = 0.0025 I plus a perturbation of 1e-9: lambda_max is not differentiable there, the
  // Schatten bound is, and its Hessian matches finite differences (step 1e-6, well across the
  // eigenvalue crossing).
  const auto system = paperRobotGpcSystem();
  const auto c = robotConstraints(system);
  VectorXd X = system->deterministicCoefficients(Eigen::Vector3d(0.2, 0.1, 0.0));
  X[system->index(0, 1)] = 0.05;
  X[system->index(1, 2)] = 0.05;
  X[system->index(0, 3)] = 1e-5;
  const MatrixXd sigma = system->covariance(X, {0, 1});
  Eigen::SelfAdjointEigenSolver<MatrixXd> eig(sigma);
  ASSERT_LT(eig.eigenvalues()[1] - eig.eigenvalues()[0], 1e-9);
  expectDerivativesMatch(c, X, 1e-6, 1e-7, 1e-4);
}

TEST(ChanceConstraint, NearZeroCovarianceStillMatchesFiniteDifferences) {
  // Sigma ~ 1e-8: rho is dominated by the eps smoothing, derivatives stay bounded and exact.
  const auto system = paperRobotGpcSystem();
  const auto c = robotConstraints(system);
  std::mt19937 rng(3);
  const VectorXd X = randomCoefficients(*system, rng, 1e-4);
  expectDerivativesMatch(c, X, 1e-8, 1e-6, 1e-3);
}

TEST(ChanceConstraint, ZeroCovarianceIsFiniteAndConservative) {
  const auto system = paperRobotGpcSystem();
  auto c = robotConstraints(system);
  c.setForm(ObstacleForm::Squared);
  const VectorXd X = system->deterministicCoefficients(Eigen::Vector3d(0.2, 0.1, 0.0));
  VectorXd g(2);
  g = constraintValues(c, 1, X, VectorXd::Zero(2));
  EXPECT_NEAR(g[0],
              std::pow(0.3 + 1e-4, 2) -
                  (Eigen::Vector2d(0.2, 0.1) - Eigen::Vector2d(1.0, 0.5)).squaredNorm(),
              1e-15);
  const auto dData = evaluateConstraint(c, 1, X, VectorXd::Zero(2));
  const ConstraintData& d = *dData;
  EXPECT_TRUE(d.gx.allFinite());
  EXPECT_TRUE(d.gxx[0].allFinite() && d.gxx[1].allFinite());
  // Only the means move G at Sigma = 0 (first order): gradient on the higher terms is zero.
  for (int j = 1; j < system->terms(); ++j) EXPECT_EQ(d.gx(0, system->index(0, j)), 0.0);
  EXPECT_NEAR(d.gx(0, system->index(0, 0)), -2 * (0.2 - 1.0), 1e-15);
}

TEST(ChanceConstraint, RepeatedEigenvalueGivesASubgradientAndBoundedHessian) {
  // lambda_max at Sigma = sigma^2 I: the direction X -> (1 + t) X (higher terms only) scales
  // lambda smoothly by (1 + t)^2, so the directional derivative is exact there.
  const auto system = paperRobotGpcSystem();
  const auto c = robotConstraints(system, 1e-4, 0);
  VectorXd X = system->deterministicCoefficients(Eigen::Vector3d(0.2, 0.1, 0.0));
  X[system->index(0, 1)] = 0.05;  // x along xi_1
  X[system->index(1, 2)] = 0.05;  // y along xi_2: Sigma = 0.0025 I
  const MatrixXd sigma = system->covariance(X, {0, 1});
  ASSERT_NEAR(sigma(0, 0), sigma(1, 1), 1e-16);
  ASSERT_NEAR(sigma(0, 1), 0.0, 1e-16);
  const auto dData = evaluateConstraint(c, 2, X, VectorXd::Zero(2));
  const ConstraintData& d = *dData;
  EXPECT_TRUE(d.gx.allFinite());
  EXPECT_TRUE(d.gxx[0].allFinite());
  EXPECT_LT(d.gxx[0].cwiseAbs().maxCoeff(), 1e8);
  VectorXd direction = VectorXd::Zero(X.size());
  for (int i = 0; i < 2; ++i)
    for (int j = 1; j < system->terms(); ++j)
      direction[system->index(i, j)] = X[system->index(i, j)];
  const double h = 1e-6;
  VectorXd gp(2), gm(2);
  gp = constraintValues(c, 2, X + h * direction, VectorXd::Zero(2));
  gm = constraintValues(c, 2, X - h * direction, VectorXd::Zero(2));
  EXPECT_NEAR(d.gx.row(0).dot(direction), (gp[0] - gm[0]) / (2 * h), 1e-7);
}

TEST(ChanceConstraint, SphericalObstacleForTheQuadrotor) {
  const auto system = gpcddp::testing::paperQuadrotorGpcSystem();
  GpcChanceConstraints c(system, {0, 1, 2}, {{Eigen::Vector3d(1.0, -1.0, 1.0), 0.4}}, 0.95,
                         std::make_shared<GaussianScaling>());
  EXPECT_EQ(c.scalingPerKnot().size(), 0);  // chi2inv(0.95, 3) at every knot until a refresh
  c.onNominalTrajectory(MatrixXd::Zero(system->expandedSize(), 11), MatrixXd::Zero(4, 10));
  EXPECT_EQ(c.scalingPerKnot().size(), 11);
  EXPECT_NEAR(c.scalingPerKnot()[0], 7.814727903251178, 1e-12);  // chi2inv(0.95, 3)
  for (int order : {0, 8}) {
    c.setBoundOrder(order);
    c.setForm(order == 0 ? ObstacleForm::Squared : ObstacleForm::Distance);
    std::mt19937 rng(4);
    expectDerivativesMatch(c, randomCoefficients(*system, rng, 0.1), 1e-6, 1e-7, 1e-5);
  }
}

TEST(ChanceConstraint, RejectsBadConfiguration) {
  const auto system = paperRobotGpcSystem();
  auto scaling = std::make_shared<GaussianScaling>();
  EXPECT_THROW(GpcChanceConstraints(system, {0, 1}, {{Eigen::Vector2d(1, 1), 0.3}}, 1.0, scaling),
               std::invalid_argument);
  EXPECT_THROW(GpcChanceConstraints(system, {0, 1}, {{Eigen::Vector2d(1, 1), -0.3}}, 0.9, scaling),
               std::invalid_argument);
  EXPECT_THROW(
      GpcChanceConstraints(system, {0, 1}, {{Eigen::Vector3d(1, 1, 1), 0.3}}, 0.9, scaling),
      std::invalid_argument);
  EXPECT_THROW(GpcChanceConstraints(system, {0, 1}, {}, 0.9, scaling), std::invalid_argument);
  GpcChanceConstraints c(system, {0, 1}, {{Eigen::Vector2d(1, 1), 0.3}}, 0.9, scaling);
  EXPECT_THROW(c.setBoundOrder(1), std::invalid_argument);
  EXPECT_THROW(c.setBoundOrder(33), std::invalid_argument);
  for (const double beta : {0.0, -0.1, 1.5, std::nan("")})
    EXPECT_THROW(c.setScalingRelaxation(beta), std::invalid_argument) << beta;
}

namespace {
// A scaling source that returns the value it was set to at every knot.
class SetScaling final : public ConfidenceScaling {
 public:
  void compute(const GpcSystem&, const std::vector<int>&, const ConstMatrixRef&, double,
               VectorRef s) override {
    s.setConstant(value);
  }
  std::string name() const override { return "set"; }
  double value = 0.0;
};
}  // namespace

// Relaxation beta: each accepted step (onNominalStep) moves s the fraction beta of the way to
// the source's value, from chi2inv(p, 2) at construction; a nominal (onNominalTrajectory) takes
// the source's value; beta = 1 is the plain refresh either way. Repeated steps converge
// geometrically to the source's value: s_k - v = (1 - beta)^k (s_0 - v).
TEST(ChanceConstraint, RelaxedRefreshMovesPartOfTheWay) {
  const auto system = paperRobotGpcSystem();
  auto source = std::make_shared<SetScaling>();
  GpcChanceConstraints c(system, {0, 1}, {{Eigen::Vector2d(1, 1), 0.3}}, 0.95, source);
  const double chi2 = 5.991464547107979;    // chi2inv(0.95, 2)
  ASSERT_EQ(c.scalingPerKnot().size(), 0);  // chi2 at every knot until the first refresh
  const MatrixXd states = MatrixXd::Zero(system->expandedSize(), 5);
  const MatrixXd controls = MatrixXd::Zero(2, 4);
  c.setScalingRelaxation(0.25);
  source->value = 8.0;
  for (int k = 1; k <= 3; ++k) {
    c.onNominalStep(states, controls);
    EXPECT_NEAR(c.scalingPerKnot()[1], 8.0 + std::pow(0.75, k) * (chi2 - 8.0), 1e-12) << k;
  }
  source->value = 7.0;
  c.onNominalTrajectory(states, controls);
  EXPECT_EQ(c.scalingPerKnot(), VectorXd::Constant(5, 7.0));
  c.setScalingRelaxation(1.0);
  source->value = 6.5;
  c.onNominalStep(states, controls);
  EXPECT_EQ(c.scalingPerKnot(), VectorXd::Constant(5, 6.5));
}
