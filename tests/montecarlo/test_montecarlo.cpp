// montecarlo: random streams, order statistics, Clopper–Pearson, the s(p) estimator against
// closed forms, thread-count independence, and sample validation of the robot's gPC prediction.
#include <gtest/gtest.h>

#include <tbb/global_control.h>
#include "../support/carrier_model.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/random/uniform_01.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "gpcddp/ddp/gpc/chance_constraint.hpp"
#include "gpcddp/ddp/gpc/gpc_dynamics.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"
#include "gpcddp/montecarlo/clopper_pearson.hpp"
#include "gpcddp/montecarlo/monte_carlo_scaling.hpp"
#include "gpcddp/montecarlo/random_stream.hpp"
#include "gpcddp/montecarlo/sample_validation.hpp"

using namespace gpcddp::montecarlo;
using gpcddp::ddp::GpcSettings;
using gpcddp::ddp::GpcSystem;
using gpcddp::ddp::UncertainInitialState;
using gpcddp::uq::RandomVariable;

namespace {

double chi2inv(double p, int dim) {
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dim), p);
}

using Carrier = gpcddp::testing::CarrierModel;

std::shared_ptr<GpcSystem> robotSystem() {
  return std::make_shared<GpcSystem>(
      std::make_shared<gpcddp::ddp::WheeledRobot>(0.02),
      std::vector<RandomVariable>(3, RandomVariable::normalFromVariance(0.2, 1.5e-3)),
      std::vector<UncertainInitialState>{}, GpcSettings{2, {}});
}

}  // namespace

TEST(RandomStream, DependsOnlyOnSeedAndIndex) {
  RandomStream a(42, 7), b(42, 7), c(42, 8), d(43, 7);
  bool differC = false, differD = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a(), y = b(), z = c(), w = d();
    EXPECT_EQ(x, y);
    differC |= x != z;
    differD |= x != w;
  }
  EXPECT_TRUE(differC);
  EXPECT_TRUE(differD);
  // Uniform(0,1) through Boost: mean 1/2 and variance 1/12 within 5 standard errors.
  RandomStream s(1, 0);
  boost::random::uniform_01<double> u01;
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double v = u01(s);
    sum += v;
    sum2 += v * v;
  }
  EXPECT_NEAR(sum / n, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(sum2 / n - std::pow(sum / n, 2), 1.0 / 12, 5 * std::sqrt(1.0 / 180 / n));
}

TEST(OrderStatistics, QuantileIsTheExactOrderStatisticWithBinomialRanks) {
  std::vector<double> x(1000);
  for (int i = 0; i < 1000; ++i) x[i] = std::fmod(i * 0.618033988749895, 1.0);
  std::vector<double> sorted = x;
  std::sort(sorted.begin(), sorted.end());
  const QuantileEstimate q = sampleQuantile(x, 0.95, 0.95);
  EXPECT_EQ(q.value, sorted[949]);  // k = ceil(0.95 * 1000) = 950 (1-based)
  // Ranks from an explicit binomial sum (log-space pmf), independent of Boost's cdf.
  auto cdf = [](long m, double p, long j) {
    double sum = 0;
    for (long i = 0; i <= j; ++i)
      sum += std::exp(std::lgamma(m + 1.0) - std::lgamma(i + 1.0) - std::lgamma(m - i + 1.0) +
                      i * std::log(p) + (m - i) * std::log1p(-p));
    return sum;
  };
  const RankInterval ranks = quantileRankInterval(1000, 0.95, 0.95);
  EXPECT_LE(cdf(1000, 0.95, ranks.lower - 1), 0.025);
  EXPECT_GT(cdf(1000, 0.95, ranks.lower), 0.025);
  EXPECT_GE(cdf(1000, 0.95, ranks.upper - 1), 0.975);
  EXPECT_LT(cdf(1000, 0.95, ranks.upper - 2), 0.975);
  EXPECT_EQ(q.lower, sorted[ranks.lower - 1]);
  EXPECT_EQ(q.upper, sorted[ranks.upper - 1]);
  std::vector<double> bad = {1.0, NAN};
  EXPECT_THROW(sampleQuantile(bad, 0.5), std::invalid_argument);
}

