// The experiment programs end to end: bad input (exit 2, a message naming the field, no file),
// the paper's acceptance criteria on small fixed-seed runs, consistency of the recorded
// realizations with the model, and thread-count independence of every dataset.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>

#include <fstream>
#include <nlohmann/json.hpp>

#include "app_runner.hpp"
#include "gpcddp/ddp/models/quadrotor.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"
#include "gpcddp/io/h5_reader.hpp"
#include "gpcddp/montecarlo/clopper_pearson.hpp"
#include "gpcddp/montecarlo/monte_carlo_scaling.hpp"

namespace fs = std::filesystem;
using gpcddp::io::H5Reader;
using gpcddp::testing::runApp;
using nlohmann::json;

namespace {

const std::string kRobot = GPCDDP_WHEELED_ROBOT_PATH;
const std::string kQuadrotor = GPCDDP_QUADROTOR_PATH;
const std::string kSweep = GPCDDP_SCENARIO_SWEEP_PATH;
const fs::path kData = GPCDDP_DATA_DIR;

double chi2inv(double p, int dim) {
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dim), p);
}

fs::path scratch() {
  return gpcddp::testing::scratchDirectory("gpcddp_test_experiment_apps");
}

json defaultScenario(const std::string& name) {
  std::ifstream in(kData / (name + ".json"));
  return json::parse(in);
}

fs::path writeScenario(const json& j, const std::string& name) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << j.dump(2);
  return p;
}

// Replays the recorded controls with the recorded parameters through the model.
template <class Model>
void expectRealizationsReproducible(const H5Reader& r, const std::string& method,
                                    const Model& model) {
  const auto shape = r.shape("/" + method + "/realizations/x");
  const auto x = r.readFlat("/" + method + "/realizations/x");
  const auto u = r.readFlat("/" + method + "/realizations/u");
  const Eigen::MatrixXd params = r.readMatrix("/" + method + "/realizations/params");
  const std::size_t R = shape[0], K = shape[1], n = shape[2],
                    m = static_cast<std::size_t>(model.controlSize());
  for (std::size_t i = 0; i < R; ++i) {
    Eigen::VectorXd state = Eigen::Map<const Eigen::VectorXd>(&x[i * K * n],
                                                              static_cast<Eigen::Index>(n)),
                    next(n);
    for (std::size_t k = 0; k + 1 < K; ++k) {
      const Eigen::VectorXd control = Eigen::Map<const Eigen::VectorXd>(
          &u[(i * (K - 1) + k) * m], static_cast<Eigen::Index>(m));
      model.calc(state, control, params.row(static_cast<Eigen::Index>(i)).transpose(), next);
      const Eigen::VectorXd recorded =
          Eigen::Map<const Eigen::VectorXd>(&x[(i * K + k + 1) * n], static_cast<Eigen::Index>(n));
      ASSERT_EQ(next, recorded) << method << " realization " << i << " knot " << k + 1;
      state = next;
    }
  }
}

}  // namespace

