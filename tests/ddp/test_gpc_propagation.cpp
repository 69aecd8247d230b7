// The robot's gPC mean and covariance under a fixed control sequence against a brute-force Monte
// Carlo of the true model (2 * 10^5 samples), over 60 steps; the error falls with the degree r.
#include <gtest/gtest.h>

#include <random>

#include "gpcddp/ddp/gpc/gpc_dynamics.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"

using namespace gpcddp::ddp;
using gpcddp::uq::RandomVariable;

namespace {

constexpr int kSteps = 60;
constexpr int kSamples = 200000;

struct Moments {
  std::vector<Eigen::Vector3d> mean;
  std::vector<Eigen::Matrix3d> cov;
};

// About 2 m/s with a slowly varying turn rate: the spread reaches decimetres by knot 60.
Eigen::Vector2d control(int k) {
  return Eigen::Vector2d(10.5 + 1.0 * std::sin(0.1 * k), 9.5);
}

Moments monteCarlo(const WheeledRobot& robot, const RandomVariable& p) {
  std::mt19937_64 engine(2024);
  Moments m;
  m.mean.assign(kSteps + 1, Eigen::Vector3d::Zero());
  m.cov.assign(kSteps + 1, Eigen::Matrix3d::Zero());
  std::vector<Eigen::Vector3d> sum(kSteps + 1, Eigen::Vector3d::Zero());
  std::vector<Eigen::Matrix3d> sum2(kSteps + 1, Eigen::Matrix3d::Zero());
  for (int i = 0; i < kSamples; ++i) {
    const Eigen::Vector3d zeta(p.sample(engine), p.sample(engine), p.sample(engine));
    Eigen::VectorXd x = Eigen::Vector3d::Zero(), next(3);
    for (int k = 1; k <= kSteps; ++k) {
      robot.calc(x, control(k - 1), zeta, next);
      x = next;
      sum[k] += x;
      sum2[k] += x * x.transpose();
    }
  }
  for (int k = 1; k <= kSteps; ++k) {
    m.mean[k] = sum[k] / kSamples;
    m.cov[k] = sum2[k] / kSamples - m.mean[k] * m.mean[k].transpose();
  }
  return m;
}

// The gPC moments of degree r on the tensor rule of `points` per dimension, or (sparseLevel > 0)
// on the Smolyak grid of that level and rule sequence.
Moments gpc(int degree, int points, int sparseLevel = 0,
            gpcddp::uq::SparseSequence sequence = gpcddp::uq::SparseSequence::Nested) {
  const RandomVariable p = RandomVariable::normalFromVariance(0.2, 1.5e-3);
  GpcSettings settings{degree, std::vector<int>(3, points)};
  if (sparseLevel > 0) {
    settings.quadrature = QuadratureKind::Smolyak;
    settings.sparseLevel = sparseLevel;
    settings.sparseSequence = sequence;
  }
  const auto system = std::make_shared<GpcSystem>(std::make_shared<WheeledRobot>(0.02),
                                                  std::vector<RandomVariable>(3, p),
                                                  std::vector<UncertainInitialState>{}, settings);
  const GpcDynamics f(system);
  auto data = f.createData();
  Eigen::VectorXd X = system->initialCoefficients(Eigen::Vector3d::Zero());
  Moments m;
  m.mean.assign(kSteps + 1, Eigen::Vector3d::Zero());
  m.cov.assign(kSteps + 1, Eigen::Matrix3d::Zero());
  for (int k = 1; k <= kSteps; ++k) {
    f.calc(*data, X, control(k - 1));
    X = data->xNext;
    m.mean[k] = system->mean(X);
    m.cov[k] = system->covariance(X);
  }
  return m;
}

}  // namespace