TEST(ClopperPearson, MatchesTabulatedIntervals) {
  const ProportionInterval zero = clopperPearson(0, 100);
  EXPECT_EQ(zero.lower, 0.0);
  EXPECT_NEAR(zero.upper, 1 - std::pow(0.025, 0.01), 1e-12);  // closed form for x = 0
  EXPECT_NEAR(zero.upper, 0.0362, 5e-5);
  const ProportionInterval five = clopperPearson(5, 100);
  EXPECT_NEAR(five.estimate, 0.05, 1e-15);
  EXPECT_NEAR(five.lower, 0.0164, 5e-5);
  EXPECT_NEAR(five.upper, 0.1128, 5e-5);
  const ProportionInterval all = clopperPearson(100, 100);
  EXPECT_EQ(all.upper, 1.0);
  EXPECT_NEAR(all.lower, std::pow(0.025, 0.01), 1e-12);
  EXPECT_THROW(clopperPearson(5, 4), std::invalid_argument);
}

// The estimate's 95 % interval holds the exact s(p) at 16 or more of 20 seeds: a 95 % interval
// misses at 5 % of them, so fewer than 16 has probability 0.003 (binomial(20, 0.95)).
template <class Estimate>
void expectCoverageOverSeeds(Estimate&& estimate, double exact) {
  int covered = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const ScalingEstimate e = estimate(seed);
    covered += e.quantile.lower <= exact && exact <= e.quantile.upper;
  }
  EXPECT_GE(covered, 16) << "exact " << exact;
}

TEST(MonteCarloScaling, GaussianPositionGivesChiSquareQuantile) {
  const auto system = robotSystem();
  // z linear in the Gaussian germs: x = 0.1 xi_1 + 0.05 xi_2, y = -0.02 xi_1 + 0.08 xi_3.
  Eigen::VectorXd X = system->deterministicCoefficients(Eigen::Vector3d(1, 2, 0));
  X[system->index(0, 1)] = 0.1;
  X[system->index(0, 2)] = 0.05;
  X[system->index(1, 1)] = -0.02;
  X[system->index(1, 3)] = 0.08;
  auto estimate = [&](std::uint64_t seed) {
    MonteCarloScaling scaling(*system, 50000, seed);
    return scaling.estimate(*system, {0, 1}, X, 0.95);
  };
  const ScalingEstimate e = estimate(1);
  EXPECT_EQ(e.rank, 2);
  EXPECT_NEAR(e.gaussian, 5.991464547107979, 1e-12);
  EXPECT_LT(e.quantile.upper - e.quantile.lower, 0.4);
  expectCoverageOverSeeds(estimate, chi2inv(0.95, 2));
}

TEST(MonteCarloScaling, NonGaussianClosedForms) {
  // z = xi^2 with xi ~ N(0,1): z = He_0 + He_2, mean 1, variance 2, D = (xi^2 - 1)^2 / 2, and
  // P(D <= s) = P(xi^2 <= 1 + sqrt(2 s)) for sqrt(2 s) >= 1: s(p) = (chi2inv(p, 1) - 1)^2 / 2.
  {
    const auto system = std::make_shared<GpcSystem>(
        std::make_shared<Carrier>(), std::vector<RandomVariable>{RandomVariable::normal(0, 1)},
        std::vector<UncertainInitialState>{}, GpcSettings{2, {3}});
    const Eigen::Vector3d X(1.0, 0.0, 1.0);
    auto estimate = [&](std::uint64_t seed) {
      MonteCarloScaling scaling(*system, 50000, seed);
      return scaling.estimate(*system, {0}, X, 0.95);
    };
    expectCoverageOverSeeds(estimate, std::pow(chi2inv(0.95, 1) - 1, 2) / 2);
    EXPECT_NEAR(estimate(1).gaussian, chi2inv(0.95, 1), 1e-12);
  }
  // z = xi with xi ~ U[-1, 1]: D = 3 xi^2, s(p) = 3 p^2.
  {
    const auto system = std::make_shared<GpcSystem>(
        std::make_shared<Carrier>(), std::vector<RandomVariable>{RandomVariable::uniform(-1, 1)},
        std::vector<UncertainInitialState>{}, GpcSettings{1, {2}});
    const Eigen::Vector2d X(0.5, 1.0);
    auto estimate = [&](std::uint64_t seed) {
      MonteCarloScaling scaling(*system, 50000, seed);
      return scaling.estimate(*system, {0}, X, 0.9);
    };
    expectCoverageOverSeeds(estimate, 3 * 0.81);
    EXPECT_LT(estimate(1).quantile.upper - estimate(1).quantile.lower, 0.1);
  }
}