TEST(ExperimentApps, BadInputExitsTwoNamingTheFieldAndWritesNothing) {
  struct Case {
    std::string label, mentions;
    std::function<void(json&)> edit;
  };
  std::vector<Case> cases = {
      {"missing dt", "dt", [](json& j) { j.erase("dt"); }},
      // JSON has no NaN or inf: nlohmann writes them as null, and numbers beyond double are
      // refused by the parser (tests/fuzz/regressions/scenario/number_overflow_1e999).
      {"infinite dt", "dt", [](json& j) { j["dt"] = std::numeric_limits<double>::infinity(); }},
      {"NaN in x0", "x0[1]", [](json& j) { j["x0"][1] = std::nan(""); }},
      {"NaN radius", "obstacles[0].radius", [](json& j) { j["obstacles"][0]["radius"] = NAN; }},
      {"string in weights", "cost.state_weight[0]",
       [](json& j) { j["cost"]["state_weight"][0] = "ten"; }},
      {"object as x_goal", "x_goal", [](json& j) { j["x_goal"] = json::object(); }},
      {"mistyped N", "N", [](json& j) { j["N"] = "sixty"; }},
      {"p = 1", "p", [](json& j) { j["p"] = 1.0; }},
      {"p = 0", "p", [](json& j) { j["p"] = 0.0; }},
      {"negative variance", "parameters[1].variance",
       [](json& j) { j["parameters"][1]["variance"] = -1e-3; }},
      // Degenerate inputs (issue #34, item 5): a parameter without spread.
      {"variance 0", "'parameters[1].variance' = 0 is out of range: allowed (0, 1e+300]",
       [](json& j) { j["parameters"][1]["variance"] = 0.0; }},
      {"uniform of one value", "'parameters[2].high' = 0.2 must be greater than",
       [](json& j) {
         j["parameters"][2] = {
             {"name", "r_L"}, {"distribution", "uniform"}, {"low", 0.2}, {"high", 0.2}};
       }},
      {"unknown distribution", "parameters[0].distribution",
       [](json& j) { j["parameters"][0]["distribution"] = "cauchy"; }},
      {"wrong parameter name", "parameters[2].name",
       [](json& j) { j["parameters"][2]["name"] = "r_X"; }},
      {"negative radius", "obstacles[0].radius",
       [](json& j) { j["obstacles"][0]["radius"] = -0.2; }},
      {"H > N", "H", [](json& j) { j["H"] = 61; }},
      {"H < 1", "H", [](json& j) { j["H"] = 0; }},
      {"start inside obstacle", "obstacles[0]",
       [](json& j) {
         j["obstacles"][0]["center"] = {0.1, 0.0};
       }},
      {"goal inside obstacle", "obstacles[1]",
       [](json& j) {
         j["obstacles"][1]["center"] = {3.0, 2.9};
       }},
      {"x0 size", "x0",
       [](json& j) {
         j["x0"] = {0.0, 0.0};
       }},
      {"center size", "obstacles[2].center",
       [](json& j) {
         j["obstacles"][2]["center"] = {1.0, 1.0, 1.0};
       }},
      {"empty obstacles", "obstacles", [](json& j) { j["obstacles"] = json::array(); }},
      {"lower > upper", "control_bounds.upper[0]",
       [](json& j) { j["control_bounds"]["upper"][0] = -200.0; }},
      {"zero control weight", "cost.control_weight",
       [](json& j) { j["cost"]["control_weight"][0] = 0.0; }},
      {"wrong model", "model", [](json& j) { j["model"] = "quadrotor"; }},
      // Bad physics: beyond 10^6 a state is refused (its square nears the overflow of double).
      {"x0 = 1e300", "x0[0]", [](json& j) { j["x0"][0] = 1e300; }},
      {"noise std 1e300", "measurement_noise_std[2]",
       [](json& j) {
         j["measurement_noise_std"] = {0.0, 0.0, 1e300};
       }},
      {"goal 1e7 m away", "x_goal[0]", [](json& j) { j["x_goal"][0] = 1e7; }},
      // Parameter domains: the wheel base must stay > 0 at every quadrature node and in the bulk.
      {"wheel base mean 0", "(d) reaches d = ", [](json& j) { j["parameters"][0]["mean"] = 0.0; }},
      {"wheel base mean < 0", "the model needs 1e-09 < d < 1e+06",
       [](json& j) { j["parameters"][0]["mean"] = -0.2; }},
      {"uniform wheel base below 0", "(d) reaches d = -0.1",
       [](json& j) {
         j["parameters"][0] = {
             {"name", "d"}, {"distribution", "uniform"}, {"low", -0.1}, {"high", 0.5}};
       }},
      {"wheel base 1e-200 m", "the model needs 1e-09 < d",
       [](json& j) {
         j["parameters"][0] = {
             {"name", "d"}, {"distribution", "normal"}, {"mean", 1e-200}, {"std", 1e-202}};
       }},
      {"uniform wheel base from 0", "(d) reaches d = 0",
       [](json& j) {
         j["parameters"][0] = {
             {"name", "d"}, {"distribution", "uniform"}, {"low", 0.0}, {"high", 0.4}};
       }},
      {"control reference 1e200", "cost.control_reference[0]",
       [](json& j) {
         j["cost"]["control_reference"] = {1e200, 0.0};
       }},
      {"control bound 1e300", "control_bounds.lower[0]",
       [](json& j) { j["control_bounds"]["lower"][0] = -1e300; }},
      {"1001 obstacles", "at most 1000",
       [](json& j) {
         for (int i = 0; i < 998; ++i)
           j["obstacles"].push_back({{"center", {10.0 + i, 10.0}}, {"radius", 0.1}});
       }},
      {"quadrature points <= order", "at least order + 1",
       [](json& j) { j["quadrature_points"] = 2; }},
      // Values in range that would exhaust the machine: the fields, the estimate and --force.
      {"N = 100000", "GiB (open loop: N = 100000", [](json& j) { j["N"] = 100000; }},
      {"order 6", "one MPC step about",
       [](json& j) {
         j["order"] = 6;
         j["quadrature_points"] = 7;
       }},
  };
  // Every required field, missing.
  for (const char* field : {"model", "dt", "N", "H", "order", "p", "x0", "x_goal", "parameters",
                            "obstacles", "cost", "control_bounds"})
    cases.push_back({std::string("missing ") + field, field, [field](json& j) { j.erase(field); }});
  const fs::path out = scratch() / "bad.h5";
  for (const auto& c : cases) {
    json j = defaultScenario("wheeled_robot");
    c.edit(j);
    const fs::path cfg = writeScenario(j, "bad.json");
    fs::remove(out);
    const auto o = runApp(
        kRobot, "--config " + cfg.string() + " --realizations 1 --out " + out.string(), scratch());
    EXPECT_EQ(o.status, 2) << c.label << ": " << o.stderrText;
    EXPECT_NE(o.stderrText.find(c.mentions), std::string::npos) << c.label << ": " << o.stderrText;
    EXPECT_FALSE(fs::exists(out)) << c.label;
  }
  // A quadrotor started tilted past its tilt bounds is refused like a start inside an obstacle.
  for (const double roll : {1.2, 1.04}) {
    json j = defaultScenario("quadrotor");
    j["x0"][3] = roll;
    fs::remove(out);
    const auto o = runApp(kQuadrotor,
                          "--config " + writeScenario(j, "tilted.json").string() +
                              " --realizations 1 --out " + out.string(),
                          scratch());
    EXPECT_EQ(o.status, 2) << roll << ": " << o.stderrText;
    EXPECT_NE(o.stderrText.find("field 'state_bounds[0]'"), std::string::npos) << o.stderrText;
    EXPECT_NE(o.stderrText.find("excludes the start x0 (phi = " +
                                std::string(roll == 1.2 ? "1.2" : "1.04")),
              std::string::npos)
        << o.stderrText;
    EXPECT_FALSE(fs::exists(out));
  }
  const fs::path good = writeScenario(defaultScenario("wheeled_robot"), "good.json");
  const std::vector<std::pair<std::string, std::string>> options = {
      {"--config /nonexistent/scenario.json", "--config"},
      {"--config " + (scratch() / "notjson.json").string(), "JSON"},
      {"--config " + good.string() + " --realizations 0", "--realizations"},
      {"--config " + good.string() + " --method everything", "--method"},
      {"--config " + good.string() + " --method gpc_cddp,", "--method"},
      {"--config " + good.string() + " --method mpc_cddp,mpc_cddp", "twice"},
      {"--config " + good.string() + " --threads 0", "--threads"},
      {"--config " + good.string() + " --seed -4", "--seed"},
      {"--config " + good.string() + " --bogus", "bogus"},
      // Counts and seeds in decimal only (CLI11 alone would read 0x10 as 16 and '' as 0).
      {"--config " + good.string() + " --realizations 0x10", "'0x10' is not a decimal integer"},
      {"--config " + good.string() + " --realizations ''", "'' is not a decimal integer"},
      {"--config " + good.string() + " --seed 0b1", "'0b1' is not a decimal integer"},
      {"--config " + good.string() + " --threads ' 2'", "' 2' is not a decimal integer"},
      // A directory as --config says so; a device is not read.
      {"--config " + scratch().string(), "is a directory"},
      {"--config /dev/zero", "is not a regular file"},
      // Beyond the range, never clamped.
      {"--config " + good.string() + " --seed 9223372036854775808", "beyond the 64-bit"},
      {"--config " + good.string() + " --realizations 100000001", "out of range"},
      {"--config " + good.string() + " --threads 100000", "out of range"},
  };
  std::ofstream(scratch() / "notjson.json") << "{ \"model\": ";
  for (const auto& [args, mentions] : options) {
    fs::remove(out);
    const auto o = runApp(kRobot, args + " --out " + out.string(), scratch());
    EXPECT_EQ(o.status, 2) << args << ": " << o.stderrText;
    EXPECT_NE(o.stderrText.find(mentions), std::string::npos) << args << ": " << o.stderrText;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  // A dangling symbolic link as --out exists: refused at the start, not after the run.
  const fs::path link = scratch() / "dangling.h5";
  fs::remove(link);
  fs::create_symlink(scratch() / "nowhere" / "target.h5", link);
  auto linked = runApp(kRobot, "--config " + good.string() + " --out " + link.string(), scratch());
  EXPECT_EQ(linked.status, 2) << linked.stderrText;
  EXPECT_NE(linked.stderrText.find("exists: pass --overwrite"), std::string::npos)
      << linked.stderrText;
  fs::remove(link);
  // Unwritable output path, and an existing output without --overwrite (left untouched).
  auto o = runApp(kRobot, "--config " + good.string() + " --out /nonexistent-dir/x.h5", scratch());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.stderrText.find("--out"), std::string::npos);
  // Under /proc no file can be created, even by root (whom access(W_OK) lets pass).
  o = runApp(kRobot, "--config " + good.string() + " --out /proc/gpcddp.h5", scratch());
  EXPECT_EQ(o.status, 2) << o.stderrText;
  EXPECT_NE(o.stderrText.find("'/proc/gpcddp.h5': no file can be created there"), std::string::npos)
      << o.stderrText;
  // Bytes of user input that are not UTF-8 (or are control characters) are never echoed raw.
  o = runApp(kRobot,
             "--config \"$(printf '/tmp/gpcddp-\\377\\033[31m.json')\" --out " + out.string(),
             scratch());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.stderrText.find("gpcddp-\\xff\\x1b[31m.json"), std::string::npos) << o.stderrText;
  EXPECT_EQ(o.stderrText.find('\xff'), std::string::npos);
  EXPECT_EQ(o.stderrText.find('\x1b'), std::string::npos);
  std::ofstream(out) << "precious";
  o = runApp(kRobot, "--config " + good.string() + " --realizations 1 --out " + out.string(),
             scratch());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.stderrText.find("--overwrite"), std::string::npos);
  std::ifstream in(out);
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(content, "precious");
  fs::remove(out);
  // --out naming the scenario file itself, even with --overwrite (also by a link to it): the
  // result would replace the scenario. Refused, the scenario kept.
  const fs::path own = writeScenario(defaultScenario("wheeled_robot"), "own.json");
  const std::string scenarioText = gpcddp::testing::slurpFile(own);
  const fs::path ownLink = scratch() / "own_link.json";
  fs::remove(ownLink);
  fs::create_symlink(own, ownLink);
  for (const fs::path& target : {own, ownLink}) {
    o = runApp(
        kRobot,
        "--config " + own.string() + " --realizations 1 --overwrite --out " + target.string(),
        scratch());
    EXPECT_EQ(o.status, 2) << o.stderrText;
    EXPECT_NE(o.stderrText.find("is the file --config '" + own.string() +
                                "' reads: give the output another name"),
              std::string::npos)
        << o.stderrText;
    EXPECT_EQ(gpcddp::testing::slurpFile(own), scenarioText);
  }
  o = runApp(kSweep,
             "--config " + own.string() + " --layouts 1 --realizations 1 --overwrite --out " +
                 own.string(),
             scratch());
  EXPECT_EQ(o.status, 2) << o.stderrText;
  EXPECT_NE(o.stderrText.find("is the file --config"), std::string::npos) << o.stderrText;
  EXPECT_EQ(gpcddp::testing::slurpFile(own), scenarioText);
  fs::remove(ownLink);
  // No temporary file of this test's output (other tests stream into the same directory).
  for (const auto& e : fs::directory_iterator(scratch()))
    EXPECT_NE(e.path().filename().string().rfind("bad.h5.partial-", 0), 0u) << e.path();
}

