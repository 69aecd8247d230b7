// The gPC validity report of an experiment: the truncation indicator against closed forms, the
// coverage's Clopper-Pearson interval, and the knot from which the prediction is too narrow.
#include <gtest/gtest.h>

#include <limits>

#include "../support/carrier_model.hpp"
#include "gpcddp/apps/experiment.hpp"
#include "gpcddp/montecarlo/clopper_pearson.hpp"

using namespace gpcddp;

// d = 1 Hermite, r = 2: norms gamma_1 = 1, gamma_2 = 2. z = c1 He_1 + c2 He_2 has variance
// c1^2 + 2 c2^2 of which 2 c2^2 in degree 2; a knot without spread reports 0.
TEST(GpcValidity, TruncationIndicatorIsTheHighestDegreesShareOfTheVariance) {
  const ddp::GpcSystem system(std::make_shared<gpcddp::testing::CarrierModel>(),
                              {uq::RandomVariable::normal(0, 1)}, {}, ddp::GpcSettings{2, {3}});
  Eigen::MatrixXd states(3, 3);
  states.col(0) << 5.0, 0.0, 0.0;  // no variance
  states.col(1) << 1.0, 1.0, 1.0;  // 2 / 3
  states.col(2) << 1.0, 0.0, 0.5;  // all of it in degree 2
  const Eigen::MatrixXd t = apps::truncationIndicator(system, states);
  ASSERT_EQ(t.rows(), 3);
  ASSERT_EQ(t.cols(), 1);
  EXPECT_EQ(t(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(t(1, 0), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(t(2, 0), 1.0);
}

TEST(GpcValidity, CoverageIntervalAndTheKnotFromWhichItIsTooNarrow) {
  apps::MethodOutcome m;
  m.statistics.finiteRealizations = 200;
  m.statistics.coverage.resize(5);
  m.statistics.coverage << 1.0, 0.96, 0.90, 0.955, 0.80;  // 200, 192, 180, 191, 160 inside
  const Eigen::MatrixXd ci = apps::coverageInterval(m);
  for (int k = 0; k < 5; ++k) {
    const auto expected =
        montecarlo::clopperPearson(std::lround(m.statistics.coverage[k] * 200), 200);
    EXPECT_DOUBLE_EQ(ci(k, 0), expected.lower) << k;
    EXPECT_DOUBLE_EQ(ci(k, 1), expected.upper) << k;
  }
  // Upper bounds: 180 of 200 gives about 0.94 < 0.95, 191 of 200 about 0.98: the prediction is
  // too narrow from knot 4 on (knot 2 alone is not "from").
  EXPECT_LT(ci(2, 1), 0.95);
  EXPECT_GT(ci(3, 1), 0.95);
  EXPECT_EQ(apps::coverageTooNarrowFrom(ci, 0.95), 4);
  EXPECT_EQ(apps::coverageTooNarrowFrom(ci, 0.5), -1);
  // Every knot below p, "from" or not: knots 2 and 4 (warned as "at knots 2" and "from 4").
  EXPECT_EQ(apps::coverageBelow(ci, 0.95), (std::vector<int>{2, 4}));
  EXPECT_TRUE(apps::coverageBelow(ci, 0.5).empty());
  // No finite realization: no interval (the coverage there is 0 / 0), nothing too narrow.
  m.statistics.finiteRealizations = 0;
  m.statistics.coverage.setConstant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(apps::coverageInterval(m).rows(), 0);
  EXPECT_EQ(apps::coverageTooNarrowFrom(apps::coverageInterval(m), 0.95), -1);
}