TEST(MonteCarloScaling, SingularAndZeroCovariance) {
  const auto system = robotSystem();
  MonteCarloScaling scaling(*system, 50000, 3);
  Eigen::VectorXd X = system->deterministicCoefficients(Eigen::Vector3d(0, 0, 0));
  const ScalingEstimate zero = scaling.estimate(*system, {0, 1}, X, 0.95);
  EXPECT_EQ(zero.rank, 0);
  EXPECT_EQ(zero.quantile.value, 0.0);
  X[system->index(0, 1)] = 0.1;  // only x spreads: rank 1, D = xi_1^2 ~ chi2(1)
  X[system->index(1, 1)] = 0.2;  // y = 2 x: still rank 1
  const ScalingEstimate one = scaling.estimate(*system, {0, 1}, X, 0.95);
  EXPECT_EQ(one.rank, 1);
  EXPECT_TRUE(std::isfinite(one.quantile.value));
  expectCoverageOverSeeds(
      [&](std::uint64_t seed) {
        MonteCarloScaling seeded(*system, 50000, seed);
        return seeded.estimate(*system, {0, 1}, X, 0.95);
      },
      chi2inv(0.95, 1));
}

// A spread at the rounding level of the mean (a standstill's Galerkin projection of a constant
// leaves higher coefficients of order 1e-17) is no uncertainty: s = 0, as for Sigma = 0. A small
// but real spread (1e-9 of the mean) is still an uncertainty, with s = chi2inv(p, 2) for a
// Gaussian position.
TEST(MonteCarloScaling, SpreadAtTheRoundingLevelOfTheMeanCountsAsNone) {
  const auto system = robotSystem();
  MonteCarloScaling scaling(*system, 50000, 3);
  Eigen::VectorXd X = system->deterministicCoefficients(Eigen::Vector3d(2.5, -1.5, 0.3));
  X[system->index(0, 1)] = 3e-17;
  X[system->index(1, 2)] = -2e-17;
  X[system->index(0, 5)] = 1e-17;
  const ScalingEstimate rounding = scaling.estimate(*system, {0, 1}, X, 0.95);
  EXPECT_EQ(rounding.rank, 0);
  EXPECT_EQ(rounding.quantile.value, 0.0);
  Eigen::VectorXd s(1);
  scaling.compute(*system, {0, 1}, X, 0.95, s);
  EXPECT_EQ(s[0], 0.0);
  Eigen::VectorXd small = system->deterministicCoefficients(Eigen::Vector3d(2.5, -1.5, 0.3));
  small[system->index(0, 1)] = 2.5e-9;  // x and y independent, equal spreads: chi2(2)
  small[system->index(1, 2)] = 2.5e-9;
  const ScalingEstimate real = scaling.estimate(*system, {0, 1}, small, 0.95);
  EXPECT_EQ(real.rank, 2);
  EXPECT_NEAR(real.quantile.value / chi2inv(0.95, 2), 1.0, 0.03);
}