// A file describes itself: names and units of states, controls, parameters and obstacle columns,
// units on the datasets, what built it, and the resolved scenario, which reruns the experiment
// without the original JSON to the same datasets.
TEST(ExperimentApps, FilesDescribeThemselvesAndRerunFromTheirResolvedScenario) {
  const fs::path first = scratch() / "described.h5", second = scratch() / "rerun.h5";
  auto o =
      runApp(kRobot, "--realizations 4 --seed 7 --overwrite --out " + first.string(), scratch());
  ASSERT_EQ(o.status, 0) << o.stderrText;
  const H5Reader r(first);
  EXPECT_EQ(r.readStrings("/scenario/state_units"), (std::vector<std::string>{"m", "m", "rad"}));
  EXPECT_EQ(r.readStrings("/scenario/control_names"),
            (std::vector<std::string>{"phidot_R", "phidot_L"}));
  EXPECT_EQ(r.readStrings("/scenario/control_units"), (std::vector<std::string>{"rad/s", "rad/s"}));
  EXPECT_EQ(r.readStrings("/scenario/param_units"), (std::vector<std::string>{"m", "m", "m"}));
  EXPECT_EQ(r.readStrings("/scenario/obstacle_columns"),
            (std::vector<std::string>{"x", "y", "radius"}));
  EXPECT_EQ(r.readStringAttribute("/gpc_mpc_cddp/realizations/x", "units"),
            "per state: /scenario/state_units");
  EXPECT_EQ(r.readStringAttribute("/gpc_mpc_cddp/realizations/solve_time", "units"), "s");
  EXPECT_EQ(r.readStringAttribute("/", "program"), "wheeled_robot");
  EXPECT_NE(r.readStringAttribute("/", "dependencies").find("Eigen 3.4"), std::string::npos);
  EXPECT_FALSE(r.readStringAttribute("/", "compiler").empty());
  const std::string resolved = r.readStringAttribute("/scenario", "resolved");
  const fs::path cfg = scratch() / "resolved.json";
  std::ofstream(cfg) << resolved;
  // The resolved scenario holds the command line's seed and realizations.
  EXPECT_NE(resolved.find("\"seed\": 7"), std::string::npos);
  EXPECT_NE(resolved.find("\"realizations\": 4"), std::string::npos);
  o = runApp(kRobot, "--config " + cfg.string() + " --overwrite --out " + second.string(),
             scratch());
  ASSERT_EQ(o.status, 0) << o.stderrText;
  const H5Reader again(second);
  for (const char* d :
       {"/gpc_cddp/plan/u", "/gpc_mpc_cddp/realizations/x", "/mpc_cddp/realizations/u"})
    EXPECT_EQ(again.readFlat(d), r.readFlat(d)) << d;
  EXPECT_EQ(again.readStringAttribute("/scenario", "resolved"), resolved);
  fs::remove(first);
  fs::remove(second);
}

// Values in range that would exhaust the machine are refused before anything runs (cases in
// BadInputExitsTwoNamingTheFieldAndWritesNothing); --force runs them.
TEST(ExperimentApps, ScenariosAboveTheResourceLimitsRunWithForce) {
  const fs::path out = scratch() / "expensive.h5";
  // --force runs it (the deterministic MPC alone: quick whatever the gPC sizes).
  json j = defaultScenario("wheeled_robot");
  j["order"] = 6;
  j["quadrature_points"] = 7;
  const fs::path cfg = writeScenario(j, "expensive.json");
  const auto o = runApp(kRobot,
                        "--config " + cfg.string() +
                            " --realizations 1 --method mpc_cddp --force "
                            "--out " +
                            out.string(),
                        scratch());
  EXPECT_EQ(o.status, 0) << o.stderrText;
  EXPECT_TRUE(fs::exists(out));
  fs::remove(out);
}

// Bad physics at the edge of what is accepted (states and noise of 10^6, a goal 10^6 m from the
// obstacles, a wheel base whose normal tail reaches below 0 and is redrawn): every float dataset
// and attribute of the file is finite.
TEST(ExperimentApps, BadPhysicsRunsWriteNoNonFiniteValue) {
  const std::vector<std::pair<std::string, std::function<void(json&)>>> cases = {
      {"x0 and goal 1e6 m out",
       [](json& j) {
         j["x0"][0] = 1e6;
         j["x_goal"][0] = 1e6 - 3.0;
       }},
      {"noise 1e6",
       [](json& j) {
         j["measurement_noise_std"] = {1e6, 1e6, 1e6};
       }},
      {"wide wheel base", [](json& j) { j["parameters"][0]["variance"] = 0.0016; }},
  };
  const fs::path out = scratch() / "bad_physics.h5";
  for (const auto& [label, edit] : cases) {
    json j = defaultScenario("wheeled_robot");
    edit(j);
    const fs::path cfg = writeScenario(j, "bad_physics.json");
    const auto o = runApp(
        kRobot, "--config " + cfg.string() + " --realizations 3 --overwrite --out " + out.string(),
        scratch());
    ASSERT_EQ(o.status, 0) << label << ": " << o.stderrText;
    const H5Reader r(out);
    const auto bad = r.nonFiniteValues();
    EXPECT_TRUE(bad.empty()) << label << ": " << bad.front();
  }
  fs::remove(out);
}

// A goal that the model's top speed cannot reach within N (here 20 m/s, 1.2 s: at most 24 m, the
// straight line; and a goal walled in) is refused before the run, naming the field, with exit 2
// and no file; N raised to the knots the message asks for runs.
TEST(ExperimentApps, UnreachableGoalsAreRefusedBeforeTheRun) {
  const fs::path out = scratch() / "unreachable.h5";
  fs::remove(out);
  json j = defaultScenario("wheeled_robot");
  j["x_goal"] = {30.0, 0.0, 0.0};
  auto o = runApp(kRobot,
                  "--config " + writeScenario(j, "unreachable.json").string() +
                      " --realizations 1 --method mpc_cddp --out " + out.string(),
                  scratch());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.stderrText.find("field 'x_goal' is out of reach within N = 60 knots (1.2 s) at the "
                              "model's limits"),
            std::string::npos)
      << o.stderrText;
  EXPECT_NE(o.stderrText.find("N must be at least 75 knots"), std::string::npos) << o.stderrText;
  // A goal 424 m away (issue #34, item 8): refused the same way, before any solve "converged"
  // standing still.
  j["x_goal"] = {300.0, 300.0, 0.0};
  o = runApp(kRobot,
             "--config " + writeScenario(j, "unreachable.json").string() +
                 " --realizations 1 --out " + out.string(),
             scratch());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.stderrText.find("field 'x_goal' is out of reach within N = 60 knots"),
            std::string::npos)
      << o.stderrText;
  EXPECT_NE(o.stderrText.find("N must be at least 1061 knots"), std::string::npos) << o.stderrText;
  EXPECT_FALSE(fs::exists(out));
  j["x_goal"] = {30.0, 0.0, 0.0};
  EXPECT_FALSE(fs::exists(out));
  j["N"] = 75;
  o = runApp(kRobot,
             "--config " + writeScenario(j, "unreachable.json").string() +
                 " --realizations 1 --method mpc_cddp --out " + out.string(),
             scratch());
  EXPECT_EQ(o.status, 0) << o.stderrText;
  fs::remove(out);
  // Walled in by a ring of discs: no collision-free way at all.
  j = defaultScenario("wheeled_robot");
  j["obstacles"] = json::array();
  for (int i = 0; i < 12; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 12.0;
    j["obstacles"].push_back(
        {{"center", {3.0 + 0.6 * std::cos(a), 3.0 + 0.6 * std::sin(a)}}, {"radius", 0.2}});
  }
  o = runApp(kRobot,
             "--config " + writeScenario(j, "unreachable.json").string() +
                 " --realizations 1 --method mpc_cddp --out " + out.string(),
             scratch());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.stderrText.find("field 'x_goal' cannot be reached from x0"), std::string::npos)
      << o.stderrText;
  EXPECT_FALSE(fs::exists(out));
}

