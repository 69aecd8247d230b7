// Uncertain initial states: per-realization draws against their distributions, separate from the
// parameters' streams; the gPC propagation of an uncertain initial pose against closed forms
// (Genz-Keister sparse grid) and against Monte Carlo of the true robot (the d = 6 scenario, every
// rule); the germ sets of open-loop plans and receding-horizon cycles; the scenario section.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gpcddp/apps/gpc_planner.hpp"
#include "gpcddp/apps/mpc_controllers.hpp"
#include "gpcddp/apps/resource_estimate.hpp"
#include "gpcddp/apps/scenario.hpp"
#include "gpcddp/apps/usage_error.hpp"
#include "gpcddp/ddp/gpc/gpc_dynamics.hpp"
#include "gpcddp/ddp/models/wheeled_robot.hpp"
#include "gpcddp/montecarlo/sample_validation.hpp"

namespace {

using namespace gpcddp;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using nlohmann::json;

const std::filesystem::path kPoseData = GPCDDP_DATA_DIR;

json poseScenario() {
  std::ifstream in(kPoseData / "wheeled_robot_uncertain_pose.json");
  return json::parse(in);
}

apps::Scenario parsePose(const json& j) {
  return apps::parseScenario(j.dump(), "", "test.json");
}

std::string poseRefusal(const json& j) {
  try {
    parsePose(j);
  } catch (const apps::UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(UncertainInitialState, DrawsFollowTheirDistributionsOnTheirOwnStreams) {
  montecarlo::SimulationSetup setup{
      std::make_shared<ddp::WheeledRobot>(0.02),
      std::vector<uq::RandomVariable>(3, uq::RandomVariable::normalFromVariance(0.2, 1.5e-3)),
      Eigen::Vector3d(1.0, 2.0, 3.0), 10};
  setup.initialStates = {{1, uq::RandomVariable::normal(0.1, 0.05)},
                         {2, uq::RandomVariable::uniform(-0.2, 0.2)}};
  const int R = 20000;
  double sy = 0, syy = 0, st = 0, stt = 0;
  for (int r = 0; r < R; ++r) {
    const VectorXd x = montecarlo::sampleInitialState(setup, 7, r);
    ASSERT_EQ(x[0], 1.0);  // a certain state keeps x0
    const double y = x[1] - 2.0, t = x[2] - 3.0;
    sy += y, syy += y * y, st += t, stt += t * t;
    ASSERT_LE(std::abs(t), 0.2);
  }
  const double my = sy / R, vy = syy / R - my * my, mt = st / R, vt = stt / R - mt * mt;
  // Normal(0.1, 0.05): se(mean) = 0.05 / sqrt(R), se(var) = 0.05^2 sqrt(2 / R).
  EXPECT_NEAR(my, 0.1, 4 * 0.05 / std::sqrt(R));
  EXPECT_NEAR(vy, 0.0025, 4 * 0.0025 * std::sqrt(2.0 / R));
  // Uniform(-0.2, 0.2): variance a^2 / 3, fourth moment a^4 / 5.
  const double a = 0.2, var = a * a / 3, mu4 = std::pow(a, 4) / 5;
  EXPECT_NEAR(mt, 0.0, 4 * std::sqrt(var / R));
  EXPECT_NEAR(vt, var, 4 * std::sqrt((mu4 - var * var) / R));

  // Realizations start at those draws, their parameters are those of a run without uncertain
  // initial states, and any thread count gives the same numbers.
  const montecarlo::OpenLoopPolicy policy(MatrixXd::Constant(2, 10, 3.0));
  const auto serial = montecarlo::simulate(setup, policy, 50, 11, false);
  const auto parallel = montecarlo::simulate(setup, policy, 50, 11, true);
  montecarlo::SimulationSetup certain = setup;
  certain.initialStates.clear();
  const auto plain = montecarlo::simulate(certain, policy, 50, 11, true);
  for (int r = 0; r < 50; ++r) {
    const auto& s = serial[static_cast<std::size_t>(r)];
    EXPECT_EQ(s.states.col(0), montecarlo::sampleInitialState(setup, 11, r)) << r;
    EXPECT_EQ(s.states, parallel[static_cast<std::size_t>(r)].states) << r;
    EXPECT_EQ(s.parameters, plain[static_cast<std::size_t>(r)].parameters) << r;
    EXPECT_EQ(plain[static_cast<std::size_t>(r)].states.col(0), setup.x0) << r;
  }
  setup.initialStates = {{3, uq::RandomVariable::normal(0.0, 1.0)}};
  EXPECT_THROW(montecarlo::sampleInitialState(setup, 1, 0), std::invalid_argument);
}

// Known parameters, constant wheel speeds, x(0) ~ N(0, sx^2) and theta(0) ~ N(0, s^2): theta_k =
// theta_0 + k w dt and x_N = x_0 + v dt sum_k cos(theta_0 + c_k), c_k = k w dt (Euler steps), so
// with E cos(t + a) = e^{-s^2/2} cos a and E cos(t + a) cos(t + b) = (cos(a - b) + e^{-2 s^2}
// cos(a + b)) / 2 (and the like for sin) the moments at knot N are closed forms. The degree-4
// Galerkin propagation on a nested (Genz-Keister) sparse grid matches them to its truncation
// (about s^10 / 5!).
TEST(UncertainInitialState, GaussianPoseSpreadMatchesTheClosedForm) {
  const double dt = 0.02, sx = 0.05, s = 0.1, uR = 12.0, uL = 8.0;
  const int N = 60;
  const std::vector<uq::RandomVariable> known(3, uq::RandomVariable::normal(0.2, 0.0));
  ddp::GpcSettings settings;
  settings.degree = 4;
  settings.quadrature = ddp::QuadratureKind::Smolyak;
  settings.sparseLevel = 5;  // exact to degree 9 >= 2 r
  settings.sparseSequence = uq::SparseSequence::Nested;
  const auto system = std::make_shared<ddp::GpcSystem>(
      std::make_shared<ddp::WheeledRobot>(dt), known,
      std::vector<ddp::UncertainInitialState>{{0, uq::RandomVariable::normal(0.0, sx)},
                                              {2, uq::RandomVariable::normal(0.0, s)}},
      settings);
  ASSERT_EQ(system->germDimension(), 5);
  const ddp::GpcDynamics f(system);
  auto data = f.createData();
  VectorXd X = system->initialCoefficients(Eigen::Vector3d::Zero());
  EXPECT_NEAR(system->covariance(X)(0, 0), sx * sx, 1e-17);
  EXPECT_NEAR(system->covariance(X)(2, 2), s * s, 1e-17);
  for (int k = 0; k < N; ++k) {
    f.calc(*data, X, Eigen::Vector2d(uR, uL));
    X = data->xNext;
  }
  const double v = 0.2 * (uR + uL) / 2, w = 0.2 * (uR - uL) / (2 * 0.2);
  const double e1 = std::exp(-s * s / 2), e2 = std::exp(-2 * s * s);
  double mx = 0, my = 0, vxx = 0, vyy = 0, vxy = 0;
  for (int j = 0; j < N; ++j) {
    const double a = j * w * dt;
    mx += e1 * std::cos(a);
    my += e1 * std::sin(a);
    for (int k = 0; k < N; ++k) {
      const double b = k * w * dt;
      vxx += 0.5 * (std::cos(a - b) + e2 * std::cos(a + b)) - e1 * e1 * std::cos(a) * std::cos(b);
      vyy += 0.5 * (std::cos(a - b) - e2 * std::cos(a + b)) - e1 * e1 * std::sin(a) * std::sin(b);
      vxy += 0.5 * (e2 * std::sin(a + b) + std::sin(b - a)) - e1 * e1 * std::cos(a) * std::sin(b);
    }
  }
  const double h = v * dt;
  const VectorXd mean = system->mean(X);
  const MatrixXd cov = system->covariance(X);
  EXPECT_NEAR(mean[0], h * mx, 1e-10);
  EXPECT_NEAR(mean[1], h * my, 1e-10);
  EXPECT_NEAR(mean[2], N * w * dt, 1e-12);
  EXPECT_NEAR(cov(0, 0), h * h * vxx + sx * sx, 1e-8 * cov(0, 0));
  EXPECT_NEAR(cov(1, 1), h * h * vyy, 1e-8 * cov(1, 1));
  EXPECT_NEAR(cov(0, 1), h * h * vxy, 1e-8 * std::sqrt(cov(0, 0) * cov(1, 1)));
  EXPECT_NEAR(cov(2, 2), s * s, 1e-14);
}

// The d = 6 scenario (3 parameters, the pose): the position spread of the propagation under a
// fixed, turning control sequence against 20000 Monte Carlo realizations of the true robot at
// every knot (Monte Carlo's standard error of the spread: 0.5 %). The truncation dominates at
// order 2 (measured: 8 % on the nested grid, 11 % on the tensor rule by knot 60) and falls with
// the order; at order 4 the nested grid's 709 nodes are within 0.6 %.
TEST(UncertainInitialState, PoseScenarioSpreadConvergesToMonteCarloWithTheOrder) {
  const apps::Scenario base = parsePose(poseScenario());
  const apps::ExperimentSpec& spec = base.spec;
  ASSERT_EQ(spec.initialStates.size(), 3u);
  const int N = spec.horizon;
  MatrixXd controls(2, N);
  for (int k = 0; k < N; ++k) controls.col(k) << 10.5 + 2 * std::sin(0.1 * k), 9.5;
  const montecarlo::SimulationSetup setup{spec.model, spec.parameters, spec.x0, spec.horizon,
                                          spec.initialStates};
  const auto reals =
      montecarlo::simulate(setup, montecarlo::OpenLoopPolicy(controls), 20000, 3, true);
  auto spreadOf = [&](const MatrixXd& cov) { return std::sqrt(cov(0, 0) + cov(1, 1)); };
  VectorXd mc(N + 1);
  for (int k = 0; k <= N; ++k) {
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    for (const auto& r : reals) m += r.states.col(k).head<2>();
    m /= reals.size();
    double t = 0;
    for (const auto& r : reals) t += (r.states.col(k).head<2>() - m).squaredNorm();
    mc[k] = std::sqrt(t / (reals.size() - 1));
  }
  EXPECT_NEAR(mc[0], 0.05 * std::sqrt(2.0), 0.05 * std::sqrt(2.0) * 0.03);  // the x0 draws
  // The largest relative error over the knots of a rule at an order.
  auto worstError = [&](int order, const json& quadrature) {
    json j = poseScenario();
    j["order"] = order;
    j.erase("quadrature");
    for (auto it = quadrature.begin(); it != quadrature.end(); ++it) j[it.key()] = it.value();
    const auto system = apps::makeGpcSystem(parsePose(j).spec, apps::GermSet::OpenLoop);
    const ddp::GpcDynamics f(system);
    auto data = f.createData();
    VectorXd X = system->initialCoefficients(spec.x0);
    EXPECT_NEAR(spreadOf(system->covariance(X)), 0.05 * std::sqrt(2.0), 1e-15);
    double worst = 0;
    for (int k = 1; k <= N; ++k) {
      f.calc(*data, X, controls.col(k - 1));
      X = data->xNext;
      worst = std::max(worst, std::abs(spreadOf(system->covariance(X)) / mc[k] - 1.0));
    }
    return worst;
  };
  auto nested = [](int level) {
    return json{{"quadrature", {{"rule", "smolyak"}, {"level", level}}}};
  };
  const double nested2 = worstError(2, nested(3)), nested4 = worstError(4, nested(5));
  const double tensor2 = worstError(2, {{"quadrature_points", 3}}),
               tensor3 = worstError(3, {{"quadrature_points", 4}});
  EXPECT_LT(nested4, 0.02);
  EXPECT_LT(nested4, nested2 / 4);
  EXPECT_LT(tensor3, tensor2 * 0.6);
  EXPECT_LT(nested2, 0.12);
  EXPECT_LT(tensor2, 0.15);
}

// The run-time estimate sizes each system by its own germs: the quadrotor with an uncertain
// roll is a 3-germ plan, but its receding horizon measures the roll (2 germs, as without it).
TEST(UncertainInitialState, ResourceEstimateCountsThePlansGermsOnly) {
  std::ifstream in(kPoseData / "quadrotor.json");
  json j = json::parse(in);
  const apps::ExperimentSpec plain = parsePose(j).spec;
  j["initial_state_uncertainty"] = {
      {{"state", "phi"}, {"distribution", "normal"}, {"mean", 0.0}, {"std", 0.05}}};
  const apps::ExperimentSpec spec = parsePose(j).spec;
  const apps::ResourceEstimate e = apps::estimateResources(spec, 2),
                               before = apps::estimateResources(plain, 2);
  EXPECT_EQ(e.openLoop.germs, before.openLoop.germs + 1);
  EXPECT_EQ(e.recedingHorizon.germs, before.recedingHorizon.germs);
  EXPECT_EQ(e.mpcSecondsPerStep, before.mpcSecondsPerStep);
  EXPECT_NO_THROW(apps::requireAffordable(spec, 2, false));
}

TEST(UncertainInitialState, PlansCarryThePoseSpreadAndCyclesMeasureIt) {
  json j = poseScenario();
  j["measurement_noise_std"] = {0.0, 0.01, 0.0};
  const apps::ExperimentSpec spec = parsePose(j).spec;
  const auto plan = apps::makeGpcSystem(spec, apps::GermSet::OpenLoop);
  EXPECT_EQ(plan->germNames(),
            (std::vector<std::string>{"d", "r_R", "r_L", "x0:x", "x0:y", "x0:theta"}));
  EXPECT_TRUE(plan->covariance(plan->initialCoefficients(spec.x0))
                  .isApprox(0.0025 * MatrixXd::Identity(3, 3), 1e-14));
  // A cycle starts from the measured state: only the measurement noise is uncertain there.
  const auto cycle = apps::makeGpcSystem(spec, apps::GermSet::RecedingHorizon);
  EXPECT_EQ(cycle->germNames(), (std::vector<std::string>{"d", "r_R", "r_L", "x0:y"}));
  const MatrixXd c = cycle->covariance(cycle->initialCoefficients(spec.x0));
  EXPECT_NEAR(c(1, 1), 1e-4, 1e-18);
  EXPECT_EQ(c(0, 0), 0.0);
  EXPECT_EQ(c(2, 2), 0.0);
}

TEST(UncertainInitialState, ScenarioSectionIsCheckedAndRoundTrips) {
  const apps::Scenario sc = parsePose(poseScenario());
  ASSERT_EQ(sc.spec.initialStates.size(), 3u);
  EXPECT_EQ(sc.spec.initialStates[2].stateIndex, 2);
  EXPECT_EQ(sc.spec.quadraturePoints, std::vector<int>(6, 3));  // level 3: 3-point GK rules
  // The resolved scenario reads back to the same uncertainty.
  const apps::Scenario again = parsePose(json::parse(apps::resolvedScenarioJson(sc)));
  ASSERT_EQ(again.spec.initialStates.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(again.spec.initialStates[i].stateIndex, sc.spec.initialStates[i].stateIndex);
    EXPECT_EQ(again.spec.initialStates[i].variable.parameterB(), 0.05);
  }
  // Nested sparse grids place Genz-Keister nodes: the largest rule's points per germ.
  json nested = poseScenario();
  nested["quadrature"] = {{"rule", "smolyak"}, {"level", 4}};
  EXPECT_EQ(parsePose(nested).spec.quadraturePoints, std::vector<int>(6, 9));

  auto refused = [&](const std::function<void(json&)>& edit, const std::string& field,
                     const std::string& words) {
    json j = poseScenario();
    edit(j);
    const std::string message = poseRefusal(j);
    EXPECT_NE(message.find(field), std::string::npos) << message;
    EXPECT_NE(message.find(words), std::string::npos) << message;
  };
  refused([](json& j) { j["initial_state_uncertainty"][0]["state"] = "z"; },
          "initial_state_uncertainty[0].state", "is 'z': allowed x, y, theta");
  refused([](json& j) { j["initial_state_uncertainty"][0]["std"] = 0.0; },
          "initial_state_uncertainty[0]", "no spread");
  // The mean start is checked like x0: outside every (grown) obstacle, inside every bound.
  refused(
      [](json& j) {
        j["initial_state_uncertainty"][0] = {
            {"state", "x"}, {"distribution", "uniform"}, {"low", 0.8}, {"high", 1.0}};
        j["initial_state_uncertainty"][1] = {
            {"state", "y"}, {"distribution", "uniform"}, {"low", 2.0}, {"high", 2.2}};
      },
      "obstacles[0]", "contains the mean start");
  refused(
      [](json& j) {
        j["state_bounds"] = {{{"state", "theta"}, {"lower", -1.0}, {"upper", 1.0}}};
        j["initial_state_uncertainty"][2]["mean"] = 1.1;
      },
      "state_bounds[0]", "excludes the start x0 + the mean of initial_state_uncertainty");
  refused([](json& j) { j["initial_state_uncertainty"][1]["state"] = "x"; },
          "initial_state_uncertainty[1].state", "twice");
  refused([](json& j) { j["initial_state_uncertainty"][0]["std"] = -1.0; },
          "initial_state_uncertainty[0].std", "");
  refused([](json& j) { j["initial_state_uncertainty"][0]["stdd"] = 1.0; },
          "initial_state_uncertainty[0].stdd", "did you mean 'std'");
  refused([](json& j) { j["initial_state_uncertainty"][0]["distribution"] = "cauchy"; },
          "initial_state_uncertainty[0].distribution", "allowed normal");
  refused(
      [](json& j) {
        j["initial_state_uncertainty"] = {{"state", "x"}};
      },
      "initial_state_uncertainty", "array");
  refused([](json& j) { j["initial_state_uncertainty"][0]["std"] = 1e7; },
          "initial_state_uncertainty[0]", "allowed up to");
  refused(
      [](json& j) {
        j["initial_state_uncertainty"][0] = {
            {"state", "x"}, {"distribution", "empirical"}, {"samples", {0.0, 0.1, 0.0}}};
      },
      "initial_state_uncertainty[0]", "at most 2 points");
  // A normal parameter's nodes on a nested grid reach farther than Gauss rules of the same level:
  // at level 9 the 19-point Genz-Keister rule reaches 6.36 std, past the wheel base's domain.
  json far = poseScenario();
  far["quadrature"] = {{"rule", "smolyak"}, {"level", 9}, {"sequence", "gauss"}};
  EXPECT_EQ(poseRefusal(far), "");
  far["quadrature"]["sequence"] = "nested";
  const std::string message = poseRefusal(far);
  EXPECT_NE(message.find("parameters[0]"), std::string::npos) << message;
  EXPECT_NE(message.find("quadrature.level 9"), std::string::npos) << message;
}

}  // namespace
