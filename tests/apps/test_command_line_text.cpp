// What the programs print of user input and how they read integer options: printable() keeps
// valid UTF-8 and escapes every other byte and every control character but tab;
// decimalIntegerCheck() accepts plain decimal integers only.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "gpcddp/apps/resource_estimate.hpp"
#include "gpcddp/apps/scenario.hpp"
#include "gpcddp/apps/usage_error.hpp"

using gpcddp::apps::decimalIntegerCheck;
using gpcddp::apps::printable;

TEST(Printable, KeepsValidUtf8AndEscapesEverythingElse) {
  EXPECT_EQ(printable("plain/path-1.json"), "plain/path-1.json");
  EXPECT_EQ(printable("tab\tnul"), "tab\\x09nul");
  EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(printable("c1 \xc2\x9b end"), "c1 \\xc2\\x9b end");  // U+009B, a C1 control
  EXPECT_EQ(printable("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\x81"),
            "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\x81");  // 2-, 3- and 4-byte forms
  EXPECT_EQ(printable("a\xff"
                      "b"),
            "a\\xffb");
  EXPECT_EQ(printable("\x1b[31mred"), "\\x1b[31mred");
  EXPECT_EQ(printable("nl\nend\x7f"), "nl\\x0aend\\x7f");
  EXPECT_EQ(printable("\xc0\xaf"), "\\xc0\\xaf");                    // overlong '/'
  EXPECT_EQ(printable("\xe0\x80\xaf"), "\\xe0\\x80\\xaf");           // overlong, 3 bytes
  EXPECT_EQ(printable("\xed\xa0\x80"), "\\xed\\xa0\\x80");           // a UTF-16 surrogate
  EXPECT_EQ(printable("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");  // beyond U+10FFFF
  EXPECT_EQ(printable("cut \xe2\x82"), "cut \\xe2\\x82");            // truncated sequence
}

TEST(DecimalIntegerCheck, AcceptsDecimalOnly) {
  for (const char* ok : {"0", "7", "100000", "-4", "9223372036854775807"})
    EXPECT_EQ(decimalIntegerCheck(ok), "") << ok;
  for (const char* bad : {"", "-", "0x10", "0b1", "0o7", " 5", "5 ", "1e2", "5.0", "+3", "１",
                          "9223372036854775808", "18446744073709551616"})
    EXPECT_NE(decimalIntegerCheck(bad), "") << bad;
  const auto realizations = gpcddp::apps::integerInRange(1, 100000000);
  EXPECT_EQ(realizations("100000000"), "");
  EXPECT_EQ(realizations("100000001"), "100000001 is out of range: allowed [1, 100000000]");
  EXPECT_NE(realizations("0"), "");
  EXPECT_NE(realizations("2147483648"), "");
}

// The estimate's sizes against their closed forms: the robot (3 germs, order 2) has
// C(5, 2) = 10 terms, a 30-dimensional expanded state and 3^3 nodes; a second noisy state adds
// a germ (C(6, 2) = 21 terms) and its points; memory and work grow with N as the formula says.
TEST(ResourceEstimate, SizesFollowTheirClosedForms) {
  std::ifstream in(std::string(GPCDDP_DATA_DIR) + "/wheeled_robot.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  gpcddp::apps::ExperimentSpec spec = gpcddp::apps::parseScenario(text, "", "test").spec;
  auto e = gpcddp::apps::estimateResources(spec, 2);
  EXPECT_EQ(e.openLoop.germs, 3);
  EXPECT_EQ(e.openLoop.terms, 10);
  EXPECT_EQ(e.openLoop.expandedSize, 30);
  EXPECT_EQ(e.openLoop.nodes, 27.0);
  EXPECT_EQ(e.recedingHorizon.nodes, 27.0);
  // Memory is affine in N (per-knot workspaces plus the dynamics' fixed tables of
  // 2 (K+1)^2 Q doubles per planner: the open loop's and one per thread).
  const int N = spec.horizon;
  spec.horizon = 2 * N;
  const auto twice = gpcddp::apps::estimateResources(spec, 2);
  spec.horizon = 10 * N;
  const auto longer = gpcddp::apps::estimateResources(spec, 2);
  EXPECT_NEAR(longer.openLoopSecondsPerIteration, 10 * e.openLoopSecondsPerIteration,
              1e-12 * longer.openLoopSecondsPerIteration);
  EXPECT_NEAR(longer.memoryBytes - e.memoryBytes, 9 * (twice.memoryBytes - e.memoryBytes),
              1e-9 * longer.memoryBytes);
  EXPECT_GE(e.memoryBytes, 3 * 16.0 * 10 * 10 * 27);
  spec.horizon = N;
  spec.measurementNoiseStd = Eigen::VectorXd::Zero(3);
  spec.measurementNoiseStd[1] = 0.01;
  e = gpcddp::apps::estimateResources(spec, 2);
  EXPECT_EQ(e.recedingHorizon.germs, 4);
  EXPECT_EQ(e.recedingHorizon.terms, 15);
  EXPECT_EQ(e.recedingHorizon.nodes, 81.0);
  EXPECT_EQ(e.openLoop.germs, 3);  // the plan starts from x0: no noise germ
  // The default scenarios are far below every limit.
  EXPECT_NO_THROW(gpcddp::apps::requireAffordable(spec, 2, false));
  // Uncertain initial states are the plan's germs, not a cycle's (it measures the state).
  spec.measurementNoiseStd.setZero();
  spec.initialStates = {{0, gpcddp::uq::RandomVariable::normal(0, 0.05)},
                        {2, gpcddp::uq::RandomVariable::normal(0, 0.05)}};
  spec.quadraturePoints.assign(5, 3);
  e = gpcddp::apps::estimateResources(spec, 2);
  EXPECT_EQ(e.openLoop.germs, 5);
  EXPECT_EQ(e.openLoop.terms, 21);  // C(7, 2)
  EXPECT_EQ(e.openLoop.nodes, 243.0);
  EXPECT_EQ(e.recedingHorizon.germs, 3);
  EXPECT_EQ(e.recedingHorizon.nodes, 27.0);
}