// The robot's Monte Carlo s(p) with the default file's options (scrambled Sobol', M = 16384,
// reuse within 1e-3):
// every knot of the robot's open-loop plan within 2 % of an independent plain Monte Carlo
// estimate from 2 10^5 germs (its own error is about 0.3 %), at two seeds; the recorded interval
// holds the plan's value and has the size of the allowed error, the Gaussian reference is
// chi2inv(p, rank).
TEST(ExperimentApps, RobotPlanScalingIsWithinTwoPercentOfAnIndependentEstimate) {
  json sc = defaultScenario("wheeled_robot");
  sc["scaling"]["source"] = "monte_carlo";  // the default file's sampling options
  const fs::path config = writeScenario(sc, "robot_monte_carlo.json");
  std::vector<gpcddp::uq::RandomVariable> params;
  for (const auto& p : sc["parameters"])
    params.push_back(gpcddp::uq::RandomVariable::normalFromVariance(p["mean"], p["variance"]));
  const int order = sc["order"], points = sc["quadrature_points"];
  const auto system = std::make_shared<gpcddp::ddp::GpcSystem>(
      std::make_shared<gpcddp::ddp::WheeledRobot>(sc["dt"].get<double>()), params,
      std::vector<gpcddp::ddp::UncertainInitialState>{},
      gpcddp::ddp::GpcSettings{order, std::vector<int>(params.size(), points)});
  // The independent estimate of the same quantity: plain draws, the scenario's variance floor.
  gpcddp::montecarlo::MonteCarloScalingOptions plain;
  plain.samples = 200000;
  plain.sampling = gpcddp::montecarlo::GermSampling::Random;
  plain.varianceFloor = sc["scaling"]["variance_floor"].get<double>();
  ASSERT_GT(plain.varianceFloor, 0.0);
  gpcddp::montecarlo::MonteCarloScaling reference(*system, plain, 20261216);
  for (int seed : {1, 2}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const fs::path out = scratch() / ("scaling" + std::to_string(seed) + ".h5");
    fs::remove(out);
    const auto o = runApp(kRobot,
                          "--config " + config.string() + " --method gpc_cddp --realizations 4" +
                              " --seed " + std::to_string(seed) + " --out " + out.string(),
                          scratch());
    ASSERT_EQ(o.status, 0) << o.stderrText;
    const H5Reader r(out);
    const auto shape = r.shape("/gpc_cddp/plan/coeffs");
    const auto coeffs = r.readFlat("/gpc_cddp/plan/coeffs");
    const auto s = r.readFlat("/gpc_cddp/plan/s_p");
    const Eigen::MatrixXd ci = r.readMatrix("/gpc_cddp/plan/s_p_ci");
    const auto gaussian = r.readFlat("/gpc_cddp/plan/s_p_gaussian");
    const std::size_t knots = shape[0], n = shape[1], K1 = shape[2];
    ASSERT_EQ(ci.rows(), static_cast<Eigen::Index>(knots));
    EXPECT_EQ(r.readIntegerAttribute("/scenario", "scaling_samples"), 16384);
    EXPECT_EQ(r.readIntegerAttribute("/scenario", "scaling_open_loop_samples"), 32768);
    EXPECT_EQ(r.readIntegerAttribute("/gpc_cddp/plan/s_p", "samples"), 32768);
    // Knot 0 has no spread: s = 0, inside its interval [0, 0].
    EXPECT_EQ(s[0], 0.0);
    EXPECT_EQ(ci(0, 0), 0.0);
    EXPECT_EQ(ci(0, 1), 0.0);
    for (std::size_t k = 1; k < knots; ++k) {
      Eigen::VectorXd X(static_cast<Eigen::Index>(n * K1));
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < K1; ++j)
          X[system->index(static_cast<int>(i), static_cast<int>(j))] = coeffs[(k * n + i) * K1 + j];
      const auto e = reference.estimate(*system, {0, 1}, X, 0.95);
      ASSERT_GT(e.quantile.value, 0.0) << k;
      EXPECT_NEAR(s[k] / e.quantile.value, 1.0, 0.02) << "knot " << k;
      EXPECT_DOUBLE_EQ(gaussian[k], e.gaussian) << k;
      EXPECT_LE(ci(static_cast<Eigen::Index>(k), 0), s[k] * (1 + 2e-3)) << k;
      EXPECT_GE(ci(static_cast<Eigen::Index>(k), 1), s[k] * (1 - 2e-3)) << k;
      // The interval from 16 randomizations is informative: of the size of the error allowed.
      const double halfWidth =
          0.5 * (ci(static_cast<Eigen::Index>(k), 1) - ci(static_cast<Eigen::Index>(k), 0));
      EXPECT_GT(halfWidth, 1e-3 * s[k]) << k;
      EXPECT_LT(halfWidth, 0.03 * s[k]) << k;
    }
  }
}

