// Streaming statistics of the Monte Carlo campaigns: the Welford accumulator against the
// textbook two-pass formulas, chunked simulation against one pass, and the running median
// against the exact order statistic.
#include <gtest/gtest.h>

#include "../support/scalar_model.hpp"

#include <algorithm>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_01.hpp>

#include <limits>

#include "gpcddp/ddp/models/wheeled_robot.hpp"
#include "gpcddp/ddp/parametric_model.hpp"
#include "gpcddp/montecarlo/random_stream.hpp"
#include "gpcddp/montecarlo/running_median.hpp"
#include "gpcddp/montecarlo/sample_validation.hpp"
#include "gpcddp/montecarlo/validation_accumulator.hpp"

using namespace gpcddp;
using namespace gpcddp::montecarlo;

namespace {

// Realizations with known-by-construction states: 2 states, 3 knots, values offset by 1e6 so
// that a naive sum-of-squares variance would lose digits (Welford must not).
std::vector<Realization> syntheticRealizations(int count) {
  RandomStream stream(7, 0, StreamPurpose::Realizations);
  boost::random::normal_distribution<double> n01;
  std::vector<Realization> rs(static_cast<std::size_t>(count));
  for (auto& r : rs) {
    r.states.resize(2, 3);
    for (int k = 0; k < 3; ++k) {
      r.states(0, k) = 1e6 + (k + 1) * n01(stream);
      r.states(1, k) = 0.5 * r.states(0, k) + n01(stream);
    }
  }
  rs[3].status = RealizationStatus::NonFiniteState;  // counted, but in no statistic
  return rs;
}

}  // namespace

TEST(ValidationAccumulator, MatchesTwoPassMomentsAndSkipsNonFiniteRealizations) {
  const auto rs = syntheticRealizations(2000);
  ObstacleSet obstacles;
  obstacles.positions = {0, 1};
  obstacles.centers = {(Eigen::VectorXd(2) << 1e6, 5e5).finished()};
  obstacles.radii = {1.0};
  ValidationAccumulator acc(2, 3, obstacles);
  Eigen::VectorXd row(3);
  long insideCount = 0;
  for (const auto& r : rs) {
    acc.add(r, row);
    if (r.status != RealizationStatus::NonFiniteState) insideCount += row.sum() > 0 ? 1 : 0;
  }
  const ValidationStatistics st = acc.statistics();
  EXPECT_EQ(st.realizations, 2000);
  EXPECT_EQ(st.finiteRealizations, 1999);
  for (int k = 0; k < 3; ++k) {
    // Two-pass reference over the finite realizations.
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < rs.size(); ++i)
      if (i != 3) mean += rs[i].states.col(k);
    mean /= 1999.0;
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (std::size_t i = 0; i < rs.size(); ++i)
      if (i != 3) cov += (rs[i].states.col(k) - mean) * (rs[i].states.col(k) - mean).transpose();
    cov /= 1998.0;
    EXPECT_NEAR((st.mean[k] - mean).norm(), 0.0, 1e-9 * mean.norm());
    EXPECT_NEAR((st.covariance[k] - cov).norm(), 0.0, 1e-9 * cov.norm());
    EXPECT_NEAR(cov(0, 0), (k + 1) * (k + 1), 0.1 * (k + 1) * (k + 1));  // the construction
  }
  EXPECT_NEAR(st.collisionProbability.estimate, insideCount / 1999.0, 1e-15);
  EXPECT_GT(insideCount, 100);  // the obstacle sits on the mean: a real share collides
}

TEST(ValidationAccumulator, ChunkedSimulationEqualsOnePassBitwise) {
  montecarlo::SimulationSetup setup;
  setup.model = std::make_shared<ddp::WheeledRobot>(0.02);
  setup.parameters = {uq::RandomVariable::normal(0.2, std::sqrt(1.5e-3)),
                      uq::RandomVariable::normal(0.2, std::sqrt(1.5e-3)),
                      uq::RandomVariable::normal(0.2, std::sqrt(1.5e-3))};
  setup.x0 = Eigen::Vector3d::Zero();
  setup.horizon = 30;
  const OpenLoopPolicy policy(Eigen::MatrixXd::Constant(2, 30, 10.0));
  const auto whole = simulate(setup, policy, 50, 5);
  std::vector<Realization> chunked;
  for (int first = 0; first < 50; first += 16) {
    auto part = simulateRange(setup, policy, first, std::min(16, 50 - first), 5);
    chunked.insert(chunked.end(), part.begin(), part.end());
  }
  ASSERT_EQ(chunked.size(), whole.size());
  for (std::size_t i = 0; i < whole.size(); ++i) {
    EXPECT_EQ(whole[i].parameters, chunked[i].parameters);
    EXPECT_EQ(whole[i].states, chunked[i].states);
  }
  const ObstacleSet none;
  const auto a = validate(whole, none), b = validate(chunked, none);
  for (int k = 0; k <= 30; ++k) {
    EXPECT_EQ(a.mean[k], b.mean[k]);
    EXPECT_EQ(a.covariance[k], b.covariance[k]);
  }
}