TEST(MonteCarlo, BitwiseIdenticalForOneTwoAndEightThreads) {
  const auto system = robotSystem();
  Eigen::MatrixXd states(system->expandedSize(), 5);
  for (int k = 0; k < 5; ++k) {
    states.col(k) = system->deterministicCoefficients(Eigen::Vector3d(k, 1, 0));
    for (int j = 1; j < system->terms(); ++j) {
      states(system->index(0, j), k) = 0.01 * (k + 1) * std::sin(j);
      states(system->index(1, j), k) = 0.02 * std::cos(j * k);
    }
  }
  const gpcddp::ddp::WheeledRobot robot(0.02);
  SimulationSetup setup{std::make_shared<gpcddp::ddp::WheeledRobot>(0.02), system->parameters(),
                        Eigen::Vector3d::Zero(), 30};
  const OpenLoopPolicy policy(Eigen::MatrixXd::Constant(2, 30, 15.0));
  std::vector<Eigen::VectorXd> s;
  std::vector<std::vector<Realization>> runs;
  for (int threads : {1, 2, 8}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    MonteCarloScaling scaling(*system, 30000, 99, true);
    Eigen::VectorXd out(5);
    scaling.compute(*system, {0, 1}, states, 0.95, out);
    s.push_back(out);
    runs.push_back(simulate(setup, policy, 64, 1234, true));
  }
  for (int t = 1; t < 3; ++t) {
    EXPECT_EQ(s[t], s[0]);
    for (int i = 0; i < 64; ++i) {
      EXPECT_EQ(runs[t][i].states, runs[0][i].states);
      EXPECT_EQ(runs[t][i].parameters, runs[0][i].parameters);
    }
  }
  // And serial equals parallel.
  MonteCarloScaling serial(*system, 30000, 99, false);
  Eigen::VectorXd out(5);
  serial.compute(*system, {0, 1}, states, 0.95, out);
  EXPECT_EQ(out, s[0]);
}

