// Randomized quasi-Monte Carlo germs and the s(p) estimator built on them: the net property of
// the scrambled points, their reproducibility and independence, inverse distribution functions
// against Boost.Math, and the scrambled-Sobol' s(p) against closed forms; per-knot reuse; the
// variance floor against closed forms.
#include <gtest/gtest.h>

#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/gamma.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <set>

#include "../support/carrier_model.hpp"
#include "../support/reference_problems.hpp"
#include "gpcddp/montecarlo/monte_carlo_scaling.hpp"
#include "gpcddp/montecarlo/scrambled_sobol.hpp"

using namespace gpcddp::montecarlo;
using gpcddp::ddp::GpcSettings;
using gpcddp::ddp::GpcSystem;
using gpcddp::ddp::UncertainInitialState;
using gpcddp::uq::RandomVariable;

namespace {

using Carrier = gpcddp::testing::CarrierModel;

std::shared_ptr<GpcSystem> carrier(const RandomVariable& v, int order) {
  return std::make_shared<GpcSystem>(std::make_shared<Carrier>(), std::vector<RandomVariable>{v},
                                     std::vector<UncertainInitialState>{},
                                     GpcSettings{order, {order + 1}});
}

MonteCarloScalingOptions sobol(long samples, int randomizations) {
  MonteCarloScalingOptions o;
  o.samples = samples;
  o.sampling = GermSampling::ScrambledSobol;
  o.randomizations = randomizations;
  return o;
}

// A robot trajectory of `knots` knots at (k, 1) whose position spreads change shape from knot to
// knot: x's coefficients 0.01 (k + 1) sin(j + phase k), y's 0.02 cos(j (k + 1)).
Eigen::MatrixXd spreadTrajectory(const GpcSystem& system, int knots, int phase) {
  Eigen::MatrixXd states(system.expandedSize(), knots);
  for (int k = 0; k < knots; ++k) {
    states.col(k) = system.deterministicCoefficients(Eigen::Vector3d(k, 1, 0));
    for (int j = 1; j < system.terms(); ++j) {
      states(system.index(0, j), k) = 0.01 * (k + 1) * std::sin(j + phase * k);
      states(system.index(1, j), k) = 0.02 * std::cos(j * (k + 1));
    }
  }
  return states;
}

}  // namespace

// Sobol's first two coordinates form a (0, k, 2)-net, which Owen scrambling preserves: every
// elementary box [a 2^-i, (a+1) 2^-i) x [b 2^-j, (b+1) 2^-j) with i + j = k holds exactly one of
// the 2^k points; every coordinate alone is stratified in 2^k cells.
TEST(ScrambledSobol, EveryRandomizationIsANet) {
  const int k = 10;
  const long m = 1L << k;
  for (std::uint64_t r : {0u, 1u, 7u}) {
    const ScrambledSobol net(3, m, 42, r);
    const Eigen::MatrixXd& u = net.uniforms();
    ASSERT_EQ(u.cols(), m);
    EXPECT_GT(u.minCoeff(), 0.0);
    EXPECT_LT(u.maxCoeff(), 1.0);
    for (int dim = 0; dim < 3; ++dim) {
      std::set<long> cells;
      for (long i = 0; i < m; ++i) cells.insert(static_cast<long>(std::floor(u(dim, i) * m)));
      EXPECT_EQ(static_cast<long>(cells.size()), m) << "coordinate " << dim;
    }
    for (int i = 0; i <= k; ++i) {
      std::set<std::pair<long, long>> boxes;
      for (long p = 0; p < m; ++p)
        boxes.insert({static_cast<long>(std::floor(u(0, p) * (1L << i))),
                      static_cast<long>(std::floor(u(1, p) * (1L << (k - i))))});
      EXPECT_EQ(static_cast<long>(boxes.size()), m) << "boxes 2^-" << i << " x 2^-" << k - i;
    }
  }
}

