// The scenario reader's strict schema: unknown keys (with the nearest valid one), duplicate
// keys, object fields of the wrong type, conflicting ways to give one quantity, and the
// controls and seeds that must lie in their documented ranges. Each is refused with a
// UsageError naming the field; the data files themselves parse.
#include <gtest/gtest.h>

#include <boost/math/distributions/normal.hpp>

#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <tuple>

#include "gpcddp/apps/gpc_planner.hpp"
#include "gpcddp/apps/scenario.hpp"
#include "gpcddp/uq/sparse_quadrature.hpp"

namespace {

using gpcddp::apps::parseScenario;
using gpcddp::apps::UsageError;
using nlohmann::json;

std::string dataFile(const std::string& name) {
  std::ifstream in(std::string(GPCDDP_DATA_DIR) + "/" + name);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The message of the UsageError that parsing `text` raises ("" if it parses).
std::string refusal(const std::string& text) {
  try {
    parseScenario(text, "", "test");
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

std::string edited(const std::string& file, const std::function<void(json&)>& edit) {
  json j = json::parse(dataFile(file));
  edit(j);
  return j.dump();
}

TEST(ScenarioSchema, DataFilesParse) {
  EXPECT_EQ(refusal(dataFile("wheeled_robot.json")), "");
  EXPECT_EQ(refusal(dataFile("quadrotor.json")), "");
  EXPECT_EQ(refusal(dataFile("wheeled_robot_uncertain_pose.json")), "");
}

TEST(ScenarioSchema, UnknownKeysAreNamedWithTheNearestValidOne) {
  const struct {
    std::function<void(json&)> edit;
    std::string expected;
  } cases[] = {
      {[](json& j) { j["quadrature_point"] = 3; },
       "'quadrature_point' is not a known field: did you mean 'quadrature_points'?"},
      {[](json& j) { j["solver"]["penalty_int"] = 3; },
       "'solver.penalty_int' is not a known field: did you mean 'penalty_init'?"},
      {[](json& j) { j["obstacles"][1]["radus"] = 0.2; },
       "'obstacles[1].radus' is not a known field: did you mean 'radius'?"},
      {[](json& j) { j["cost"]["state_weigth"] = 1; },
       "'cost.state_weigth' is not a known field: did you mean 'state_weight'?"},
      {[](json& j) { j["scaling"]["sample"] = 1000; },
       "'scaling.sample' is not a known field: did you mean 'samples'?"},
      {[](json& j) { j["parameters"][0]["varience"] = 0.1; },
       "'parameters[0].varience' is not a known field: did you mean 'variance'?"},
      // Nothing near: the allowed list instead.
      {[](json& j) { j["zzzzzzzzzz"] = 1; },
       "'zzzzzzzzzz' is not a known field: allowed model, dt"},
  };
  for (const auto& c : cases) {
    const std::string message = refusal(edited("wheeled_robot.json", c.edit));
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
  const std::string quad =
      refusal(edited("quadrotor.json", [](json& j) { j["guide"]["clearence"] = 0.3; }));
  EXPECT_NE(quad.find("'guide.clearence' is not a known field: did you mean 'clearance'?"),
            std::string::npos)
      << quad;
  // guide.methods: receding-horizon method names, each at most once.
  const struct {
    json methods;
    std::string expected;
  } guided[] = {
      {json::array(),
       "'guide.methods' must be a non-empty array of distinct method names: "
       "allowed gpc_mpc_cddp, mpc_cddp"},
      {json::array({"gpc_mpc_cddp", "gpc_cddp"}),
       "'guide.methods[1]' is 'gpc_cddp': allowed gpc_mpc_cddp, mpc_cddp"},
      {json::array({"mpc_cddp", "mpc_cddp"}), "'guide.methods[1]' names 'mpc_cddp' a second time"},
      {json::array({1}), "'guide.methods[0]' must be a string: allowed gpc_mpc_cddp, mpc_cddp"},
      {"mpc_cddp", "'guide.methods' must be a non-empty array"},
  };
  for (const auto& c : guided) {
    const std::string message =
        refusal(edited("quadrotor.json", [&](json& j) { j["guide"]["methods"] = c.methods; }));
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
  const struct {
    json methods;
    bool gpc, deterministic;
  } followers[] = {{json::array({"gpc_mpc_cddp"}), true, false},
                   {json::array({"mpc_cddp"}), false, true},
                   {json::array({"mpc_cddp", "gpc_mpc_cddp"}), true, true}};
  for (const auto& f : followers) {
    const auto sc = parseScenario(
        edited("quadrotor.json", [&](json& j) { j["guide"]["methods"] = f.methods; }), "", "test");
    EXPECT_EQ(sc.spec.guidePath != nullptr, f.gpc) << f.methods;
    EXPECT_EQ(sc.spec.deterministicGuidePath != nullptr, f.deterministic) << f.methods;
  }
  const std::string bound =
      refusal(edited("quadrotor.json", [](json& j) { j["state_bounds"][0]["uper"] = 1.0; }));
  EXPECT_NE(bound.find("'state_bounds[0].uper'"), std::string::npos) << bound;
  // The solvers narrow the bounds by their tolerance: a bound as narrow as twice it is refused.
  const std::string narrow = refusal(edited("quadrotor.json", [](json& j) {
    j["state_bounds"][1]["lower"] = -0.01;
    j["state_bounds"][1]["upper"] = 0.01;
  }));
  EXPECT_NE(narrow.find("'state_bounds[1]' must be wider than twice the solvers' constraint "
                        "tolerance or margin 0.01 (upper - lower > 0.02)"),
            std::string::npos)
      << narrow;
  const std::string inverted = refusal(edited("quadrotor.json", [](json& j) {
    j["state_bounds"][0]["lower"] = 1.0;
    j["state_bounds"][0]["upper"] = -1.0;
  }));
  EXPECT_NE(inverted.find("'state_bounds[0].upper' = -1 must be greater than "
                          "state_bounds[0].lower = 1"),
            std::string::npos)
      << inverted;
  const std::string twice = refusal(edited("quadrotor.json", [](json& j) {
    j["state_bounds"].push_back({{"state", "phi"}, {"lower", -0.5}, {"upper", 0.5}});
  }));
  EXPECT_NE(twice.find("'state_bounds[2].state' 'phi' is bounded twice (also state_bounds[0])"),
            std::string::npos)
      << twice;
  // The obstacles grow by the tolerance: a start outside a sphere but inside the grown one.
  const std::string grown = refusal(edited("quadrotor.json", [](json& j) {
    j["solver"]["mpc_constraint_tolerance"] = 1.0;
    j["obstacles"][0]["radius"] = 1.0;
  }));
  EXPECT_NE(grown.find("'obstacles[0]' grown by the solvers' constraint tolerance or margin 1 "
                       "(radius 2) contains the start x0"),
            std::string::npos)
      << grown;
  // ... and by the receding horizon's margin, read from the scenario (default 1e-2).
  const std::string margin = refusal(edited("quadrotor.json", [](json& j) {
    j["solver"]["mpc_constraint_margin"] = 0.9;
    j["obstacles"][0]["radius"] = 1.0;
  }));
  EXPECT_NE(margin.find("'obstacles[0]' grown by the solvers' constraint tolerance or margin 0.9 "
                        "(radius 1.9) contains the start x0"),
            std::string::npos)
      << margin;
  EXPECT_NE(
      refusal(edited("quadrotor.json", [](json& j) { j["solver"]["mpc_constraint_margin"] = 2.0; }))
          .find("'solver.mpc_constraint_margin' = 2 is out of range: allowed [0, 1]"),
      std::string::npos);
  EXPECT_DOUBLE_EQ(parseScenario(dataFile("wheeled_robot.json"), "", "test").spec.mpcMargin(),
                   1e-2);
}

TEST(ScenarioSchema, DuplicateKeysAreRefusedAtAnyDepth) {
  const std::string robot = dataFile("wheeled_robot.json");
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = robot;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  EXPECT_NE(refusal(replaced("\"seed\": 1", "\"seed\": 1, \"seed\": 2"))
                .find("field 'seed' is given twice"),
            std::string::npos);
  EXPECT_NE(refusal(replaced("\"penalty_init\": 100", "\"penalty_init\": 100, \"penalty_init\": 5"))
                .find("field 'solver.penalty_init' is given twice"),
            std::string::npos);
  EXPECT_NE(refusal(replaced("\"radius\": ", "\"radius\": 0.1, \"radius\": "))
                .find("field 'obstacles[0].radius' is given twice"),
            std::string::npos);
  // The same key in two different objects is no duplicate.
  EXPECT_EQ(refusal(robot), "");
}

TEST(ScenarioSchema, WrongTypesAndConflictingFieldsAreRefused) {
  const struct {
    std::function<void(json&)> edit;
    std::string expected;
  } cases[] = {
      {[](json& j) { j["solver"] = 5; }, "'solver' must be an object"},
      {[](json& j) { j["scaling"] = "gaussian"; }, "'scaling' must be an object"},
      {[](json& j) { j["cost"] = json::array(); }, "'cost' must be an object"},
      {[](json& j) { j["parameters"][0] = 1.0; }, "'parameters[0]' must be an object"},
      {[](json& j) { j["parameters"][0]["std"] = 0.1; },
       "'parameters[0]' gives both 'variance' and 'std'"},
      {[](json& j) {
         j["parameters"][1] = {{"name", "r_R"},
                               {"distribution", "uniform"},
                               {"low", 0.9},
                               {"high", 1.1},
                               {"delta", 0.1}};
       },
       "'parameters[1]' mixes 'mean'/'delta' with 'low'/'high'"},
      {[](json& j) {
         j["initial_control"] = {200.0, 0.0};
       },
       "'initial_control[0]' = 200 is outside the control bounds [-100, 100]"},
      {[](json& j) { j["seed"] = 9223372036854775808ull; },
       "'seed' = 9223372036854775808 is out of range: allowed [0, 9223372036854775807]"},
      {[](json& j) { j["seed"] = -1; }, "'seed' = -1 is out of range"},
      {[](json& j) { j["quadrature_points"] = 2; },
       "'quadrature_points' = 2 must be at least order + 1 = 3"},
      {[](json& j) { j["cost"]["control_reference"] = {1.0}; },
       "field 'cost.control_reference' has 1 entries, expected 2"},
      {[](json& j) { j["scaling"]["sampling"] = "halton"; },
       "'scaling.sampling' is 'halton': allowed sobol, random"},
      {[](json& j) { j["scaling"]["randomizations"] = 1; },
       "'scaling.randomizations' = 1 is out of range: allowed [2, 1024]"},
      {[](json& j) { j["scaling"]["reuse_tolerance"] = 0.5; },
       "'scaling.reuse_tolerance' = 0.5 is out of range: allowed [0, 0.1]"},
      {[](json& j) { j["scaling"]["variance_floor"] = -0.1; },
       "'scaling.variance_floor' = -0.1 is out of range: allowed [0, 1]"},
      {[](json& j) { j["scaling"]["relaxation"] = 0; },
       "'scaling.relaxation' = 0 is out of range: allowed (0, 1]"},
      {[](json& j) { j["scaling"]["relaxation"] = "x"; },
       "'scaling.relaxation' must be a number in (0, 1]"},
      {[](json& j) { j["scaling"]["samples"] = 1000.5; },
       "'scaling.samples' must be an integer in [100, 1000000]"},
      {[](json& j) { j["solver"]["open_loop_refresh_s"] = "sometimes"; },
       "'solver.open_loop_refresh_s' is 'sometimes': allowed every_step, every_subproblem"},
  };
  for (const auto& c : cases) {
    const std::string message = refusal(edited("wheeled_robot.json", c.edit));
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.expected << " | " << message;
  }
  // The largest seed is accepted, and kept exactly.
  const auto sc = parseScenario(
      edited("wheeled_robot.json", [](json& j) { j["seed"] = 9223372036854775807ll; }), "", "test");
  EXPECT_EQ(sc.seed, 9223372036854775807ull);
  // The control reference is read into the spec (R then weighs u - u_r).
  const auto ref = parseScenario(edited("wheeled_robot.json",
                                        [](json& j) {
                                          j["cost"]["control_reference"] = {0.5, -2.0};
                                        }),
                                 "", "test");
  // Scrambled Sobol' nets are whole: samples / randomizations rounds up to a power of two.
  const auto rounded = parseScenario(edited("wheeled_robot.json",
                                            [](json& j) {
                                              j["scaling"]["samples"] = 20000;
                                              j["scaling"]["randomizations"] = 16;
                                            }),
                                     "", "test");
  EXPECT_EQ(rounded.spec.scalingOptions.samples, 16 * 2048);
  ASSERT_EQ(ref.spec.controlReference.size(), 2);
  EXPECT_EQ(ref.spec.controlReference[0], 0.5);
  EXPECT_EQ(ref.spec.controlReference[1], -2.0);
}

}  // namespace

namespace {
// The resolved scenario is a fixed point: written out, read back and written again it is the
// same text, and it reads into the same experiment as the original file (every field compared
// that the programs use).
TEST(ScenarioSchema, ResolvedScenarioRereadsToTheSameExperiment) {
  for (const char* file : {"wheeled_robot.json", "quadrotor.json"}) {
    const auto original = parseScenario(dataFile(file), "", "test");
    const std::string text = gpcddp::apps::resolvedScenarioJson(original);
    const auto reread = parseScenario(text, "", "resolved");
    EXPECT_EQ(gpcddp::apps::resolvedScenarioJson(reread), text) << file;
    const auto& a = original.spec;
    const auto& b = reread.spec;
    EXPECT_EQ(a.x0, b.x0);
    EXPECT_EQ(a.goal, b.goal);
    EXPECT_EQ(a.horizon, b.horizon);
    EXPECT_EQ(a.quadraturePoints, b.quadraturePoints);
    EXPECT_EQ(a.stateWeight, b.stateWeight);
    EXPECT_EQ(a.controlLower, b.controlLower);
    EXPECT_EQ(a.mpcSolver.maxIterations, b.mpcSolver.maxIterations);
    EXPECT_EQ(a.mpcSolver.stationarityTolerance, b.mpcSolver.stationarityTolerance);
    EXPECT_EQ(a.openLoopSolver.constraintTolerance, b.openLoopSolver.constraintTolerance);
    EXPECT_EQ(a.stateBounds.size(), b.stateBounds.size());
    EXPECT_EQ(a.obstacles.size(), b.obstacles.size());
    for (std::size_t i = 0; i < a.parameters.size(); ++i) {
      EXPECT_EQ(a.parameters[i].mean(), b.parameters[i].mean());
      EXPECT_EQ(a.parameters[i].variance(), b.parameters[i].variance());
    }
    EXPECT_EQ(a.guidePath != nullptr, b.guidePath != nullptr);
    EXPECT_EQ(a.deterministicGuidePath != nullptr, b.deterministicGuidePath != nullptr);
    EXPECT_EQ(original.seed, reread.seed);
    EXPECT_EQ(original.realizations, reread.realizations);
  }
}
}  // namespace

namespace {
// quadrature: the Smolyak grid is read, its level checked against the order, the tensor rule's
// key refused beside it, and the resolved scenario keeps it; the system built from it uses it.
TEST(ScenarioSchema, SparseGridQuadratureIsReadCheckedAndResolved) {
  const std::string text = edited("wheeled_robot.json", [](json& j) {
    j.erase("quadrature_points");
    j["quadrature"] = {{"rule", "smolyak"}, {"level", 4}};
  });
  const auto sc = parseScenario(text, "", "test");
  EXPECT_EQ(sc.spec.quadratureRule, gpcddp::ddp::QuadratureKind::Smolyak);
  EXPECT_EQ(sc.spec.sparseLevel, 4);
  // Nested rules by default (Genz-Keister for the robot's normal parameters).
  EXPECT_EQ(sc.spec.sparseSequence, gpcddp::uq::SparseSequence::Nested);
  const std::string resolved = gpcddp::apps::resolvedScenarioJson(sc);
  EXPECT_EQ(gpcddp::apps::resolvedScenarioJson(parseScenario(resolved, "", "resolved")), resolved);
  EXPECT_NE(resolved.find("\"smolyak\""), std::string::npos);
  const auto system = gpcddp::apps::makeGpcSystem(sc.spec, gpcddp::apps::GermSet::OpenLoop);
  EXPECT_EQ(system->quadrature().size(),
            gpcddp::uq::SparseQuadrature(system->basis().families(), 4).size());
  // Level 4 needs degree 7: the 9-point Genz-Keister rule.
  EXPECT_EQ(system->pointsPerDimension(), (std::vector<int>{9, 9, 9}));
  const struct {
    std::function<void(json&)> edit;
    std::string expected;
  } cases[] = {
      {[](json& j) {
         j["quadrature"] = {{"rule", "smolyak"}};
       },
       "'quadrature_points' applies to the tensor rule"},
      {[](json& j) {
         j.erase("quadrature_points");
         j["quadrature"] = {{"rule", "smolyak"}, {"level", 2}};
       },
       "'quadrature.level' = 2 is out of range: allowed [3, 12]"},
      {[](json& j) {
         j.erase("quadrature_points");
         j["quadrature"] = {{"rule", "smolyak"}, {"level", 13}};
       },
       "'quadrature.level'"},
      {[](json& j) {
         j["quadrature"] = {{"rule", "tensor"}, {"level", 3}};
       },
       "level and sequence apply to rule smolyak only"},
      {[](json& j) {
         j["quadrature"] = {{"rule", "sparse"}};
       },
       "allowed tensor, smolyak"},
      {[](json& j) {
         j.erase("quadrature_points");
         j["quadrature"] = {{"rule", "smolyak"}, {"nested", true}};
       },
       "'quadrature.nested' is replaced by quadrature.sequence"},
      {[](json& j) {
         j.erase("quadrature_points");
         j["quadrature"] = {{"rule", "smolyak"}, {"sequence", "patterson"}};
       },
       "allowed nested, gauss, clenshaw_curtis"},
  };
  for (const auto& c : cases) {
    const std::string message = refusal(edited("wheeled_robot.json", c.edit));
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.expected << " | " << message;
  }
}
}  // namespace

namespace {
// Distributions beyond normal and uniform: read, their families chosen (Askey where it applies,
// Stieltjes otherwise), resolved to the same experiment, and their mistakes named.
TEST(ScenarioSchema, EveryDistributionIsReadResolvedAndChecked) {
  const std::string text = edited("wheeled_robot.json", [](json& j) {
    j["parameters"][0] = {
        {"name", "d"}, {"distribution", "lognormal"}, {"mu", -1.609}, {"sigma", 0.05}};
    j["parameters"][1] = {{"name", "r_R"},
                          {"distribution", "triangular"},
                          {"low", 0.18},
                          {"mode", 0.2},
                          {"high", 0.23}};
    j["parameters"][2] = {{"name", "r_L"}, {"distribution", "beta"},
                          {"a", 2.0},      {"b", 3.0},
                          {"low", 0.18},   {"high", 0.22}};
  });
  const auto sc = parseScenario(text, "", "test");
  using gpcddp::uq::FamilyKind;
  EXPECT_EQ(sc.spec.parameters[0].family().kind(), FamilyKind::Discretized);
  EXPECT_EQ(sc.spec.parameters[1].family().kind(), FamilyKind::Discretized);
  EXPECT_EQ(sc.spec.parameters[2].family().kind(), FamilyKind::Jacobi);
  EXPECT_NEAR(sc.spec.parameters[0].mean(), std::exp(-1.609 + 0.5 * 0.05 * 0.05), 1e-14);
  EXPECT_NEAR(sc.spec.parameters[1].mean(), (0.18 + 0.2 + 0.23) / 3, 1e-15);
  const std::string resolved = gpcddp::apps::resolvedScenarioJson(sc);
  const auto reread = parseScenario(resolved, "", "resolved");
  EXPECT_EQ(gpcddp::apps::resolvedScenarioJson(reread), resolved);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(reread.spec.parameters[i].mean(), sc.spec.parameters[i].mean()) << i;
    EXPECT_EQ(reread.spec.parameters[i].variance(), sc.spec.parameters[i].variance()) << i;
  }
  const struct {
    std::function<void(json&)> edit;
    std::string expected;
  } cases[] = {
      {[](json& j) {
         j["parameters"][0] = {
             {"name", "d"}, {"distribution", "lognormal"}, {"mu", -1.6}, {"sigma", 3}};
       },
       "'parameters[0].sigma' = 3 is out of range: allowed (0, 2]"},
      {[](json& j) {
         j["parameters"][0] = {{"name", "d"}, {"distribution", "truncated_normal"},
                               {"mean", 0.2}, {"std", 0.1},
                               {"low", -1.0}, {"high", 1.0}};
       },
       "the model needs 1e-09 < d"},
      {[](json& j) {
         j["parameters"][0] = {{"name", "d"},
                               {"distribution", "triangular"},
                               {"low", 0.3},
                               {"mode", 0.2},
                               {"high", 0.4}};
       },
       "triangular mode = 0.2 is out of range: must be in [low, high]"},
      {[](json& j) {
         j["parameters"][0] = {
             {"name", "d"}, {"distribution", "empirical"}, {"samples", {0.2, 0.2}}};
       },
       "needs at least 2 distinct finite samples"},
      {[](json& j) {
         j["parameters"][0] = {
             {"name", "d"}, {"distribution", "empirical"}, {"samples", {0.19, 0.21, 0.19}}};
       },
       "(empirical) supports Gauss rules of at most 2 points (its distinct values): "
       "quadrature_points 3 needs 3"},
      {[](json& j) {
         j["parameters"][0] = {
             {"name", "d"}, {"distribution", "gamma"}, {"shape", 1e12}, {"scale", 2e-13}};
       },
       "'parameters[0].shape' = 1e+12 is out of range"},
      {[](json& j) {
         j["parameters"][0] = {{"name", "d"}, {"distribution", "cauchy"}};
       },
       "allowed normal, uniform, lognormal, truncated_normal, triangular, weibull, beta, gamma, "
       "empirical"},
      {[](json& j) {
         j["parameters"][0] = {{"name", "d"}, {"distribution", "weibull"}, {"shape", 2}};
       },
       "'parameters[0].scale' is missing"},
  };
  for (const auto& c : cases) {
    const std::string message = refusal(edited("wheeled_robot.json", c.edit));
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.expected << " | " << message;
  }
}
}  // namespace

namespace {
// method_variant "paper": every addition of docs/algorithms.md's table off, whatever the file's
// own keys say; the resolved scenario records it and rereads to the same experiment. Each
// addition's own key switches it alone.
TEST(ScenarioSchema, PaperVariantSwitchesEveryAdditionOff) {
  using gpcddp::ddp::ObstacleForm;
  for (const char* file : {"wheeled_robot.json", "quadrotor.json"}) {
    SCOPED_TRACE(file);
    const auto shipped = parseScenario(dataFile(file), "", "test").spec;
    EXPECT_EQ(shipped.methodVariant, "gpcddp");
    EXPECT_TRUE(shipped.backOff && shipped.mpcAnytime && shipped.mpcSelectPlans &&
                shipped.mpcRestart);
    EXPECT_NE(shipped.guidePath, nullptr);
    EXPECT_EQ(shipped.obstacleForm, ObstacleForm::Distance);
    EXPECT_EQ(shipped.lambdaBoundOrder, 8);
    const std::string text = edited(file, [](json& j) { j["method_variant"] = "paper"; });
    const auto paper = parseScenario(text, "", "test");
    const auto& s = paper.spec;
    EXPECT_EQ(s.methodVariant, "paper");
    EXPECT_EQ(s.guidePath, nullptr);
    EXPECT_EQ(s.deterministicGuidePath, nullptr);
    EXPECT_TRUE(s.stateBounds.empty());
    EXPECT_FALSE(s.backOff || s.mpcAnytime || s.mpcSelectPlans || s.mpcRestart);
    EXPECT_EQ(s.mpcConstraintMargin, 0.0);
    EXPECT_EQ(s.scaling, gpcddp::apps::ScalingSource::MonteCarlo);
    EXPECT_EQ(s.scalingOptions.sampling, gpcddp::montecarlo::GermSampling::Random);
    EXPECT_EQ(s.scalingOptions.reuseTolerance, 0.0);
    EXPECT_EQ(s.scalingOptions.varianceFloor, 0.0);
    EXPECT_EQ(s.scalingRelaxation, 1.0);
    EXPECT_EQ(s.obstacleForm, ObstacleForm::Squared);
    EXPECT_EQ(s.lambdaBoundOrder, 0);
    EXPECT_FALSE(s.recedingHorizonOptions().selectPlans);
    EXPECT_FALSE(s.recedingHorizonOptions().restartInfeasible);
    // What is not an addition stays the file's.
    EXPECT_EQ(s.horizon, shipped.horizon);
    EXPECT_EQ(s.mpcSolver.constraintTolerance, shipped.mpcSolver.constraintTolerance);
    const std::string resolved = gpcddp::apps::resolvedScenarioJson(paper);
    EXPECT_EQ(json::parse(resolved)["method_variant"], "paper");
    EXPECT_EQ(gpcddp::apps::resolvedScenarioJson(parseScenario(resolved, "", "resolved")),
              resolved);
    // The toolkit's method resolved also rereads to itself, with the new keys written.
    const json own = json::parse(gpcddp::apps::resolvedScenarioJson(
        parseScenario(edited(file,
                             [](json& j) {
                               j["chance_constraint"] = {{"form", "squared"}};
                             }),
                      "", "t")));
    EXPECT_EQ(own["chance_constraint"]["form"], "squared");
    EXPECT_EQ(own["chance_constraint"]["bound_order"], 8);
    EXPECT_EQ(own["solver"]["mpc_plan_selection"], true);
    EXPECT_EQ(own["solver"]["mpc_restart"], true);
  }
  const auto one = [](const std::function<void(json&)>& edit) {
    return parseScenario(edited("wheeled_robot.json", edit), "", "test").spec;
  };
  const auto plain = one([](json& j) { j["solver"]["back_off"] = false; });
  EXPECT_FALSE(plain.backOff);
  // Without the back-off a cycle accepts plans within the solver's tolerance only.
  EXPECT_EQ(plain.mpcMargin(), plain.mpcSolver.constraintTolerance);
  EXPECT_EQ(one([](json&) {}).mpcMargin(), 1e-2);
  // The paper variant's resolved guide is the file's, switched off.
  const json quadrotorPaper = json::parse(gpcddp::apps::resolvedScenarioJson(parseScenario(
      edited("quadrotor.json", [](json& j) { j["method_variant"] = "paper"; }), "", "t")));
  EXPECT_EQ(quadrotorPaper["guide"]["enabled"], false);
  EXPECT_EQ(quadrotorPaper["guide"]["lookahead"], 2.5);
  EXPECT_EQ(quadrotorPaper["scaling"]["sampling"], "random");
  EXPECT_FALSE(one([](json& j) { j["solver"]["mpc_anytime"] = false; }).mpcAnytime);
  EXPECT_FALSE(one([](json& j) { j["solver"]["mpc_plan_selection"] = false; }).mpcSelectPlans);
  const auto noRestart = one([](json& j) { j["solver"]["mpc_restart"] = false; });
  EXPECT_FALSE(noRestart.mpcRestart || noRestart.recedingHorizonOptions().restartInfeasible);
  EXPECT_FALSE(one([](json&) {}).baselineSelectPlans);  // the paper's baseline by default
  EXPECT_TRUE(
      one([](json& j) { j["solver"]["baseline_plan_selection"] = true; }).baselineSelectPlans);
  EXPECT_EQ(one([](json& j) { j["chance_constraint"]["bound_order"] = 0; }).lambdaBoundOrder, 0);
  EXPECT_EQ(one([](json& j) { j["chance_constraint"]["bound_order"] = 16; }).lambdaBoundOrder, 16);
}

TEST(ScenarioSchema, MethodVariantAndChanceConstraintKeysAreChecked) {
  const auto refused = [](const std::function<void(json&)>& edit) {
    return refusal(edited("wheeled_robot.json", edit));
  };
  EXPECT_NE(refused([](json& j) {
              j["method_variant"] = "papr";
            }).find("field 'method_variant' is 'papr': allowed gpcddp, paper"),
            std::string::npos);
  EXPECT_NE(refused([](json& j) { j["method_variant"] = 1; }).find("method_variant"),
            std::string::npos);
  EXPECT_NE(refused([](json& j) {
              j["chance_constraint"]["bound_order"] = 1;
            }).find("chance_constraint.bound_order"),
            std::string::npos);
  EXPECT_NE(refused([](json& j) {
              j["chance_constraint"]["bound_order"] = 33;
            }).find("chance_constraint.bound_order"),
            std::string::npos);
  EXPECT_NE(refused([](json& j) {
              j["chance_constraint"]["form"] = "square";
            }).find("chance_constraint.form"),
            std::string::npos);
  EXPECT_NE(refused([](json& j) {
              j["chance_constraint"]["frm"] = "squared";
            }).find("did you mean 'form'?"),
            std::string::npos);
  EXPECT_NE(refused([](json& j) { j["solver"]["mpc_anytime"] = 1; }).find("solver.mpc_anytime"),
            std::string::npos);
  EXPECT_NE(refused([](json& j) { j["solver"]["mpc_restart"] = "yes"; }).find("solver.mpc_restart"),
            std::string::npos);
  // The paper variant's checks see the settings in force: no margin, so a margin the variant
  // drops cannot make the start "inside a grown obstacle"; its guide is read and checked.
  EXPECT_EQ(refused([](json& j) {
              j["method_variant"] = "paper";
              j["solver"]["mpc_constraint_margin"] = 0.5;
            }),
            "");
  EXPECT_NE(refused([](json& j) {
              j["method_variant"] = "paper";
              j["guide"] = {{"clearance", -5}};
            }).find("guide.clearance"),
            std::string::npos);
  // The guide's keys are still checked where the paper variant ignores the guide.
  EXPECT_NE(refused([](json& j) {
              j["method_variant"] = "paper";
              j["guide"] = {{"clearnce", 0.1}};
            }).find("guide.clearnce"),
            std::string::npos);
}
}  // namespace

namespace {
// Degenerate inputs (issue #34, item 5): a distribution without spread, a truncated normal whose
// interval holds none of its parent's mass, a bounded distribution whose support leaves the
// model's domain and a start outside the (narrowed) state bounds are refused naming the field
// and the allowed range.
TEST(ScenarioSchema, DegenerateInputsAreRefusedNamingTheFieldAndRange) {
  const auto parameter = [](json p) {
    return [p](json& j) {
      json q = p;
      q["name"] = "d";
      j["parameters"][0] = q;
    };
  };
  const struct {
    std::function<void(json&)> edit;
    std::string expected;
  } cases[] = {
      {parameter({{"distribution", "normal"}, {"mean", 0.2}, {"variance", 0.0}}),
       "'parameters[0].variance' = 0 is out of range: allowed (0, 1e+300] (no spread"},
      {parameter({{"distribution", "normal"}, {"mean", 0.2}, {"std", 0.0}}),
       "'parameters[0].std' = 0 is out of range: allowed (0, 1e+300] (no spread"},
      {parameter({{"distribution", "uniform"}, {"low", 0.2}, {"high", 0.2}}),
       "'parameters[0].high' = 0.2 must be greater than parameters[0].low = 0.2 (no spread"},
      {parameter({{"distribution", "uniform"}, {"mean", 0.2}, {"delta", 0.0}}),
       "'parameters[0].delta' = 0 is out of range: allowed (0, 1e+300] (no spread"},
      // Within double, mean +- delta rounds to one value: no spread either.
      {parameter({{"distribution", "uniform"}, {"mean", 0.2}, {"delta", 1e-20}}),
       "'parameters[0].delta' = 1e-20 is out of range"},
      // The parent N(0.2, 0.01^2) has 1.3e-198 of its mass beyond 30 std (erfc(30 / sqrt 2) / 2).
      {parameter({{"distribution", "truncated_normal"},
                  {"mean", 0.2},
                  {"std", 0.01},
                  {"low", 0.5},
                  {"high", 0.6}}),
       "'parameters[0]' (truncated_normal): [low, high] = [0.5, 0.6] holds "},
      {parameter({{"distribution", "truncated_normal"},
                  {"mean", 0.2},
                  {"std", 0.01},
                  {"low", 0.2},
                  {"high", 0.2 + 1e-9}}),
       "at least 1e-06 is needed"},
      // A beta on [-0.1, 0.3] with its bulk above 0.1 (a = 200): the support leaves d > 1e-9.
      {parameter(
           {{"distribution", "beta"}, {"a", 200.0}, {"b", 1.0}, {"low", -0.1}, {"high", 0.3}}),
       "'parameters[0]' (d) reaches d = -0.1 (its support [low, high], with quadrature_points "
       "3): the model needs 1e-09 < d"},
      {parameter({{"distribution", "triangular"}, {"low", -0.1}, {"mode", 0.25}, {"high", 0.3}}),
       "(d) reaches d = -0.1 (its support [low, high]"},
  };
  for (const auto& c : cases) {
    const std::string message = refusal(edited("wheeled_robot.json", c.edit));
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.expected << " | " << message;
  }
  // The mass the message reports, against boost's normal distribution.
  const std::string far =
      refusal(edited("wheeled_robot.json", parameter({{"distribution", "truncated_normal"},
                                                      {"mean", 0.2},
                                                      {"std", 0.01},
                                                      {"low", 0.5},
                                                      {"high", 0.6}})));
  const auto holds = far.find("holds ");
  ASSERT_NE(holds, std::string::npos) << far;
  const boost::math::normal_distribution<double> parent(0.2, 0.01);
  const double mass = boost::math::cdf(boost::math::complement(parent, 0.5)) -
                      boost::math::cdf(boost::math::complement(parent, 0.6));
  EXPECT_NEAR(std::stod(far.substr(holds + 6)), mass, 1e-9 * mass) << far;
  EXPECT_LT(mass, 1e-190);
  // The same beta inside the domain is accepted.
  EXPECT_EQ(
      refusal(edited(
          "wheeled_robot.json",
          parameter(
              {{"distribution", "beta"}, {"a", 200.0}, {"b", 1.0}, {"low", 0.1}, {"high", 0.3}}))),
      "");
  // A quadrotor started tilted beyond its tilt bounds (roll 1.2 > 1.0472 rad), or inside them
  // but beyond the bounds narrowed by the margin 0.01, as a start inside a grown obstacle is.
  const std::string tilted = refusal(edited("quadrotor.json", [](json& j) { j["x0"][3] = 1.2; }));
  EXPECT_NE(tilted.find("'state_bounds[0]' excludes the start x0 (phi = 1.2, outside [-1.0472, "
                        "1.0472])"),
            std::string::npos)
      << tilted;
  const std::string edge = refusal(edited("quadrotor.json", [](json& j) { j["x0"][4] = -1.04; }));
  EXPECT_NE(edge.find("'state_bounds[1]' narrowed by the solvers' constraint tolerance or margin "
                      "0.01 to [-1.0372"),
            std::string::npos)
      << edge;
  EXPECT_NE(edge.find("excludes the start x0 (theta = -1.04)"), std::string::npos) << edge;
  EXPECT_EQ(refusal(edited("quadrotor.json", [](json& j) { j["x0"][4] = -1.03; })), "");
}

// Messages that name the field and give the value as written (issue #34, item 10).
TEST(ScenarioSchema, MessagesNameTheFieldAndTheExactValue) {
  const std::string robot = dataFile("wheeled_robot.json");
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = robot;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  // Numbers beyond double: JSON has no infinity, the parser names only the text.
  EXPECT_NE(refusal(replaced("\"dt\": 0.02", "\"dt\": 1e400"))
                .find("field 'dt' = 1e400 is beyond the range of double"),
            std::string::npos);
  EXPECT_NE(refusal(replaced("\"x_goal\": [3.0, 3.0, 0.0]", "\"x_goal\": [3.0, -1e999, 0.0]"))
                .find("field 'x_goal[1]' = -1e999 is beyond the range of double"),
            std::string::npos);
  EXPECT_NE(refusal(replaced("\"radius\": 0.25", "\"radius\": 2e308"))
                .find("field 'obstacles[2].radius' = 2e308 is beyond"),
            std::string::npos);
  // A key given twice, by its path with the array index.
  EXPECT_NE(refusal(replaced("\"radius\": 0.25", "\"radius\": 0.25, \"radius\": 0.3"))
                .find("field 'obstacles[2].radius' is given twice"),
            std::string::npos);
  // A NUL byte ended the input silently: what followed it was ignored.
  std::string nul = robot;
  nul.insert(robot.find("\"seed\""), std::string("\0", 1));
  const std::string nulMessage = refusal(nul);
  EXPECT_NE(nulMessage.find("not valid JSON (a NUL byte at line"), std::string::npos) << nulMessage;
  std::string trailing = robot + std::string("\0garbage", 8);
  EXPECT_NE(refusal(trailing).find("a NUL byte at line"), std::string::npos);
  const auto parameter = [](json p) {
    return [p](json& j) {
      json q = p;
      q["name"] = "d";
      j["parameters"][0] = q;
    };
  };
  const struct {
    std::function<void(json&)> edit;
    std::string expected;
  } cases[] = {
      // The value as given, not rounded to 6 digits ("sigma = 2").
      {parameter({{"distribution", "lognormal"}, {"mu", -1.6}, {"sigma", 2.0000001}}),
       "'parameters[0].sigma' = 2.0000001 is out of range: allowed (0, 2]"},
      {parameter(
           {{"distribution", "triangular"}, {"low", 0.1}, {"mode", 0.30000001}, {"high", 0.3}}),
       "triangular mode = 0.30000001 is out of range"},
      // Beta shapes by their names, not as the Jacobi family's alpha and beta.
      {parameter(
           {{"distribution", "beta"}, {"a", 1e-300}, {"b", 2.0}, {"low", 0.1}, {"high", 0.3}}),
       "'parameters[0].a' = 1e-300 is out of range: allowed [0.01, 10000]"},
      {parameter({{"distribution", "beta"}, {"a", 2.0}, {"b", 2e4}, {"low", 0.1}, {"high", 0.3}}),
       "'parameters[0].b' = 20000 is out of range: allowed [0.01, 10000]"},
      {parameter({{"distribution", "gamma"}, {"shape", 1e-300}, {"scale", 0.01}}),
       "'parameters[0].shape' = 1e-300 is out of range: allowed [0.01, 10000]"},
      {parameter({{"distribution", "weibull"}, {"shape", 0.4}, {"scale", 0.2}}),
       "'parameters[0].shape' = 0.4 is out of range: allowed [0.5, 50]"},
      // A guide clearance that pads the planning grid beyond its cells, named as such.
      {[](json& j) {
         j["guide"] = {{"clearance", 1000.0}};
       },
       "field 'guide.clearance' = 1000 pads the planning grid"},
  };
  for (const auto& c : cases) {
    const std::string message = refusal(edited("wheeled_robot.json", c.edit));
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.expected << " | " << message;
  }
  // A 1 MB name is not echoed whole; a right-to-left override is shown as its code.
  const std::string huge = refusal(edited("wheeled_robot.json", [](json& j) {
    j["parameters"][0]["name"] = std::string(1 << 20, 'n');
  }));
  EXPECT_NE(huge.find("'parameters[0].name' is 'nnnn"), std::string::npos) << huge.substr(0, 200);
  EXPECT_NE(huge.find("...' (1048576 bytes), expected 'd'"), std::string::npos)
      << huge.substr(0, 200);
  EXPECT_LT(huge.size(), 400u);
  const std::string rlo = refusal(
      edited("wheeled_robot.json", [](json& j) { j["parameters"][0]["name"] = "d\u202eevil"; }));
  EXPECT_NE(rlo.find("is 'd\\u202eevil'"), std::string::npos) << rlo;
  EXPECT_EQ(rlo.find("\u202e"), std::string::npos) << rlo;
  EXPECT_EQ(gpcddp::apps::printable("a\u2067b\u200fc\u2028d"), "a\\u2067b\\u200fc\\u2028d");
  EXPECT_EQ(gpcddp::apps::printable("caf\u00e9 \u4e2d"), "caf\u00e9 \u4e2d");  // other text passes
  const std::string unknownKey = refusal(
      edited("wheeled_robot.json", [](json& j) { j["solver"][std::string(100000, 'k')] = 1; }));
  EXPECT_LT(unknownKey.size(), 2000u);
  EXPECT_NE(unknownKey.find("(100000 bytes)"), std::string::npos);
}
}  // namespace