TEST(SampleValidation, RobotOpenLoopMomentsMatchGpcPrediction) {
  const RandomVariable p = RandomVariable::normalFromVariance(0.2, 1.5e-3);
  const auto system = std::make_shared<GpcSystem>(
      std::make_shared<gpcddp::ddp::WheeledRobot>(0.02), std::vector<RandomVariable>(3, p),
      std::vector<UncertainInitialState>{}, GpcSettings{3, {8, 8, 8}});
  const int N = 60, R = 20000;
  Eigen::MatrixXd controls(2, N);
  for (int k = 0; k < N; ++k) {
    controls(0, k) = 10.5 + std::sin(0.1 * k);
    controls(1, k) = 9.5;
  }
  // gPC prediction
  const gpcddp::ddp::GpcDynamics f(system);
  auto data = f.createData();
  Eigen::VectorXd X = system->initialCoefficients(Eigen::Vector3d::Zero());
  Prediction prediction;
  MonteCarloScaling scaling(*system, 50000, 8);
  prediction.scaling.resize(N + 1);
  Eigen::VectorXd sLower(N + 1), sUpper(N + 1);  // the estimator's 95 % interval of s(p)
  for (int k = 0; k <= N; ++k) {
    prediction.mean.push_back(system->mean(X));
    prediction.covariance.push_back(system->covariance(X));
    const ScalingEstimate e = scaling.estimate(*system, {0, 1}, X, 0.95);
    prediction.scaling[k] = e.quantile.value;
    sLower[k] = e.quantile.lower;
    sUpper[k] = e.quantile.upper;
    if (k < N) {
      f.calc(*data, X, controls.col(k));
      X = data->xNext;
    }
  }
  SimulationSetup setup{system->modelPointer(), system->parameters(), Eigen::Vector3d::Zero(), N};
  const auto runs = simulate(setup, OpenLoopPolicy(controls), R, 77);
  // An obstacle right on the mean path at knot 30: most realizations pass through it.
  ObstacleSet obstacles{{0, 1}, {prediction.mean[30].head(2)}, {0.2}};
  const ValidationStatistics st = validate(runs, obstacles, &prediction);
  EXPECT_EQ(st.finiteRealizations, R);
  for (int k = 1; k <= N; ++k) {
    EXPECT_LT(st.meanError[k], 0.1) << k;         // in units of the empirical std
    EXPECT_LT(st.stdRelativeError[k], 0.1) << k;  // the propagation test's tolerance for r = 3
    // Coverage of the predicted region {(z - zbar)^T Sigma^-1 (z - zbar) <= s}, counted here
    // again (the Mahalanobis distance of each realization; a direction without spread, as at
    // knot 1 where the heading is still exact, has no weight) at s and at both ends of the
    // estimator's interval for s.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> predicted(
        prediction.covariance[k].topLeftCorner(2, 2));
    long inside = 0, insideLower = 0, insideUpper = 0;
    for (const auto& r : runs) {
      const Eigen::Vector2d e = predicted.eigenvectors().transpose() *
                                (r.states.col(k).head(2) - prediction.mean[k].head(2));
      double d2 = 0.0;
      for (int a = 0; a < 2; ++a)
        if (predicted.eigenvalues()[a] > 1e-10 * predicted.eigenvalues()[1])
          d2 += e[a] * e[a] / predicted.eigenvalues()[a];
      inside += d2 <= prediction.scaling[k];
      insideLower += d2 <= sLower[k];
      insideUpper += d2 <= sUpper[k];
    }
    EXPECT_NEAR(st.coverage[k], static_cast<double>(inside) / R, 1.5 / R) << k;
    // p is a coverage the realizations allow: inside the binomial interval of the coverage at
    // s's upper end from above, of the one at its lower end from below. Where the expansion is
    // accurate (k <= 20: the spread within the empirical std's own error) that must hold; later
    // the r = 3 truncation leaves the predicted spread short (the propagation test), and the
    // coverage may fall below p only where the predicted lambda_max is below the empirical one.
    const bool pAllowed = clopperPearson(insideUpper, R).upper >= 0.95 &&
                          clopperPearson(insideLower, R).lower <= 0.95;
    if (k <= 20) {
      EXPECT_TRUE(pAllowed) << "knot " << k << ": coverage " << st.coverage[k];
    } else if (clopperPearson(insideUpper, R).upper < 0.95) {
      const double empirical =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(st.covariance[k].topLeftCorner(2, 2))
              .eigenvalues()[1];
      EXPECT_LT(predicted.eigenvalues()[1], empirical)
          << "knot " << k << ": coverage " << st.coverage[k];
    }
  }
  int inside30 = 0, anyKnot = 0;
  for (const auto& r : runs) {
    inside30 += (r.states.col(30).head(2) - prediction.mean[30].head(2)).norm() < 0.2;
    bool hit = false;
    for (int k = 0; k <= N; ++k)
      hit |= (r.states.col(k).head(2) - prediction.mean[30].head(2)).norm() < 0.2;
    anyKnot += hit;
  }
  EXPECT_GT(inside30, R / 20);
  EXPECT_DOUBLE_EQ(st.knotCollisionRate[30], static_cast<double>(inside30) / R);
  EXPECT_DOUBLE_EQ(st.collisionProbability.estimate, static_cast<double>(anyKnot) / R);
  EXPECT_EQ(st.knotCollisionRate[0], 0.0);
  EXPECT_GE(st.collisionProbability.estimate, st.knotCollisionRate.maxCoeff());
  EXPECT_LE(st.collisionProbability.lower, st.collisionProbability.estimate);
  EXPECT_GE(st.collisionProbability.upper, st.collisionProbability.estimate);
}