TEST(ScrambledSobol, RandomizationsAreReproducibleAndUnbiased) {
  const long m = 256;
  EXPECT_EQ(ScrambledSobol(2, m, 5, 3).uniforms(), ScrambledSobol(2, m, 5, 3).uniforms());
  EXPECT_NE(ScrambledSobol(2, m, 5, 3).uniforms(), ScrambledSobol(2, m, 5, 4).uniforms());
  EXPECT_NE(ScrambledSobol(2, m, 5, 3).uniforms(), ScrambledSobol(2, m, 6, 3).uniforms());
  // The mean of u1 u2 (exactly 1/4) over independent randomizations: unbiased, and each
  // randomization's error far below plain Monte Carlo's 1/sqrt(12 m) ~ 0.018.
  const int R = 64;
  double sum = 0.0, sum2 = 0.0;
  for (int r = 0; r < R; ++r) {
    const ScrambledSobol net(2, m, 11, static_cast<std::uint64_t>(r));
    const Eigen::MatrixXd& u = net.uniforms();
    const double estimate = (u.row(0).array() * u.row(1).array()).mean();
    sum += estimate;
    sum2 += estimate * estimate;
  }
  const double mean = sum / R, sd = std::sqrt((sum2 - R * mean * mean) / (R - 1));
  EXPECT_NEAR(mean, 0.25, 4.0 * sd / std::sqrt(R));
  EXPECT_LT(sd, 0.003);
}

TEST(ScrambledSobol, BadArgumentsAreRefused) {
  EXPECT_THROW(ScrambledSobol(0, 16, 1, 0), std::invalid_argument);
  EXPECT_THROW(ScrambledSobol(2, 24, 1, 0), std::invalid_argument);
  EXPECT_TRUE(isPowerOfTwo(1) && isPowerOfTwo(1024) && !isPowerOfTwo(0) && !isPowerOfTwo(96));
}

// germQuantile inverts each germ's distribution function (Boost.Math's cdf).
TEST(RandomVariable, GermQuantileInvertsTheGermsDistributionFunction) {
  const RandomVariable normal = RandomVariable::normal(3, 2),
                       uniform = RandomVariable::uniform(1, 5),
                       beta = RandomVariable::beta(2.0, 5.0, 0.0, 1.0),
                       gamma = RandomVariable::gamma(3.0, 0.5);
  for (double u : {1e-9, 0.025, 0.3, 0.5, 0.9, 1 - 1e-9}) {
    EXPECT_NEAR(boost::math::cdf(boost::math::normal_distribution<>(), normal.germQuantile(u)), u,
                1e-14 + 1e-12 * u);
    EXPECT_DOUBLE_EQ(uniform.germQuantile(u), 2 * u - 1);
    EXPECT_NEAR(boost::math::cdf(boost::math::beta_distribution<>(2.0, 5.0),
                                 0.5 * (1 + beta.germQuantile(u))),
                u, 1e-14 + 1e-12 * u);
    EXPECT_NEAR(
        boost::math::cdf(boost::math::gamma_distribution<>(3.0, 1.0), gamma.germQuantile(u)), u,
        1e-14 + 1e-12 * u);
  }
  EXPECT_THROW(normal.germQuantile(0.0), std::invalid_argument);
  EXPECT_THROW(normal.germQuantile(1.0), std::invalid_argument);
}