TEST(ExperimentApps, RobotReproducesThePapersStoryAtThreeSeeds) {
  // The paper's claims, each at three seeds (R = 20 each), and the deterministic MPC's excess of
  // collisions over the pooled 60 realizations with its Clopper-Pearson interval.
  long detCollided = 0, gpcCollided = 0, pooled = 0;
  for (int seed : {3, 4, 5}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const fs::path out = scratch() / ("robot" + std::to_string(seed) + ".h5");
    fs::remove(out);
    const auto o = runApp(
        kRobot, "--realizations 20 --seed " + std::to_string(seed) + " --out " + out.string(),
        scratch());
    ASSERT_EQ(o.status, 0) << o.stderrText;
    EXPECT_NE(o.stdoutText.find("gpc_mpc_cddp"), std::string::npos);
    const H5Reader r(out);
    // gPC MPC CDDP reaches the goal and keeps every knot's collision rate within 1 - p.
    EXPECT_GE(r.readDoubleAttribute("/gpc_mpc_cddp/summary", "reach_rate"), 0.85);
    EXPECT_LE(r.readDoubleAttribute("/gpc_mpc_cddp/summary", "max_knot_collision_rate"), 0.05);
    // Open-loop gPC CDDP does not get through the gap between the two large obstacles: its mean
    // never crosses the line x + y = 3 through the gap, and no realization reaches the goal.
    const Eigen::MatrixXd planMean = r.readMatrix("/gpc_cddp/plan/mean");
    EXPECT_LT((planMean.col(0) + planMean.col(1)).maxCoeff(), 3.0);
    EXPECT_EQ(r.readDoubleAttribute("/gpc_cddp/summary", "reach_rate"), 0.0);
    EXPECT_EQ(r.readStringAttribute("/gpc_cddp/plan", "status"), "converged");
    // The paper's baseline applies every solve's plan: no previous plan, no standstill.
    for (const std::int64_t code : r.readIntegers("/mpc_cddp/realizations/cycle_outcome"))
      EXPECT_TRUE(code == 0 || code == 1 || code == 4) << code;
    // Deterministic MPC CDDP collides in clearly more realizations than gPC MPC CDDP.
    const double det = r.readDoubleAttribute("/mpc_cddp/summary", "collision_prob");
    const double gpc = r.readDoubleAttribute("/gpc_mpc_cddp/summary", "collision_prob");
    EXPECT_GE(det, gpc + 0.1);
    detCollided += std::lround(20 * det);
    gpcCollided += std::lround(20 * gpc);
    pooled += 20;
    // What each cycle applied: R x N codes 0..4, none of them a cycle without a feasible plan.
    const auto outcome = r.readIntegers("/gpc_mpc_cddp/realizations/cycle_outcome");
    EXPECT_EQ(r.shape("/gpc_mpc_cddp/realizations/cycle_outcome"),
              (std::vector<std::size_t>{20, 60}));
    EXPECT_EQ(std::count(outcome.begin(), outcome.end(), 4), 0);
    // Per cycle: the solve's iterations within the budget (15; the plan before the start warm-
    // starts the first cycle), and a plan applied as the solve's own (outcomes 0, 1) predicted
    // feasible to the gPC MPC margin; the longest fallback run as the outcomes give it.
    const auto iterations = r.readIntegers("/gpc_mpc_cddp/realizations/cycle_iterations");
    const auto violation = r.readFlat("/gpc_mpc_cddp/realizations/cycle_violation");
    ASSERT_EQ(iterations.size(), outcome.size());
    ASSERT_EQ(violation.size(), outcome.size());
    for (std::size_t i = 0; i < outcome.size(); ++i) {
      EXPECT_LE(iterations[i], 15) << i;
      if (outcome[i] <= 1) {
        EXPECT_LE(violation[i], 1e-2) << i;  // the gPC MPC margin
      }
    }
    const auto longest = r.readIntegers("/gpc_mpc_cddp/realizations/longest_fallback_run");
    ASSERT_EQ(longest.size(), 20u);
    for (std::size_t j = 0; j < 20; ++j) {
      long run = 0, most = 0;
      for (std::size_t k = 0; k < 60; ++k) {
        run = outcome[60 * j + k] >= 2 ? run + 1 : 0;
        most = std::max(most, run);
      }
      EXPECT_EQ(longest[j], most) << j;
    }
    // Nothing runs away: every realization ends inside the box spanned by start, goal and the
    // obstacles, grown by 1 m.
    const auto x = r.readFlat("/gpc_mpc_cddp/realizations/x");
    for (std::size_t j = 0; j < 20; ++j) {
      const double px = x[(61 * j + 60) * 3], py = x[(61 * j + 60) * 3 + 1];
      EXPECT_GT(px, -1.0) << j;
      EXPECT_LT(px, 4.0) << j;
      EXPECT_GT(py, -1.0) << j;
      EXPECT_LT(py, 4.0) << j;
    }
    if (seed != 3) continue;
    // Layout details of the contract. The default gPC MPC follows a guide path (the straight
    // line's target wherever it sees the goal); the deterministic MPC tracks the goal.
    ASSERT_TRUE(r.exists("/scenario/guide"));
    EXPECT_EQ(r.readStringAttribute("/scenario/guide", "methods"), "gpc_mpc_cddp");
    EXPECT_EQ(r.shape("/gpc_mpc_cddp/realizations/x"), (std::vector<std::size_t>{20, 61, 3}));
    EXPECT_EQ(r.shape("/gpc_mpc_cddp/realizations/u"), (std::vector<std::size_t>{20, 60, 2}));
    EXPECT_EQ(r.shape("/gpc_mpc_cddp/cycles/mean"), (std::vector<std::size_t>{60, 11, 3}));
    EXPECT_EQ(r.shape("/gpc_mpc_cddp/cycles/cov"), (std::vector<std::size_t>{60, 11, 3, 3}));
    EXPECT_EQ(r.shape("/gpc_mpc_cddp/cycles/outcome"), (std::vector<std::size_t>{60}));
    EXPECT_EQ(r.shape("/gpc_cddp/plan/coeffs"), (std::vector<std::size_t>{61, 3, 10}));
    EXPECT_EQ(r.shape("/basis/multi_indices"), (std::vector<std::size_t>{10, 3}));
    // Sobol' indices [knot, state, germ] as their definition gives them from the file's own
    // coefficients, multi-indices and norms: variance shares of the terms in germ a alone
    // (first) and of all terms involving germ a (total).
    EXPECT_EQ(r.shape("/gpc_cddp/plan/sobol_total"), (std::vector<std::size_t>{61, 3, 3}));
    EXPECT_EQ(r.shape("/gpc_mpc_cddp/cycles/sobol_total"),
              (std::vector<std::size_t>{60, 11, 3, 3}));
    EXPECT_EQ(r.readStrings("/gpc_cddp/plan/sobol_germs"),
              (std::vector<std::string>{"d", "r_R", "r_L"}));
    {
      const auto coeffs = r.readFlat("/gpc_cddp/plan/coeffs");
      const auto first = r.readFlat("/gpc_cddp/plan/sobol_first");
      const auto total = r.readFlat("/gpc_cddp/plan/sobol_total");
      const auto mi = r.readIntegers("/basis/multi_indices");
      const Eigen::VectorXd norms = r.readVector("/basis/norms");
      for (int k : {1, 20, 60})
        for (int i = 0; i < 3; ++i) {
          double var = 0.0, f[3] = {0, 0, 0}, t[3] = {0, 0, 0};
          for (int j = 1; j < 10; ++j) {
            const double part = std::pow(coeffs[(k * 3 + i) * 10 + j], 2) * norms[j];
            var += part;
            int active = 0;
            for (int a = 0; a < 3; ++a) active += mi[j * 3 + a] != 0;
            for (int a = 0; a < 3; ++a)
              if (mi[j * 3 + a] != 0) {
                t[a] += part;
                if (active == 1) f[a] += part;
              }
          }
          for (int a = 0; a < 3; ++a) {
            EXPECT_NEAR(first[(k * 3 + i) * 3 + a], var > 0 ? f[a] / var : 0.0, 1e-12);
            EXPECT_NEAR(total[(k * 3 + i) * 3 + a], var > 0 ? t[a] / var : 0.0, 1e-12);
          }
        }
      // Knot 0 is deterministic: no germ moves it.
      for (int i = 0; i < 9; ++i) EXPECT_EQ(total[i], 0.0);
    }
    // The gPC validity report, and s(p) by Monte Carlo (the default) with its interval and the
    // chi2inv reference beside it (rank 1 at knot 1, where only the heading has spread yet).
    EXPECT_EQ(r.shape("/gpc_cddp/plan/truncation_indicator"), (std::vector<std::size_t>{61, 3}));
    EXPECT_EQ(r.shape("/gpc_cddp/summary/coverage_ci"), (std::vector<std::size_t>{61, 2}));
    const Eigen::MatrixXd sci = r.readMatrix("/gpc_cddp/plan/s_p_ci");
    const Eigen::VectorXd sp = r.readVector("/gpc_cddp/plan/s_p");
    const Eigen::VectorXd gaussian = r.readVector("/gpc_cddp/plan/s_p_gaussian");
    for (Eigen::Index k = 1; k < sp.size(); ++k) {
      EXPECT_DOUBLE_EQ(gaussian[k], k == 1 ? chi2inv(0.95, 1) : chi2inv(0.95, 2)) << k;
      EXPECT_LT(sci(k, 0), sci(k, 1)) << k;
      // The plan's s(p), reused within 1e-2 of its shape, is within 1 % of a fresh estimate.
      EXPECT_NEAR(sp[k] / (0.5 * (sci(k, 0) + sci(k, 1))), 1.0, 1e-2) << k;
    }
    const Eigen::MatrixXd cov = r.readMatrix("/gpc_cddp/summary/coverage_ci");
    const Eigen::VectorXd c = r.readVector("/gpc_cddp/summary/coverage");
    EXPECT_TRUE((cov.col(0).array() <= c.array()).all() && (c.array() <= cov.col(1).array()).all());
    const std::int64_t narrow =
        r.readIntegerAttribute("/gpc_cddp/summary", "coverage_too_narrow_from_knot");
    EXPECT_TRUE(narrow == -1 || cov(narrow, 1) < 0.95);
    EXPECT_FALSE(r.exists("/gpc_cddp/realizations/cycle_outcome")) << "open loop: no cycles";
    EXPECT_EQ(r.readStrings("/scenario/param_names"),
              (std::vector<std::string>{"d", "r_R", "r_L"}));
    EXPECT_EQ(r.readIntegerAttribute("/scenario", "N"), 60);
    EXPECT_EQ(r.readIntegerAttribute("/scenario", "seed"), 3);
    EXPECT_NEAR(r.readVector("/scenario/param_b")[0], std::sqrt(1.5e-3), 1e-15);
    // Open-loop solve time only at k = 0.
    const Eigen::MatrixXd st = r.readMatrix("/gpc_cddp/realizations/solve_time");
    EXPECT_GT(st(0, 0), 0.0);
    EXPECT_EQ(st.rightCols(59).cwiseAbs().maxCoeff(), 0.0);
    // The recorded realizations are consistent with the model.
    const gpcddp::ddp::WheeledRobot robot(0.02);
    for (const char* m : {"gpc_cddp", "gpc_mpc_cddp", "mpc_cddp"})
      expectRealizationsReproducible(r, m, robot);
  }
  const auto det = gpcddp::montecarlo::clopperPearson(detCollided, pooled);
  EXPECT_GT(det.lower, static_cast<double>(gpcCollided) / pooled);
}

// The robot with an uncertain initial pose (d = 6, nested sparse grid), pooled over three seeds
// (R = 40 each): gPC MPC CDDP reaches and keeps the collision rate below 1 - p, the deterministic
// MPC collides clearly more often (measured at R = 1000, seeds 1-4: reach 0.95-0.96 and at most
// 0.2 % collisions against 22-25 %); every realization starts at its own draw of the pose.
TEST(ExperimentApps, RobotWithAnUncertainPoseKeepsItsChanceConstraints) {
  long reached = 0, gpcCollided = 0, detCollided = 0, pooled = 0;
  for (int seed : {1, 2, 3}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const fs::path out = scratch() / ("pose" + std::to_string(seed) + ".h5");
    fs::remove(out);
    const auto o =
        runApp(kRobot,
               "--config " + (kData / "wheeled_robot_uncertain_pose.json").string() +
                   " --realizations 40 --seed " + std::to_string(seed) + " --out " + out.string(),
               scratch());
    ASSERT_EQ(o.status, 0) << o.stderrText;
    const H5Reader r(out);
    EXPECT_EQ(r.readStringAttribute("/gpc_cddp/plan", "status"), "converged");
    EXPECT_EQ(r.readStrings("/gpc_cddp/plan/sobol_germs"),
              (std::vector<std::string>{"d", "r_R", "r_L", "x0:x", "x0:y", "x0:theta"}));
    EXPECT_EQ(r.readStrings("/scenario/initial_state_names"),
              (std::vector<std::string>{"x", "y", "theta"}));
    // The plan starts with the pose's covariance; the cycles with none (the state is measured).
    const auto planCov = r.readFlat("/gpc_cddp/plan/cov");
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(planCov[4 * i], 0.0025, 1e-15);
    const auto cycleCov = r.readFlat("/gpc_mpc_cddp/cycles/cov");
    for (int i = 0; i < 9; ++i) EXPECT_EQ(cycleCov[i], 0.0);
    EXPECT_EQ(r.shape("/gpc_mpc_cddp/cycles/sobol_total"),
              (std::vector<std::size_t>{60, 11, 3, 3}));
    // Every method's realization i starts at the same draw of x0 + offset, and they differ.
    const auto open = r.readFlat("/gpc_cddp/realizations/x");  // R x 61 x 3
    for (const char* m : {"gpc_mpc_cddp", "mpc_cddp"}) {
      const auto x = r.readFlat(std::string("/") + m + "/realizations/x");
      for (int i = 0; i < 40; ++i)
        for (int a = 0; a < 3; ++a) EXPECT_EQ(x[i * 61 * 3 + a], open[i * 61 * 3 + a]) << m;
    }
    double largest = 0.0;
    for (int i = 0; i < 40; ++i) largest = std::max(largest, std::abs(open[i * 61 * 3]));
    EXPECT_GT(largest, 0.02);  // x0 = 0: the realizations' own offsets
    const double gpcReach = r.readDoubleAttribute("/gpc_mpc_cddp/summary", "reach_rate");
    reached += std::lround(40 * gpcReach);
    gpcCollided +=
        std::lround(40 * r.readDoubleAttribute("/gpc_mpc_cddp/summary", "collision_prob"));
    detCollided += std::lround(40 * r.readDoubleAttribute("/mpc_cddp/summary", "collision_prob"));
    pooled += 40;
    const gpcddp::ddp::WheeledRobot robot(0.02);
    expectRealizationsReproducible(r, "gpc_mpc_cddp", robot);
    fs::remove(out);
  }
  using gpcddp::montecarlo::clopperPearson;
  EXPECT_GT(clopperPearson(reached, pooled).lower, 0.85);
  EXPECT_LT(clopperPearson(gpcCollided, pooled).upper, 0.05);
  EXPECT_GT(clopperPearson(detCollided, pooled).lower, 0.05);
}