TEST(MonteCarloScaling, PlugsIntoTheChanceConstraintsAndRefreshesOnEachNominal) {
  const auto system = std::make_shared<GpcSystem>(
      std::make_shared<gpcddp::ddp::WheeledRobot>(0.02),
      std::vector<RandomVariable>(3, RandomVariable::normalFromVariance(0.2, 1.5e-3)),
      std::vector<UncertainInitialState>{}, GpcSettings{2, {3, 3, 3}});
  auto scaling = std::make_shared<MonteCarloScaling>(*system, 20000, 4, true);
  gpcddp::ddp::GpcChanceConstraints constraints(system, {0, 1}, {{Eigen::Vector2d(1.0, 0.6), 0.3}},
                                                0.95, scaling);
  // A nominal trajectory: the gPC rollout of constant controls.
  const gpcddp::ddp::GpcDynamics f(system);
  auto data = f.createData();
  Eigen::MatrixXd states(system->expandedSize(), 21),
      controls = Eigen::MatrixXd::Constant(2, 20, 15.0);
  controls.row(1).setConstant(12.0);
  states.col(0) = system->initialCoefficients(Eigen::Vector3d::Zero());
  for (int k = 0; k < 20; ++k) {
    f.calc(*data, states.col(k), controls.col(k));
    states.col(k + 1) = data->xNext;
  }
  constraints.onNominalTrajectory(states, controls);
  const Eigen::VectorXd s = constraints.scalingPerKnot();  // a copy: the next refresh overwrites it
  EXPECT_EQ(s[0], 0.0);                                    // Sigma = 0 at the start
  // A second method at three knots: the 0.95 quantile of the Mahalanobis distance of 2e5
  // positions x(xi) of standard normal germs from std::mt19937 (another generator).
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  for (int k = 2; k <= 20; ++k) {
    const ScalingEstimate e = scaling->estimate(*system, {0, 1}, states.col(k), 0.95);
    EXPECT_EQ(s[k], e.quantile.value) << k;
    if (k % 9 != 2) continue;  // knots 2, 11, 20
    const Eigen::Vector2d mean = system->mean(states.col(k)).head(2);
    const Eigen::Matrix2d info = system->covariance(states.col(k), {0, 1}).inverse();
    std::vector<double> d2(200000);
    Eigen::Vector3d germ;
    for (double& d : d2) {
      for (int a = 0; a < 3; ++a) germ[a] = normal(rng);
      const Eigen::Vector2d z = system->stateAt(states.col(k), germ).head(2) - mean;
      d = z.dot(info * z);
    }
    // The estimator's 95 % interval and the brute force's 99.9 % one overlap (the same quantile).
    const QuantileEstimate brute = sampleQuantile(d2, 0.95, 0.999);
    EXPECT_LE(e.quantile.lower, brute.upper) << k;
    EXPECT_GE(e.quantile.upper, brute.lower) << k;
    // And the position is not Gaussian: chi2inv(0.95, 2) lies below the brute force's interval.
    EXPECT_LT(chi2inv(0.95, 2), brute.lower) << k;
  }
  // A different nominal gives different s(p).
  Eigen::MatrixXd scaled = states;
  for (int k = 0; k <= 20; ++k)
    for (int j = 2; j < system->terms(); ++j) scaled(system->index(0, j), k) *= 3.0;
  constraints.onNominalTrajectory(scaled, controls);
  EXPECT_NE(constraints.scalingPerKnot()[20], s[20]);
}

// A draw outside the model's parameter domain is redrawn from the same stream: the samples are
// the distribution truncated to the domain (all inside; their share of redraws is the mass
// outside, P(N(0.1, 0.1^2) <= 0) = 0.1587, within its Clopper-Pearson interval), the same for
// the same seed and realization, and counted.
TEST(SampleParameters, DrawsOutsideTheDomainAreRedrawnAndCounted) {
  const std::vector<RandomVariable> params = {RandomVariable::normal(0.1, 0.1),
                                              RandomVariable::uniform(1.0, 2.0)};
  const std::vector<gpcddp::ddp::ParameterDomain> domains = {
      {0.0, std::numeric_limits<double>::infinity()}, {}};
  long redraws = 0;
  const int R = 4000;
  for (int r = 0; r < R; ++r) {
    int count = -1;
    const Eigen::VectorXd z = sampleParameters(params, 7, r, domains, &count);
    EXPECT_GT(z[0], 0.0);
    EXPECT_GE(z[1], 1.0);
    EXPECT_EQ(sampleParameters(params, 7, r, domains), z);
    redraws += count;
    if (count == 0) {
      EXPECT_EQ(sampleParameters(params, 7, r), z);  // no redraw: as unbounded
    }
  }
  // Each draw of parameter 0 falls outside independently with the tail probability.
  const ProportionInterval ci = clopperPearson(redraws, redraws + R, 0.999);
  EXPECT_LE(ci.lower, 0.158655);
  EXPECT_GE(ci.upper, 0.158655);
  EXPECT_THROW(sampleParameters(params, 7, 0, {domains[0]}), std::invalid_argument);
  // A domain the distribution practically never reaches is an error, not an endless loop.
  const std::vector<gpcddp::ddp::ParameterDomain> unreachable = {{10.0, 11.0}, {}};
  EXPECT_THROW(sampleParameters(params, 7, 0, unreachable), std::runtime_error);
}