TEST(GpcPropagation, RobotMomentsAgreeWithBruteForceMonteCarloAndImproveWithDegree) {
  const WheeledRobot robot(0.02);
  const Moments mc = monteCarlo(robot, RandomVariable::normalFromVariance(0.2, 1.5e-3));
  std::vector<Moments> byDegree;
  for (int r = 1; r <= 4; ++r) byDegree.push_back(gpc(r, 8));
  // Position-std error at the last knot, relative, for r = 1..3.
  std::vector<double> stdError;
  for (int r = 1; r <= 3; ++r) {
    const Moments& g = byDegree[r - 1];
    double worst = 0;
    for (int i = 0; i < 2; ++i)
      worst = std::max(
          worst, std::abs(std::sqrt(g.cov[kSteps](i, i)) / std::sqrt(mc.cov[kSteps](i, i)) - 1));
    stdError.push_back(worst);
  }
  for (int r = 1; r <= 3; ++r)
    std::printf("r = %d: position-std error at knot 60 = %.4f\n", r, stdError[r - 1]);
  EXPECT_LT(stdError[1], stdError[0]);
  EXPECT_LT(stdError[2], stdError[1]);
  // r = 3 within the statistical error plus the truncation error (estimated by r = 4 - r = 3)
  // at every knot, for mean and covariance entries.
  const Moments& g3 = byDegree[2];
  const Moments& g4 = byDegree[3];
  for (int k = 1; k <= kSteps; ++k) {
    for (int i = 0; i < 3; ++i) {
      const double se = std::sqrt(mc.cov[k](i, i) / kSamples);
      EXPECT_LE(std::abs(g3.mean[k][i] - mc.mean[k][i]),
                4 * se + 2 * std::abs(g4.mean[k][i] - g3.mean[k][i]) + 1e-12)
          << "mean k=" << k << " i=" << i;
      for (int j = 0; j < 3; ++j) {
        // Standard error of a sample covariance ~ sqrt((S_ii S_jj + S_ij^2) / M) for near-Gaussian
        // data, doubled for the heavier tails here.
        const double seCov =
            2 * std::sqrt((mc.cov[k](i, i) * mc.cov[k](j, j) + mc.cov[k](i, j) * mc.cov[k](i, j)) /
                          kSamples);
        EXPECT_LE(std::abs(g3.cov[k](i, j) - mc.cov[k](i, j)),
                  4 * seCov + 2 * std::abs(g4.cov[k](i, j) - g3.cov[k](i, j)) + 1e-14)
            << "cov k=" << k << " (" << i << "," << j << ")";
      }
    }
  }
  // And the bound means something: by knot 60 the spread is large.
  EXPECT_GT(std::sqrt(mc.cov[kSteps](0, 0)), 0.05);
  EXPECT_LT(stdError[2], 0.10);
}

// Sobol' indices of the gPC from its coefficients against the Saltelli (first-order) and
// Jansen (total) Monte Carlo estimators on the true model, at knot 30 of the same controls: at
// r = 6 within four of the estimators' standard errors plus twice the truncation estimate
// |S(r = 6) - S(r = 5)|, for both position coordinates; the interaction of the tread with the
// wheel radii (the total index of d in y) converges from below as r grows.
TEST(GpcPropagation, RobotSobolIndicesAgreeWithMonteCarloEstimatorsOfTheTrueModel) {
  constexpr int kKnot = 30, kBase = 20000, d = 3;
  const RandomVariable p = RandomVariable::normalFromVariance(0.2, 1.5e-3);
  const auto robot = std::make_shared<WheeledRobot>(0.02);
  auto indicesAtDegree = [&](int r) {
    const auto system = std::make_shared<GpcSystem>(robot, std::vector<RandomVariable>(3, p),
                                                    std::vector<UncertainInitialState>{},
                                                    GpcSettings{r, std::vector<int>(3, 10)});
    const GpcDynamics f(system);
    auto data = f.createData();
    Eigen::VectorXd X = system->initialCoefficients(Eigen::Vector3d::Zero());
    for (int k = 0; k < kKnot; ++k) {
      f.calc(*data, X, control(k));
      X = data->xNext;
    }
    return system->sobolIndices(X);
  };
  const gpcddp::uq::SobolIndices r3 = indicesAtDegree(3), r5 = indicesAtDegree(5),
                                 gpcIndices = indicesAtDegree(6);

  auto position = [&](const Eigen::Vector3d& zeta) {
    Eigen::VectorXd x = Eigen::Vector3d::Zero(), next(3);
    for (int k = 0; k < kKnot; ++k) {
      robot->calc(x, control(k), zeta, next);
      x = next;
    }
    return Eigen::Vector2d(x[0], x[1]);
  };
  std::mt19937_64 engine(7);
  std::vector<Eigen::Vector3d> A(kBase), B(kBase);
  for (int i = 0; i < kBase; ++i)
    for (int a = 0; a < d; ++a) {
      A[i][a] = p.sample(engine);
      B[i][a] = p.sample(engine);
    }
  std::vector<Eigen::Vector2d> fA(kBase), fB(kBase);
  for (int i = 0; i < kBase; ++i) {
    fA[i] = position(A[i]);
    fB[i] = position(B[i]);
  }
  for (int out = 0; out < 2; ++out) {
    double mean = 0.0, var = 0.0;
    for (int i = 0; i < kBase; ++i) mean += (fA[i][out] + fB[i][out]) / (2.0 * kBase);
    for (int i = 0; i < kBase; ++i)
      var += (std::pow(fA[i][out] - mean, 2) + std::pow(fB[i][out] - mean, 2)) / (2.0 * kBase);
    for (int a = 0; a < d; ++a) {
      // AB_a: A with column a from B.
      double s1 = 0.0, s1sq = 0.0, st = 0.0, stsq = 0.0;
      for (int i = 0; i < kBase; ++i) {
        Eigen::Vector3d mixed = A[i];
        mixed[a] = B[i][a];
        const double fAB = position(mixed)[out];
        const double first = fB[i][out] * (fAB - fA[i][out]);
        const double total = 0.5 * std::pow(fA[i][out] - fAB, 2);
        s1 += first;
        s1sq += first * first;
        st += total;
        stsq += total * total;
      }
      s1 /= kBase;
      st /= kBase;
      const double seFirst = std::sqrt((s1sq / kBase - s1 * s1) / kBase) / var;
      const double seTotal = std::sqrt((stsq / kBase - st * st) / kBase) / var;
      const double truncFirst = std::abs(gpcIndices.first(out, a) - r5.first(out, a));
      const double truncTotal = std::abs(gpcIndices.total(out, a) - r5.total(out, a));
      EXPECT_NEAR(gpcIndices.first(out, a), s1 / var, 4 * seFirst + 2 * truncFirst)
          << "first, output " << out << ", germ " << a << " (se " << seFirst << ")";
      EXPECT_NEAR(gpcIndices.total(out, a), st / var, 4 * seTotal + 2 * truncTotal)
          << "total, output " << out << ", germ " << a << " (se " << seTotal << ")";
      if (out == 1 && a == 0) {
        EXPECT_LT(std::abs(gpcIndices.total(1, 0) - st / var), std::abs(r3.total(1, 0) - st / var));
      }
    }
  }
  // Not a trivial split: no germ alone nor no germ at all for the along-track coordinate.
  EXPECT_GT(gpcIndices.total.row(0).minCoeff(), 0.05);
  EXPECT_LT(gpcIndices.total.row(0).maxCoeff(), 0.95);
}