TEST(RunningMedian, ExactUpToItsCapacityThenAnAccurateEstimate) {
  RandomStream stream(3, 0, StreamPurpose::Realizations);
  boost::random::uniform_01<double> u01;
  RunningMedian exact(1 << 20), estimate(100);
  std::vector<double> values;
  for (int i = 0; i < 200001; ++i) {
    const double v = -std::log(u01(stream));  // Exp(1): median ln 2
    values.push_back(v);
    exact.add(v);
    estimate.add(v);
  }
  std::vector<double> sorted = values;
  std::nth_element(sorted.begin(), sorted.begin() + 100000, sorted.end());
  EXPECT_TRUE(exact.exact());
  EXPECT_EQ(exact.median(), sorted[100000]);
  EXPECT_FALSE(estimate.exact());
  EXPECT_NEAR(estimate.median(), sorted[100000], 0.01);
  EXPECT_NEAR(estimate.median(), std::log(2.0), 0.01);
  EXPECT_EQ(estimate.max(), *std::max_element(values.begin(), values.end()));
  RunningMedian small;
  EXPECT_EQ(small.median(), 0.0);
  small.add(3.0);
  small.add(1.0);
  EXPECT_EQ(small.median(), 2.0);
  EXPECT_EQ(small.max(), 3.0);
}

namespace {

// x' = x + dt * a * u, except that a true parameter a > 1 blows the state up to inf after knot 3
// (a diverging realization); its controller reports a solver failure when told so.
class FragileModel final : public gpcddp::testing::ScalarModel {
 public:
  FragileModel() : ScalarModel("a", "x") {}
  void calc(const ddp::ConstVectorRef& x, const ddp::ConstVectorRef& u,
            const ddp::ConstVectorRef& zeta, ddp::VectorRef next) const override {
    next[0] = x[0] + 0.1 * zeta[0] * u[0];
    if (zeta[0] > 1.0 && x[0] > 0.25) next[0] = std::numeric_limits<double>::infinity();
  }
  void calcDiff(const ddp::ConstVectorRef&, const ddp::ConstVectorRef& u,
                const ddp::ConstVectorRef& zeta, ddp::MatrixRef fx, ddp::MatrixRef fu,
                ddp::MatrixRef fz) const override {
    fx(0, 0) = 1.0;
    fu(0, 0) = 0.1 * zeta[0];
    if (fz.size() > 0) fz(0, 0) = 0.1 * u[0];
  }
};

class FailingEvenController final : public ControllerInstance {
 public:
  explicit FailingEvenController(int realization) : fail_(realization % 2 == 0) {}
  double control(int, const VectorXd&, VectorXd& u) override {
    u.setConstant(1.0);
    return 1e-3;
  }
  int status() const override { return fail_ ? 1 : 0; }

 private:
  bool fail_;
};

class FailingEvenPolicy final : public Policy {
 public:
  std::unique_ptr<ControllerInstance> start(int realization) const override {
    return std::make_unique<FailingEvenController>(realization);
  }
};

}  // namespace

TEST(SampleValidation, DivergenceAndSolverFailuresAreStatusesNeverNaNInTheStatistics) {
  SimulationSetup setup;
  setup.model = std::make_shared<FragileModel>();
  setup.parameters = {uq::RandomVariable::uniform(0.5, 1.5)};
  setup.x0 = VectorXd::Zero(1);
  setup.horizon = 10;
  const auto rs = simulate(setup, FailingEvenPolicy(), 200, 9);
  int nonFinite = 0, solverIssue = 0;
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const Realization& r = rs[i];
    EXPECT_TRUE(r.states.allFinite()) << i;  // the last finite state is held, never inf/NaN
    EXPECT_TRUE(r.controls.allFinite()) << i;
    const bool diverges = r.parameters[0] > 1.0;
    if (diverges) {
      EXPECT_EQ(r.status, RealizationStatus::NonFiniteState) << i;
      ++nonFinite;
    } else if (i % 2 == 0) {
      EXPECT_EQ(r.status, RealizationStatus::SolverIssue) << i;
      ++solverIssue;
    } else {
      EXPECT_EQ(r.status, RealizationStatus::Ok) << i;
    }
  }
  EXPECT_GT(nonFinite, 50);
  EXPECT_GT(solverIssue, 25);
  const ValidationStatistics st = validate(rs, ObstacleSet{});
  EXPECT_EQ(st.finiteRealizations, 200 - nonFinite);
  // Statistics over the finite realizations only: x_N = N dt a u = a, a ~ U(0.5, 1.0].
  const double meanA = [&] {
    double sum = 0.0;
    for (const auto& r : rs)
      if (r.status != RealizationStatus::NonFiniteState) sum += r.parameters[0];
    return sum / (200 - nonFinite);
  }();
  EXPECT_NEAR(st.mean[10][0], meanA, 1e-12);
  for (int k = 0; k <= 10; ++k) {
    EXPECT_TRUE(st.mean[k].allFinite());
    EXPECT_TRUE(st.covariance[k].allFinite());
  }
}