// Closed forms with scrambled Sobol' germs: z = xi ~ U[-1, 1] gives D = 3 xi^2 and
// s(p) = 3 p^2; z = xi^2, xi ~ N(0, 1) gives s(p) = (chi2inv(p, 1) - 1)^2 / 2. The estimate is
// within 1 % and the interval from the randomizations holds the exact value at most seeds.
TEST(MonteCarloScaling, ScrambledSobolMatchesClosedForms) {
  const auto uniform = carrier(RandomVariable::uniform(-1, 1), 1);
  const auto normal = carrier(RandomVariable::normal(0, 1), 2);
  const double chi1 = boost::math::quantile(boost::math::chi_squared_distribution<double>(1), 0.95);
  const struct {
    std::shared_ptr<GpcSystem> system;
    Eigen::VectorXd X;
    double p, exact;
  } cases[] = {{uniform, Eigen::Vector2d(0.5, 1.0), 0.9, 3 * 0.81},
               {normal, Eigen::Vector3d(1.0, 0.0, 1.0), 0.95, (chi1 - 1) * (chi1 - 1) / 2}};
  for (const auto& c : cases) {
    int covered = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      MonteCarloScaling scaling(*c.system, sobol(16384, 16), seed);
      const ScalingEstimate e = scaling.estimate(*c.system, {0}, c.X, c.p);
      EXPECT_NEAR(e.quantile.value / c.exact, 1.0, 1e-2) << seed;
      covered += e.quantile.lower <= c.exact && c.exact <= e.quantile.upper;
    }
    EXPECT_GE(covered, 15) << c.exact;
  }
}

TEST(MonteCarloScaling, OptionsOutOfRangeAreRefused) {
  const auto system = carrier(RandomVariable::uniform(-1, 1), 1);
  EXPECT_THROW(MonteCarloScaling(*system, sobol(1000, 16), 1), std::invalid_argument);
  EXPECT_THROW(MonteCarloScaling(*system, sobol(16384, 1), 1), std::invalid_argument);
  MonteCarloScalingOptions o = sobol(16384, 16);
  o.reuseTolerance = 1.0;
  EXPECT_THROW(MonteCarloScaling(*system, o, 1), std::invalid_argument);
  o = sobol(16384, 16);
  for (double floor : {-1e-3, 1.5, std::nan("")}) {
    o.varianceFloor = floor;
    EXPECT_THROW(MonteCarloScaling(*system, o, 1), std::invalid_argument) << floor;
  }
  o = sobol(16384, 16);
  for (int generations : {0, 17}) {
    o.reuseGenerations = generations;
    EXPECT_THROW(MonteCarloScaling(*system, o, 1), std::invalid_argument) << generations;
  }
}

// Reuse: a refresh whose knots moved less than the tolerance keeps their estimates (also from
// a neighbouring knot), a larger change is estimated anew; with tolerance 0 nothing is reused.
// Serial and parallel refreshes agree exactly.
TEST(MonteCarloScaling, KnotsThatMovedLessThanTheToleranceAreReused) {
  const auto system = gpcddp::testing::paperRobotGpcSystem();
  Eigen::MatrixXd states = spreadTrajectory(*system, 6, 1);
  MonteCarloScalingOptions o = sobol(4096, 16);
  o.reuseTolerance = 1e-3;
  MonteCarloScaling serial(*system, o, 3);
  o.parallel = false;
  MonteCarloScaling parallel(*system, o, 3);
  Eigen::VectorXd s(6), again(6), sp(6);
  serial.compute(*system, {0, 1}, states, 0.95, s);
  EXPECT_EQ(serial.reusedKnots(), 0);
  serial.compute(*system, {0, 1}, states, 0.95, again);  // the same trajectory: all kept
  EXPECT_EQ(again, s);
  EXPECT_EQ(serial.reusedKnots(), 6);
  // Scaling a knot's spread leaves its whitened form, hence s(p), unchanged: kept.
  Eigen::MatrixXd scaled = states;
  for (int j = 1; j < system->terms(); ++j) scaled.row(system->index(0, j)) *= 1.5;
  for (int j = 1; j < system->terms(); ++j) scaled.row(system->index(1, j)) *= 1.5;
  serial.compute(*system, {0, 1}, scaled, 0.95, again);
  EXPECT_EQ(again, s);
  EXPECT_EQ(serial.reusedKnots(), 12);
  // A change of shape beyond the tolerance: estimated anew, and equal to a fresh estimate.
  Eigen::MatrixXd moved = states;
  moved(system->index(0, 4), 3) += 0.05;
  serial.compute(*system, {0, 1}, moved, 0.95, again);
  EXPECT_EQ(serial.estimatedKnots(), 6 + 1);
  MonteCarloScaling fresh(*system, sobol(4096, 16), 3);
  EXPECT_DOUBLE_EQ(again[3], fresh.estimate(*system, {0, 1}, moved.col(3), 0.95).quantile.value);
  // Serial and parallel: the same numbers through the same sequence of refreshes.
  for (const Eigen::MatrixXd* m : {&states, &states, &scaled, &moved}) {
    parallel.compute(*system, {0, 1}, *m, 0.95, sp);
  }
  EXPECT_EQ(sp, again);
  // Tolerance 0: always estimated.
  MonteCarloScaling never(*system, sobol(4096, 16), 3);
  never.compute(*system, {0, 1}, states, 0.95, s);
  never.compute(*system, {0, 1}, states, 0.95, s);
  EXPECT_EQ(never.reusedKnots(), 0);
}