// The robot's r = 2 propagation over 60 knots on Smolyak grids against the 8-point tensor rule
// (512 nodes): the position spread's error falls with the level. The nested (Genz-Keister)
// grids are far closer than Gauss grids of the same level (measured, levels 3-8: 10 %, 5.4 %,
// 0.8 %, 0.2 %, 0.1 %, 0.01 % against 62 %, 17 %, 2.6 %, 1.8 %, 1.0 %, 0.2 %): Gauss grids'
// weights are large and of both signs (their sum of magnitudes is 61 at d = 6, level 3, against
// 3.7 nested), so the nonlinear dynamics' aliasing is amplified. The 3-point tensor rule (27
// nodes): 3.9 %.
TEST(GpcPropagation, SparseGridMomentsConvergeToTheTensorRule) {
  const Moments ref = gpc(2, 8);
  auto worst = [&](const Moments& g) {
    double e = 0.0;
    for (int k = 1; k <= kSteps; ++k)
      for (int i = 0; i < 2; ++i)
        e = std::max(e, std::abs(std::sqrt(g.cov[k](i, i) / ref.cov[k](i, i)) - 1.0));
    return e;
  };
  using gpcddp::uq::SparseSequence;
  const double e3 = worst(gpc(2, 0, 3)), e5 = worst(gpc(2, 0, 5)), e7 = worst(gpc(2, 0, 7));
  EXPECT_GT(e3, e5);
  EXPECT_GT(e5, e7);
  EXPECT_LT(e7, 0.002);
  for (int L = 3; L <= 7; L += 2)
    EXPECT_LT(worst(gpc(2, 0, L)), 0.5 * worst(gpc(2, 0, L, SparseSequence::Gauss))) << L;
  EXPECT_LT(worst(gpc(2, 0, 7, SparseSequence::Gauss)), 0.015);
  // The means agree far better than the spreads.
  const Moments g7 = gpc(2, 0, 7);
  for (int k = 1; k <= kSteps; ++k)
    EXPECT_LT((g7.mean[k] - ref.mean[k]).head(2).norm(),
              0.05 * std::sqrt(ref.cov[k].trace()) + 1e-12)
        << k;
}