// Coverage tests the region s(p) describes: with a variance floor f, the floored distance
// sum_a proj_a^2 (1 + f) / (l_a + f l_max). Sigma = diag(1, 0.01), s = 1: the point (0, 0.2) is
// outside the plain ellipsoid (D = 4) and inside the floored one at f = 0.1 (D = 0.4); (0.9, 0)
// is inside both (the largest direction keeps its weight), (0, 0.35) outside both (D = 1.225).
TEST(ValidationAccumulator, CoverageUsesTheVarianceFloorOfItsScaling) {
  Prediction prediction;
  Eigen::MatrixXd sigma = Eigen::MatrixXd::Zero(2, 2);
  sigma(0, 0) = 1.0;
  sigma(1, 1) = 0.01;
  prediction.mean.assign(2, Eigen::VectorXd::Zero(2));
  prediction.covariance.assign(2, sigma);
  prediction.scaling = Eigen::VectorXd::Ones(2);
  const ObstacleSet obstacles{{0, 1}, {Eigen::VectorXd::Constant(2, 10.0)}, {0.1}};
  for (const double floor : {0.0, 0.1}) {
    prediction.varianceFloor = floor;
    ValidationAccumulator acc(2, 2, obstacles, &prediction);
    Eigen::VectorXd collisions(2);
    Eigen::Matrix<double, 2, 3> points;
    points << 0.0, 0.9, 0.0, 0.2, 0.0, 0.35;
    for (int i = 0; i < 3; ++i) {
      Realization r;
      r.states = Eigen::MatrixXd::Zero(2, 2);
      r.states.col(1) = points.col(i);
      acc.add(r, collisions);
    }
    const ValidationStatistics st = acc.statistics();
    EXPECT_DOUBLE_EQ(st.coverage[1], floor > 0 ? 2.0 / 3.0 : 1.0 / 3.0) << floor;
  }
  // A direction without spread: f = 0 counts any deviation along it as outside; f = 0.1 gives it
  // the finite weight (1 + f) / (f l_max): (0, 0.05) has D = 0.0025 * 11 = 0.0275, inside.
  prediction.covariance.assign(2, sigma);
  for (auto& c : prediction.covariance) c(1, 1) = 0.0;
  for (const double floor : {0.0, 0.1}) {
    prediction.varianceFloor = floor;
    ValidationAccumulator acc(2, 2, obstacles, &prediction);
    Eigen::VectorXd collisions(2);
    Realization r;
    r.states = Eigen::MatrixXd::Zero(2, 2);
    for (const double y : {0.05, -0.05}) {  // two: the statistics need F > 1
      r.states(1, 1) = y;
      acc.add(r, collisions);
    }
    const ValidationStatistics st = acc.statistics();
    ASSERT_EQ(st.coverage.size(), 2);
    EXPECT_DOUBLE_EQ(st.coverage[1], floor > 0 ? 1.0 : 0.0) << floor;
  }
}

// A predicted spread at the rounding level of the mean (the quadrotor's position one step after
// hover: standard deviations of 1e-16 m at 3 m) is none: realizations that sit on the mean up to
// rounding are inside (coverage 1, not the 0 of a Mahalanobis distance of noise), one off it by
// a millimetre is outside.
TEST(ValidationAccumulator, SpreadAtTheRoundingLevelCountsAsNone) {
  Prediction prediction;
  Eigen::MatrixXd sigma = Eigen::MatrixXd::Zero(2, 2);
  sigma(0, 0) = 4e-32;
  sigma(1, 1) = 1e-32;
  Eigen::VectorXd mean(2);
  mean << 3.0, -3.0;
  prediction.mean.assign(2, mean);
  prediction.covariance.assign(2, sigma);
  prediction.scaling = Eigen::VectorXd::Zero(2);
  prediction.varianceFloor = 0.01;
  const ObstacleSet obstacles{{0, 1}, {Eigen::VectorXd::Constant(2, 10.0)}, {0.1}};
  ValidationAccumulator acc(2, 2, obstacles, &prediction);
  Eigen::VectorXd collisions(2);
  Realization r;
  r.states = mean.replicate(1, 2);
  for (const double dx : {4.4e-16, -2.2e-16}) {
    r.states(0, 1) = 3.0 + dx;
    acc.add(r, collisions);
  }
  EXPECT_DOUBLE_EQ(acc.statistics().coverage[1], 1.0);
  r.states(0, 1) = 3.001;
  acc.add(r, collisions);
  EXPECT_DOUBLE_EQ(acc.statistics().coverage[1], 2.0 / 3.0);
}