namespace {

// A Gaussian position with independent x, y of variances lx >= ly: x = sqrt(lx) xi_1,
// y = sqrt(ly) xi_2 (degree-1 terms, normalized by their norms).
Eigen::VectorXd gaussianPosition(const GpcSystem& system, double lx, double ly) {
  Eigen::VectorXd X = system.deterministicCoefficients(Eigen::Vector3d(1, 2, 0));
  const auto& gamma = system.basis().norms();
  X[system.index(0, 1)] = std::sqrt(lx / gamma[1]);
  X[system.index(1, 2)] = std::sqrt(ly / gamma[2]);
  return X;
}

// P(U + c V <= s), U, V independent chi2(1): by quadrature over U.
double weightedChiSquareCdf(double c, double s) {
  const boost::math::chi_squared_distribution<double> chi1(1);
  if (c <= 0.0) return boost::math::cdf(chi1, s);
  // u = s t^2 removes the 1 / sqrt(u) singularity of the chi2(1) density at 0.
  auto f = [&](double t) {
    const double u = s * t * t;
    return 2.0 * s * t * boost::math::pdf(chi1, u) * boost::math::cdf(chi1, (s - u) / c);
  };
  return boost::math::quadrature::gauss_kronrod<double, 61>::integrate(f, 0.0, 1.0, 15, 1e-13);
}

double weightedChiSquareQuantile(double c, double p) {
  std::uintmax_t iterations = 200;
  const auto r = boost::math::tools::toms748_solve(
      [&](double s) { return weightedChiSquareCdf(c, s) - p; }, 1e-6, 100.0,
      boost::math::tools::eps_tolerance<double>(45), iterations);
  return 0.5 * (r.first + r.second);
}

}  // namespace