TEST(ExperimentApps, StressLayoutsKeepThePerKnotCollisionBound) {
  // The stress suite's small version: 3 generated layouts (as a user edits the shipped scenario:
  // a disc or a narrow pair across the straight line, everything else as shipped) x R = 20, at
  // three realization seeds. gPC MPC CDDP keeps every knot's collision rate within 1 - p in every
  // layout and run, reaches the goal in at least 0.85 of each layout's 60 realizations (the
  // suite's claim is 0.9 over 100; 0.85 of 60 fails with probability below 2 % at a true 0.95),
  // falls back in at most 5 % of its cycles in the median run, and no realization ends outside
  // the box spanned by start, goal and obstacles grown by 1 m.
  Eigen::Vector3d reached = Eigen::Vector3d::Zero();
  std::vector<double> fallbackShares;
  for (int seed : {1, 2, 3}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const fs::path out = scratch() / ("sweep" + std::to_string(seed) + ".h5");
    fs::remove(out);
    const auto o = runApp(kSweep,
                          "--layouts 3 --realizations 20 --layout-seed 11 --seed " +
                              std::to_string(seed) + " --out " + out.string(),
                          scratch());
    ASSERT_EQ(o.status, 0) << o.stderrText;
    const H5Reader r(out);
    const Eigen::VectorXd knot = r.readVector("/sweep/gpc_mpc_cddp/max_knot_collision_rate");
    ASSERT_EQ(knot.size(), 3);
    EXPECT_LE(knot.maxCoeff(), 0.05);
    const Eigen::VectorXd low = r.readVector("/sweep/gpc_mpc_cddp/max_knot_ci_low"),
                          high = r.readVector("/sweep/gpc_mpc_cddp/max_knot_ci_high");
    const Eigen::VectorXd reach = r.readVector("/sweep/gpc_mpc_cddp/reach");
    const auto counts = r.readIntegers("/sweep/gpc_mpc_cddp/cycle_outcome_counts");
    const auto configs = r.readStrings("/sweep/config");
    ASSERT_EQ(configs.size(), 3u);
    ASSERT_EQ(counts.size(), 15u);
    for (Eigen::Index i = 0; i < 3; ++i) {
      EXPECT_LE(low[i], knot[i]);
      EXPECT_GE(high[i], knot[i]);
      reached[i] += std::lround(20 * reach[i]);
      const std::int64_t* c = &counts[static_cast<std::size_t>(5 * i)];
      fallbackShares.push_back(static_cast<double>(c[2] + c[3] + c[4]) /
                               static_cast<double>(c[0] + c[1] + c[2] + c[3] + c[4]));
      // The box of start, goal and obstacles, grown by 1 m.
      const json layout = json::parse(configs[static_cast<std::size_t>(i)]);
      Eigen::Vector2d lo(layout["x0"][0], layout["x0"][1]), hi = lo;
      auto grow = [&](double x, double y, double by) {
        lo = lo.cwiseMin(Eigen::Vector2d(x - by, y - by));
        hi = hi.cwiseMax(Eigen::Vector2d(x + by, y + by));
      };
      grow(layout["x_goal"][0], layout["x_goal"][1], 0.0);
      for (const auto& ob : layout["obstacles"])
        grow(ob["center"][0], ob["center"][1], ob["radius"].get<double>());
      const auto x = r.readFlat("/layouts/" + std::to_string(i) + "/gpc_mpc_cddp/x");
      const auto shape = r.shape("/layouts/" + std::to_string(i) + "/gpc_mpc_cddp/x");
      ASSERT_EQ(shape[0], 20u);
      for (std::size_t j = 0; j < 20; ++j) {
        const double* end = &x[(j * shape[1] + shape[1] - 1) * shape[2]];
        EXPECT_TRUE(end[0] > lo.x() - 1.0 && end[0] < hi.x() + 1.0 && end[1] > lo.y() - 1.0 &&
                    end[1] < hi.y() + 1.0)
            << "layout " << i << " realization " << j;
      }
    }
  }
  for (int i = 0; i < 3; ++i) EXPECT_GE(reached[i], 51) << "layout " << i;  // 0.85 of 60
  std::sort(fallbackShares.begin(), fallbackShares.end());
  EXPECT_LE(fallbackShares[fallbackShares.size() / 2], 0.05);
}

TEST(ExperimentApps, StressLayoutsOfTheQuadrotorKeepItUprightAndSafe) {
  // The quadrotor suite's small version: its first 3 perturbed layouts (spheres moved by up to
  // 0.3 m and resized by up to 0.1 m, the route rotated, the start at 2-3.5 m; everything else
  // as shipped) x R = 20, gPC MPC CDDP only. Every knot's collision rate within 1 - p in every
  // layout, reach (0.3 m) in at least 0.85 of the 60 realizations (the suite's claim is 0.9 per
  // layout), no realization tilted past 90 deg or ending outside the box of start, goal and
  // spheres grown by 1 m, and at most one per layout more than 0.5 m below the goal's height,
  // none more than 1 m (the suite's claim is none beyond 0.5 m: in layout 2 a realization of the
  // lowest lift, saturated while it brakes, sinks 0.53-0.66 m below with seeds 1-3, with and
  // without the cold restart; docs/limitations.md).
  const fs::path out = scratch() / "quadrotor_sweep.h5";
  fs::remove(out);
  const auto o = runApp(kSweep,
                        "--config " + std::string(GPCDDP_DATA_DIR) +
                            "/quadrotor.json --method gpc_mpc_cddp --layouts 3 --realizations 20 "
                            "--layout-seed 1 --seed 1 --out " +
                            out.string(),
                        scratch());
  ASSERT_EQ(o.status, 0) << o.stderrText;
  const H5Reader r(out);
  const Eigen::VectorXd knot = r.readVector("/sweep/gpc_mpc_cddp/max_knot_collision_rate");
  const Eigen::VectorXd reach = r.readVector("/sweep/gpc_mpc_cddp/reach");
  const Eigen::VectorXd tilt = r.readVector("/sweep/gpc_mpc_cddp/largest_tilt");
  const Eigen::VectorXd deepest = r.readVector("/sweep/gpc_mpc_cddp/deepest_below_goal");
  const Eigen::VectorXd farthest = r.readVector("/sweep/gpc_mpc_cddp/farthest_final_distance");
  const auto configs = r.readStrings("/sweep/config");
  ASSERT_EQ(knot.size(), 3);
  ASSERT_EQ(configs.size(), 3u);
  EXPECT_LE(knot.maxCoeff(), 0.05);
  EXPECT_GE(std::lround(20 * reach.sum()), 51);
  long reached = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE("layout " + std::to_string(i));
    const json layout = json::parse(configs[i]);
    Eigen::Vector3d lo(layout["x0"][0], layout["x0"][1], layout["x0"][2]), hi = lo;
    const Eigen::Vector3d goal(layout["x_goal"][0], layout["x_goal"][1], layout["x_goal"][2]);
    lo = lo.cwiseMin(goal);
    hi = hi.cwiseMax(goal);
    for (const auto& ob : layout["obstacles"]) {
      const Eigen::Vector3d c(ob["center"][0], ob["center"][1], ob["center"][2]);
      const Eigen::Vector3d r = Eigen::Vector3d::Constant(ob["radius"].get<double>());
      lo = lo.cwiseMin(c - r);
      hi = hi.cwiseMax(c + r);
    }
    // The sweep's geometry columns against the trajectories themselves.
    const std::string g = "/layouts/" + std::to_string(i) + "/gpc_mpc_cddp/x";
    const auto x = r.readFlat(g);
    const auto shape = r.shape(g);
    ASSERT_EQ(shape[0], 20u);
    ASSERT_EQ(shape[2], 12u);
    double largestTilt = 0.0, deepestDrop = 0.0, farthestEnd = 0.0;
    int sunk = 0;  // realizations more than 0.5 m below the goal's height
    for (std::size_t j = 0; j < 20; ++j) {
      double drop = 0.0;
      for (std::size_t k = 0; k < shape[1]; ++k) {
        const double* xk = &x[(j * shape[1] + k) * 12];
        largestTilt = std::max(largestTilt, std::acos(std::cos(xk[3]) * std::cos(xk[4])));
        drop = std::max(drop, goal.z() - xk[2]);
      }
      deepestDrop = std::max(deepestDrop, drop);
      sunk += drop > 0.5;
      const Eigen::Map<const Eigen::Vector3d> end(&x[(j * shape[1] + shape[1] - 1) * 12]);
      farthestEnd = std::max(farthestEnd, (end - goal).norm());
      reached += (end - goal).norm() <= 0.3;
      EXPECT_TRUE(((end - lo).array() > -1.0).all() && ((hi - end).array() > -1.0).all())
          << "realization " << j;
    }
    EXPECT_NEAR(tilt[static_cast<Eigen::Index>(i)], largestTilt, 1e-12);
    EXPECT_NEAR(deepest[static_cast<Eigen::Index>(i)], deepestDrop, 1e-12);
    EXPECT_NEAR(farthest[static_cast<Eigen::Index>(i)], farthestEnd, 1e-12);
    EXPECT_LT(largestTilt, std::numbers::pi / 2);
    EXPECT_LE(sunk, 1);
    EXPECT_LE(deepestDrop, 1.0);
  }
  EXPECT_EQ(reached, std::lround(20 * reach.sum()));
}

