// The uq_quadrature tool end to end: output file contents, and bad arguments (exit 2, no file).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "app_runner.hpp"

#include "gpcddp/io/h5_reader.hpp"
#include "gpcddp/uq/gauss_quadrature.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kTool = GPCDDP_UQ_QUADRATURE_PATH;

fs::path scratchDir() {
  return gpcddp::testing::scratchDirectory("gpcddp_test_uq_tool");
}

using Outcome = gpcddp::testing::AppOutcome;

Outcome runTool(const std::string& args) {
  return gpcddp::testing::runApp(kTool.string(), args, scratchDir());
}

}  // namespace

TEST(UqQuadratureTool, WritesTheRuleAndAttributes) {
  const fs::path out = scratchDir() / "jacobi.h5";
  fs::remove(out);
  const Outcome o =
      runTool("--family jacobi --order 7 --alpha 1.5 --beta -0.5 --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.stderrText;
  const gpcddp::io::H5Reader r(out);
  const auto rule = gpcddp::uq::gaussQuadrature(gpcddp::uq::PolynomialFamily::jacobi(1.5, -0.5), 7);
  EXPECT_EQ(r.readVector("/nodes"), rule.nodes);
  EXPECT_EQ(r.readVector("/weights"), rule.weights);
  EXPECT_NEAR(r.readVector("/weights").sum(), 1.0, 1e-15);
  EXPECT_EQ(r.readStringAttribute("/", "family"), "jacobi");
  EXPECT_EQ(r.readIntegerAttribute("/", "order"), 7);
  EXPECT_DOUBLE_EQ(r.readDoubleAttribute("/", "alpha"), 1.5);
  EXPECT_DOUBLE_EQ(r.readDoubleAttribute("/", "beta"), -0.5);
  // Legendre 2-point rule is +-1/sqrt(3), weights 1/2: a published value.
  const fs::path leg = scratchDir() / "legendre.h5";
  fs::remove(leg);
  ASSERT_EQ(runTool("--family legendre --order 2 --out " + leg.string()).status, 0);
  const Eigen::VectorXd nodes = gpcddp::io::H5Reader(leg).readVector("/nodes");
  EXPECT_NEAR(nodes[0], -1 / std::sqrt(3.0), 2.3e-16);
  EXPECT_NEAR(nodes[1], 1 / std::sqrt(3.0), 2.3e-16);
}

// Every family up to N = 10000 (refused before: Hermite from N = 728 and Laguerre from N = 364
// came back with NaN weights): finite, the far tails' weights below the smallest normal double
// written as 0, the file equal to the library's rule.
TEST(UqQuadratureTool, WritesLargeRulesOfEveryFamily) {
  const struct {
    std::string args;
    gpcddp::uq::PolynomialFamily family;
    int order;
  } cases[] = {
      {"--family hermite --order 10000", gpcddp::uq::PolynomialFamily::hermite(), 10000},
      {"--family laguerre --order 10000 --alpha 0.5", gpcddp::uq::PolynomialFamily::laguerre(0.5),
       10000},
      {"--family legendre --order 2001", gpcddp::uq::PolynomialFamily::legendre(), 2001},
      {"--family jacobi --order 3000 --alpha 1.5 --beta -0.5",
       gpcddp::uq::PolynomialFamily::jacobi(1.5, -0.5), 3000},
  };
  for (const auto& c : cases) {
    const fs::path out = scratchDir() / "large.h5";
    fs::remove(out);
    const Outcome o = runTool(c.args + " --out " + out.string());
    ASSERT_EQ(o.status, 0) << c.args << ": " << o.stderrText;
    const gpcddp::io::H5Reader r(out);
    const Eigen::VectorXd nodes = r.readVector("/nodes"), weights = r.readVector("/weights");
    ASSERT_EQ(nodes.size(), c.order) << c.args;
    EXPECT_TRUE(nodes.allFinite() && weights.allFinite()) << c.args;
    EXPECT_NEAR(weights.sum(), 1.0, 1e-14) << c.args;
    const auto rule = gpcddp::uq::gaussQuadrature(c.family, c.order);
    EXPECT_EQ(nodes, rule.nodes) << c.args;
    EXPECT_EQ(weights, rule.weights) << c.args;
    const bool tails = c.family.kind() == gpcddp::uq::FamilyKind::Hermite ||
                       c.family.kind() == gpcddp::uq::FamilyKind::Laguerre;
    EXPECT_EQ((weights.array() == 0.0).any(), tails) << c.args;
    EXPECT_EQ(r.readIntegerAttribute("/", "order"), c.order);
  }
}

TEST(UqQuadratureTool, BadArgumentsExitTwoNamingTheArgumentAndWriteNothing) {
  // Its own directory: ctest runs the other tests of this suite beside it, and their temporary
  // files in the shared scratch directory are theirs.
  const fs::path dir = scratchDir() / "bad_arguments";
  fs::create_directories(dir);
  const fs::path out = dir / "bad.h5";
  const struct {
    std::string args;
    std::string mentions;
  } cases[] = {
      {"--family chebyshev --order 5", "--family"},
      {"--family hermite --order 0", "--order"},
      {"--family hermite --order -3", "--order"},
      {"--family hermite --order abc", "--order"},
      {"--family laguerre --order 4 --alpha -1", "--alpha"},
      {"--family jacobi --order 4 --alpha 0 --beta -2.5", "--beta"},
      {"--family jacobi --order 4 --beta nan", "--beta"},
      {"--family hermite --order 4 --alpha 1", "--alpha"},
      {"--order 4", "--family"},
      {"--family jacobi --order 4 --alpha 1e308", "--alpha"},
      {"--family laguerre --order 4 --alpha 2e6", "--alpha"},
      {"--family legendre --order 10001", "allowed [1, 10000]"},
      {"--family hermite --order 0", "allowed [1, 10000]"},
  };
  for (const auto& c : cases) {
    fs::remove(out);
    const Outcome o = runTool(c.args + " --out " + out.string());
    EXPECT_EQ(o.status, 2) << c.args;
    EXPECT_NE(o.stderrText.find(c.mentions), std::string::npos) << c.args << ": " << o.stderrText;
    EXPECT_EQ(std::count(o.stderrText.begin(), o.stderrText.end(), '\n'), 1) << o.stderrText;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  const Outcome o = runTool("--family hermite --order 3 --out /nonexistent-dir-gpcddp/x.h5");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.stderrText.find("--out"), std::string::npos) << o.stderrText;
  EXPECT_FALSE(fs::exists("/nonexistent-dir-gpcddp/x.h5"));
  // An existing output is kept without --overwrite, replaced with it.
  const fs::path kept = dir / "kept.h5";
  fs::remove(kept);
  ASSERT_EQ(runTool("--family hermite --order 2 --out " + kept.string()).status, 0);
  const Outcome again = runTool("--family hermite --order 5 --out " + kept.string());
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.stderrText.find("--overwrite"), std::string::npos) << again.stderrText;
  EXPECT_EQ(gpcddp::io::H5Reader(kept).readVector("/nodes").size(), 2);
  ASSERT_EQ(runTool("--family hermite --order 5 --overwrite --out " + kept.string()).status, 0);
  EXPECT_EQ(gpcddp::io::H5Reader(kept).readVector("/nodes").size(), 5);
  // An existing output that is not a regular file (a FIFO) is never replaced, even with
  // --overwrite; an output under a regular file is named as such.
  const fs::path fifo = dir / "fifo.h5";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const Outcome toFifo = runTool("--family hermite --order 2 --overwrite --out " + fifo.string());
  EXPECT_EQ(toFifo.status, 2);
  EXPECT_NE(toFifo.stderrText.find("not a regular file"), std::string::npos) << toFifo.stderrText;
  EXPECT_TRUE(fs::is_fifo(fifo));
  fs::remove(fifo);
  const Outcome underFile = runTool("--family hermite --order 2 --out " + kept.string() + "/x.h5");
  EXPECT_EQ(underFile.status, 2);
  EXPECT_NE(underFile.stderrText.find("is not a directory"), std::string::npos)
      << underFile.stderrText;
  // No stray temporary files are left in its directory.
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".partial-"), std::string::npos) << entry.path();
}