// Variance floor f: for x, y Gaussian with variances lx >= ly the floored distance is
// U + c V with c = (1 + f) ly / (ly + f lx), so s(p) is the p-quantile of that weighted
// chi-square sum (computed here by quadrature). Checked: the estimate against it; the ball of
// radius sqrt(s lx) still holds probability >= p; an isotropic spread gives the same s for any f;
// and s moves continuously as a tiny second spread appears, where f = 0 jumps from
// chi2inv(p, 1) to chi2inv(p, 2).
TEST(MonteCarloScaling, VarianceFloorMatchesItsClosedFormAndKeepsTheGuarantee) {
  const auto system = gpcddp::testing::paperRobotGpcSystem();
  const double p = 0.95;
  // The quadrature against the closed form of c = 1: U + V ~ chi2(2), cdf 1 - exp(-s / 2).
  for (const double s : {0.5, 3.0, 9.0})
    ASSERT_NEAR(weightedChiSquareCdf(1.0, s), 1.0 - std::exp(-0.5 * s), 1e-12) << s;
  MonteCarloScalingOptions floored = sobol(16384, 16);
  floored.varianceFloor = 0.1;
  for (const double ratio : {0.05, 0.3}) {
    const double lx = 0.04, ly = ratio * lx, f = floored.varianceFloor;
    const double c = (1 + f) * ly / (ly + f * lx), exact = weightedChiSquareQuantile(c, p);
    const Eigen::VectorXd X = gaussianPosition(*system, lx, ly);
    int covered = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      MonteCarloScaling scaling(*system, floored, seed);
      const ScalingEstimate e = scaling.estimate(*system, {0, 1}, X, p);
      EXPECT_NEAR(e.quantile.value / exact, 1.0, 1e-2) << ratio << " seed " << seed;
      covered += e.quantile.lower <= exact && exact <= e.quantile.upper;
    }
    EXPECT_GE(covered, 15) << ratio;
    // The ball: P(lx U + ly V <= s lx) = P(U + (ly / lx) V <= s) >= p, and below the unfloored s.
    EXPECT_GE(weightedChiSquareCdf(ratio, exact), p);
    EXPECT_LT(exact, weightedChiSquareQuantile(1.0, p));
  }
  // Isotropic: the floor changes nothing.
  MonteCarloScaling plain(*system, sobol(16384, 16), 5), withFloor(*system, floored, 5);
  const Eigen::VectorXd round = gaussianPosition(*system, 0.04, 0.04);
  EXPECT_NEAR(withFloor.estimate(*system, {0, 1}, round, p).quantile.value,
              plain.estimate(*system, {0, 1}, round, p).quantile.value, 1e-12);
  // A second spread 1e-11 .. 1e-8 of the first: with f = 0.01 s stays at chi2inv(p, 1) (up to
  // c < 1e-6); with f = 0 it is chi2inv(p, 1) below the rank cut and chi2inv(p, 2) above.
  floored.varianceFloor = 0.01;
  MonteCarloScaling smooth(*system, floored, 5);
  const double chi1 = boost::math::quantile(boost::math::chi_squared_distribution<double>(1), p);
  const double chi2 = boost::math::quantile(boost::math::chi_squared_distribution<double>(2), p);
  for (const double ratio : {1e-11, 1e-9, 1e-8}) {
    const Eigen::VectorXd X = gaussianPosition(*system, 0.04, ratio * 0.04);
    const double s = smooth.estimate(*system, {0, 1}, X, p).quantile.value;
    EXPECT_NEAR(s / chi1, 1.0, 1e-2) << ratio;
    const double raw = plain.estimate(*system, {0, 1}, X, p).quantile.value;
    EXPECT_NEAR(raw / (ratio < 1e-10 ? chi1 : chi2), 1.0, 1e-2) << ratio;
  }
}

// Older refreshes as references (reuseGenerations): after trajectories A, B, A the third refresh
// keeps every estimate of the first with two generations, and estimates anew with one (its only
// reference is B, whose shapes differ); the values are the same either way (the same germs).
TEST(MonteCarloScaling, OlderGenerationsServeATrajectoryThatReturns) {
  const auto system = gpcddp::testing::paperRobotGpcSystem();
  Eigen::MatrixXd a = spreadTrajectory(*system, 5, 2);
  Eigen::MatrixXd b = a;  // another shape (a linear map of the position would leave F as it is)
  for (int k = 0; k < 5; ++k)
    for (int j = 1; j < system->terms(); ++j)
      b(system->index(0, j), k) = 0.01 * (k + 1) * std::sin(3 * j + k);
  Eigen::VectorXd first(5), again(5), s(5);
  for (const int generations : {1, 2, 4}) {
    MonteCarloScalingOptions o = sobol(4096, 16);
    o.reuseTolerance = 1e-3;
    o.reuseNeighbours = false;
    o.reuseGenerations = generations;
    MonteCarloScaling scaling(*system, o, 3);
    scaling.compute(*system, {0, 1}, a, 0.95, first);
    scaling.compute(*system, {0, 1}, b, 0.95, s);
    ASSERT_EQ(scaling.reusedKnots(), 0);
    scaling.compute(*system, {0, 1}, a, 0.95, again);
    EXPECT_EQ(scaling.reusedKnots(), generations >= 2 ? 5 : 0) << generations;
    EXPECT_EQ(again, first) << generations;
    EXPECT_EQ(scaling.estimatedKnots(), generations >= 2 ? 10 : 15) << generations;
  }
}