TEST(ExperimentApps, SweepSavesLayoutFilesThatRerunTheirRow) {
  const fs::path dir = scratch() / "saved_layouts", out = scratch() / "sweep_saved.h5";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::remove(out);
  const std::string args = "--layouts 1 --realizations 3 --layout-seed 4 --seed 7 --out " +
                           out.string() + " --save-layouts " + dir.string();
  auto o = runApp(kSweep, args, scratch());
  ASSERT_EQ(o.status, 0) << o.stderrText;
  const fs::path layout = dir / "layout_0.json";
  ASSERT_TRUE(fs::exists(layout));
  std::ifstream in(layout);
  const json saved = json::parse(in);
  EXPECT_EQ(saved["realizations"].get<int>(), 3);
  EXPECT_EQ(saved["seed"].get<int>(), 7);
  // The file alone gives the sweep's trajectories, bit for bit.
  const fs::path rerun = scratch() / "sweep_rerun.h5";
  fs::remove(rerun);
  o = runApp(kRobot, "--config " + layout.string() + " --out " + rerun.string(), scratch());
  ASSERT_EQ(o.status, 0) << o.stderrText;
  for (const char* method : {"gpc_cddp", "gpc_mpc_cddp", "mpc_cddp"})
    EXPECT_EQ(H5Reader(rerun).readFlat(std::string("/") + method + "/realizations/x"),
              H5Reader(out).readFlat(std::string("/layouts/0/") + method + "/x"))
        << method;
  // Existing layout files are kept without --overwrite; an empty directory name is refused.
  fs::remove(out);
  o = runApp(kSweep, args, scratch());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.stderrText.find("layout_0.json' exists"), std::string::npos) << o.stderrText;
  EXPECT_FALSE(fs::exists(out));
  o = runApp(kSweep, "--layouts 1 --out " + out.string() + " --save-layouts ''", scratch());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.stderrText.find("--save-layouts"), std::string::npos) << o.stderrText;
}

TEST(ExperimentApps, SameSeedSameDatasetsForOneAndTwoThreads) {
  std::vector<std::unique_ptr<H5Reader>> files;
  for (int threads : {1, 2}) {
    const fs::path out = scratch() / ("threads" + std::to_string(threads) + ".h5");
    fs::remove(out);
    const auto o = runApp(kRobot,
                          "--realizations 6 --seed 11 --threads " + std::to_string(threads) +
                              " --out " + out.string(),
                          scratch());
    ASSERT_EQ(o.status, 0) << o.stderrText;
    files.push_back(std::make_unique<H5Reader>(out));
  }
  for (const char* m : {"gpc_cddp", "gpc_mpc_cddp", "mpc_cddp"}) {
    const std::string g = std::string("/") + m;
    for (const char* d : {"/realizations/x", "/realizations/u", "/realizations/params"})
      EXPECT_EQ(files[0]->readFlat(g + d), files[1]->readFlat(g + d)) << g + d;
    EXPECT_EQ(files[0]->readIntegers(g + "/realizations/status"),
              files[1]->readIntegers(g + "/realizations/status"));
  }
  EXPECT_EQ(files[0]->readFlat("/gpc_cddp/plan/coeffs"),
            files[1]->readFlat("/gpc_cddp/plan/coeffs"));
  EXPECT_EQ(files[0]->readFlat("/gpc_mpc_cddp/cycles/cov"),
            files[1]->readFlat("/gpc_mpc_cddp/cycles/cov"));
}

// The paper's Figure 3, pooled over three seeds at R = 4 (12 realizations per method). At
// R = 100 and seeds 1-3 gPC MPC CDDP reaches 0.3 m in all realizations (docs/experiments.md): 10
// or more of 12 fails with probability below 1e-3 at a true rate of 0.98. Per seed: the receding
// horizon ends closer and tighter than the open-loop plan, the plan converges, nothing rolls over
// (tilt < 90 deg), the receding horizons do not fall (the gPC MPC less than 0.5 m below the goal,
// the deterministic one less than 0.75 m: their deepest dips at R = 100, seeds 1-3, are 0.31 and
// 0.52 m), and the gPC MPC collides nowhere.
TEST(ExperimentApps, QuadrotorMpcReachesAndEndsTighterThanOpenLoopOverThreeSeeds) {
  int reached = 0, realizations = 0;
  Eigen::Vector2d spreadSquares = Eigen::Vector2d::Zero();  // gPC MPC, open loop
  long leastViolation = 0, cycles = 0;
  for (int seed : {2, 3, 4}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const fs::path out = scratch() / ("quad" + std::to_string(seed) + ".h5");
    fs::remove(out);
    const auto o = runApp(
        kQuadrotor, "--realizations 4 --seed " + std::to_string(seed) + " --out " + out.string(),
        scratch());
    ASSERT_EQ(o.status, 0) << o.stderrText;
    const H5Reader r(out);
    struct FinalStats {
      double meanDistance, spread, tilt, deepest;
      int withinGoal;
    };
    auto finalStats = [&](const std::string& m) {
      const auto shape = r.shape("/" + m + "/realizations/x");
      const auto x = r.readFlat("/" + m + "/realizations/x");
      const std::size_t R = shape[0], K = shape[1], n = shape[2];
      Eigen::MatrixXd last(3, static_cast<Eigen::Index>(R));
      FinalStats s{0.0, 0.0, 0.0, 0.0, 0};
      for (std::size_t i = 0; i < R; ++i) {
        for (int a = 0; a < 3; ++a)
          last(a, static_cast<Eigen::Index>(i)) = x[(i * K + K - 1) * n + a];
        for (std::size_t k = 0; k < K; ++k) {
          const double* xk = &x[(i * K + k) * n];
          s.tilt = std::max(s.tilt, std::acos(std::cos(xk[3]) * std::cos(xk[4])));
          s.deepest = std::max(s.deepest, -xk[2]);  // the goal is at z = 0
        }
      }
      const Eigen::Vector3d mean = last.rowwise().mean();
      s.spread = std::sqrt((last.colwise() - mean).squaredNorm() / static_cast<double>(R));
      s.meanDistance = last.colwise().norm().mean();
      s.withinGoal = static_cast<int>((last.colwise().norm().array() <= 0.3).count());
      return s;
    };
    const FinalStats ol = finalStats("gpc_cddp"), mpc = finalStats("gpc_mpc_cddp"),
                     det = finalStats("mpc_cddp");
    EXPECT_LT(mpc.meanDistance, ol.meanDistance);
    // The spreads pooled over the seeds: 4 realizations of one seed may all end close.
    spreadSquares += Eigen::Vector2d(mpc.spread * mpc.spread, ol.spread * ol.spread);
    for (const FinalStats* s : {&ol, &mpc, &det}) EXPECT_LT(s->tilt, std::numbers::pi / 2);
    EXPECT_LT(mpc.deepest, 0.5);
    EXPECT_LT(det.deepest, 0.75);
    EXPECT_EQ(r.readStringAttribute("/gpc_cddp/plan", "status"), "converged");
    EXPECT_EQ(r.readDoubleAttribute("/gpc_mpc_cddp/summary", "collision_prob"), 0.0);
    reached += mpc.withinGoal;
    realizations += 4;
    for (const std::int64_t o : r.readIntegers("/gpc_mpc_cddp/realizations/cycle_outcome")) {
      leastViolation += o == 4;  // least_violation (docs/hdf5.md)
      ++cycles;
    }
    if (seed != 2) continue;
    // The guide path in the file: from the start to the goal, followed by the gPC MPC only.
    const Eigen::MatrixXd guide = r.readMatrix("/scenario/guide");
    ASSERT_EQ(guide.cols(), 3);
    ASSERT_GE(guide.rows(), 3);  // it turns around the first sphere
    EXPECT_LT((guide.row(0).transpose() - Eigen::Vector3d(3, -3, 3)).norm(), 1e-12);
    EXPECT_LT(guide.row(guide.rows() - 1).norm(), 1e-12);
    EXPECT_EQ(r.readStringAttribute("/scenario/guide", "methods"), "gpc_mpc_cddp");
    EXPECT_EQ(r.readStringAttribute("/scenario/guide", "units"), "m");
    const gpcddp::ddp::Quadrotor quad(0.02);
    for (const char* m : {"gpc_cddp", "gpc_mpc_cddp", "mpc_cddp"})
      expectRealizationsReproducible(r, m, quad);
  }
  EXPECT_GE(reached, realizations - 2) << reached << " of " << realizations << " within 0.3 m";
  EXPECT_LT(spreadSquares[0], spreadSquares[1]) << "the gPC MPC ends tighter than the open loop";
  // Cycles without a plan that keeps the roll and pitch chance constraints: 0.01-0.02 % at
  // R = 100 (seeds 1-3), 3-5 % before the guide's lookahead; at most 1 % of the 1200 here.
  EXPECT_LE(leastViolation, cycles / 100) << leastViolation << " of " << cycles;
}