// An estimator made from another's germ table gives the other's numbers exactly (the table
// drawn once instead of once per realization), with a reuse history of its own; different
// sample counts are refused. The selection is the exact order statistic however far the
// previous refresh's value (the bracket's guess) lies from the new one.
TEST(MonteCarloScaling, SharedGermsAndAnyGuessGiveTheSameEstimates) {
  const auto system = gpcddp::testing::paperRobotGpcSystem();
  Eigen::MatrixXd a = spreadTrajectory(*system, 4, 2);
  // b: knot k's y spread nearly gone (s moves towards chi2inv(p, 1)) or x and y coupled.
  Eigen::MatrixXd b = a;
  for (int j = 1; j < system->terms(); ++j) {
    b(system->index(1, j), 0) *= 1e-3;
    b(system->index(1, j), 1) = b(system->index(0, j), 1) + 1e-2 * b(system->index(1, j), 1);
    b(system->index(0, j), 2) *= 30.0;
    b(system->index(1, j), 3) = 0.5 * std::sin(3.0 * j);
  }
  MonteCarloScalingOptions o = sobol(4096, 16);
  const MonteCarloScaling original(*system, o, 7);
  MonteCarloScaling shared(original, o), fresh(*system, o, 7);
  Eigen::VectorXd s(4), t(4);
  shared.compute(*system, {0, 1}, a, 0.95, s);
  shared.compute(*system, {0, 1}, b, 0.95, s);  // guesses from a
  for (int k = 0; k < 4; ++k) {
    const double exact = fresh.estimate(*system, {0, 1}, b.col(k), 0.95).quantile.value;
    EXPECT_EQ(s[k], exact) << k;
  }
  fresh.compute(*system, {0, 1}, b, 0.95, t);  // no guess
  EXPECT_EQ(s, t);
  MonteCarloScalingOptions other = o;
  other.samples = 8192;
  EXPECT_THROW(MonteCarloScaling(original, other), std::invalid_argument);
}

// A neighbour knot's estimate is reused only where reuseNeighbours is set: a trajectory shifted
// by one knot then keeps every estimate but the last; without it, the shifted knots are new.
TEST(MonteCarloScaling, NeighbourReuseOnlyWhenAsked) {
  const auto system = gpcddp::testing::paperRobotGpcSystem();
  Eigen::MatrixXd states = spreadTrajectory(*system, 6, 2);
  Eigen::MatrixXd shifted = states;
  shifted.leftCols(5) = states.rightCols(5);
  for (const bool neighbours : {true, false}) {
    MonteCarloScalingOptions o = sobol(4096, 16);
    o.reuseTolerance = 1e-3;
    o.reuseNeighbours = neighbours;
    MonteCarloScaling scaling(*system, o, 3);
    Eigen::VectorXd s(6), t(6);
    scaling.compute(*system, {0, 1}, states, 0.95, s);
    scaling.compute(*system, {0, 1}, shifted, 0.95, t);
    EXPECT_EQ(scaling.reusedKnots(), neighbours ? 6 : 1) << neighbours;  // knot 5 is unchanged
    EXPECT_EQ(t.head(5), s.tail(5)) << neighbours;  // kept, or estimated anew: the same germs
  }
}