// The paper's deterministic baseline (nominal model, tracking the goal: the scenario's guide is
// the gPC MPC's) rides the first sphere and, with the model error, collides in 8-20 % of the
// realizations at R = 100 (seeds 1-6), where the gPC MPC collides in none. Pooled over 300
// realizations, the Clopper-Pearson interval of its collision rate lies above 1 - p = 0.05, the
// most the gPC MPC's chance constraints allow at any knot.
TEST(ExperimentApps, QuadrotorDeterministicMpcCollidesMoreOftenThanTheChanceConstraintsAllow) {
  long collided = 0, realizations = 0;
  for (int seed : {2, 3, 4}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const fs::path out = scratch() / ("quad_det" + std::to_string(seed) + ".h5");
    fs::remove(out);
    const auto o = runApp(kQuadrotor,
                          "--method mpc_cddp --realizations 100 --seed " + std::to_string(seed) +
                              " --out " + out.string(),
                          scratch());
    ASSERT_EQ(o.status, 0) << o.stderrText;
    const H5Reader r(out);
    collided += std::lround(100 * r.readDoubleAttribute("/mpc_cddp/summary", "collision_prob"));
    realizations += 100;
    fs::remove(out);
  }
  const auto rate = gpcddp::montecarlo::clopperPearson(collided, realizations);
  EXPECT_GT(rate.lower, 0.05) << collided << " of " << realizations << " collided";
}

// Two runs started together with one --out and no --overwrite: both pass the start-up check,
// the one that finishes second must not replace the first one's file. It exits 2 and keeps its
// finished result beside it (or, had it started after the first finished, is refused at start).
TEST(ExperimentApps, TwoRunsWithOneOutputNeverClobberEachOther) {
  const fs::path dir = scratch() / "two_writers";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "shared.h5";
  const std::string run = kRobot + " --realizations 10 --threads 1 --out " + out.string();
  const std::string script = "(" + run + " >/dev/null 2>" + (dir / "a.err").string() +
                             "; echo $? >" + (dir / "a.code").string() + ") & (" + run +
                             " >/dev/null 2>" + (dir / "b.err").string() + "; echo $? >" +
                             (dir / "b.code").string() + ") & wait";
  ASSERT_EQ(std::system(("bash -c '" + script + "'").c_str()), 0);
  auto read = [&](const std::string& name) {
    std::ifstream in(dir / name);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const int a = std::stoi(read("a.code")), b = std::stoi(read("b.code"));
  EXPECT_EQ(std::min(a, b), 0);
  EXPECT_EQ(std::max(a, b), 2);
  const std::string err = read(a == 2 ? "a.err" : "b.err");
  ASSERT_TRUE(fs::exists(out));
  const std::size_t at = err.find("the finished result is kept in '");
  if (at != std::string::npos) {
    const std::size_t from = at + std::string("the finished result is kept in '").size();
    const fs::path kept = err.substr(from, err.find('\'', from) - from);
    ASSERT_TRUE(fs::exists(kept)) << err;
    // Same seed, same program: the kept file holds the same result as the published one.
    EXPECT_EQ(H5Reader(kept).readFlat("/gpc_mpc_cddp/realizations/x"),
              H5Reader(out).readFlat("/gpc_mpc_cddp/realizations/x"));
  } else {
    EXPECT_NE(err.find("exists: pass --overwrite"), std::string::npos) << err;
  }
  fs::remove_all(dir);
}

// A disk that fills up mid-run (a 16 KiB file-size limit, SIGXFSZ ignored: writes fail as on a
// full disk): the run fails with exit 1 and one message, never a crash, and leaves no file.
TEST(ExperimentApps, AFullDiskFailsCleanlyWithoutAFile) {
  const fs::path dir = scratch() / "full_disk";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "full.h5";
  const std::string cmd =
      "trap '' XFSZ; ulimit -f 16; exec " + kRobot + " --realizations 10 --out " + out.string();
  const auto o = runApp("sh -c", "\"" + cmd + "\"", scratch());
  EXPECT_EQ(o.status, 1) << o.stderrText;
  EXPECT_NE(o.stderrText.find("wheeled_robot: failed: HDF5 error"), std::string::npos)
      << o.stderrText;
  EXPECT_TRUE(fs::is_empty(dir)) << fs::directory_iterator(dir)->path();
  fs::remove_all(dir);
}

TEST(ExperimentApps, InterruptedRunsLeaveNoOutputUnderTheFinalName) {
  // Its own directory: the run streams into "<out>.partial-XXXXXX" while it runs.
  const fs::path dir = scratch() / "interrupted";
  for (const std::string signal : {"INT", "TERM", "HUP", "QUIT", "KILL"}) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path out = dir / ("interrupted_" + signal + ".h5");
    const fs::path status = scratch() / ("status_" + signal + ".txt");
    // Start a run far longer than the test (10^5 realizations: minutes even on a fast machine;
    // memory stays flat, realizations stream out), wait until it has created its temporary file
    // (it is then mid-way), signal it, and record its exit status. Independent of the machine's
    // speed: a fixed sleep raced a run that had become faster than the sleep.
    const std::string script =
        "(" + kRobot + " --realizations 100000 --out " + out.string() + " >/dev/null 2>" +
        (scratch() / "int_err.txt").string() + " & pid=$!; for i in $(seq 600); do ls " +
        dir.string() + "/*.partial-* >/dev/null 2>&1 && break; sleep 0.1; done; sleep 0.5; kill -" +
        signal + " $pid; wait $pid; echo $? >" + status.string() + ")";
    ASSERT_EQ(std::system(("bash -c '" + script + "'").c_str()), 0);
    std::ifstream in(status);
    int code = -1;
    in >> code;
    EXPECT_FALSE(fs::exists(out)) << signal;
    if (signal != "KILL") {
      // A clean stop: 128 + the signal's number.
      const int number = signal == "INT" ? 2 : signal == "TERM" ? 15 : signal == "HUP" ? 1 : 3;
      EXPECT_EQ(code, 128 + number) << signal;
      std::ifstream err(scratch() / "int_err.txt");
      const std::string text((std::istreambuf_iterator<char>(err)),
                             std::istreambuf_iterator<char>());
      EXPECT_NE(text.find("interrupted"), std::string::npos) << text;
      // A clean stop removes its temporary file too.
      EXPECT_TRUE(fs::is_empty(dir)) << fs::directory_iterator(dir)->path();
    } else {
      EXPECT_EQ(code, 128 + 9);
      // A killed run cannot clean up: at most its temporary file is left, never the final name.
      for (const auto& e : fs::directory_iterator(dir))
        EXPECT_NE(e.path().filename().string().find(".h5.partial-"), std::string::npos) << e.path();
    }
  }
  fs::remove_all(dir);
}
