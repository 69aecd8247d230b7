// The worked example of your own model (docs/own_model.md): the car of
// apps/experiments/car_model.hpp, its derivatives against central differences, the model
// registry, and the car run from its own scenario file (data/car.json) through gPC CDDP and the
// gPC MPC, with the outcomes as statistics over several seeds, and the `car` program's file.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "app_runner.hpp"
#include "car_model.hpp"
#include "gpcddp/apps/experiment.hpp"
#include "gpcddp/apps/model_registry.hpp"
#include "gpcddp/apps/scenario.hpp"
#include "gpcddp/ddp/numdiff_model.hpp"
#include "gpcddp/io/h5_reader.hpp"
#include "gpcddp/montecarlo/clopper_pearson.hpp"

namespace {

namespace fs = std::filesystem;
using gpcddp::apps::findModel;
using gpcddp::apps::ModelEntry;
using gpcddp::apps::registerModel;
using gpcddp::apps::Scenario;
using gpcddp::montecarlo::clopperPearson;

// Registers the car once per test process (ctest runs each test in its own).
void registerCar() {
  if (findModel("car") == nullptr) registerModel(car_example::carModelEntry());
}

Scenario carScenario() {
  registerCar();
  return gpcddp::apps::readScenario(GPCDDP_DATA_DIR "/car.json", "car");
}

const gpcddp::apps::MethodOutcome& method(const gpcddp::apps::ExperimentResult& r,
                                          const std::string& name) {
  for (const auto& m : r.methods)
    if (m.name == name) return m;
  throw std::logic_error("no method " + name);
}

TEST(CarModel, DerivativesMatchCentralDifferences) {
  const car_example::Car car(0.05);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector4d x(3 * U(rng), 3 * U(rng), 3 * U(rng), 2 * U(rng));
    const Eigen::Vector2d u(5 * U(rng), 2 * U(rng));
    const Eigen::Vector2d zeta(2.0 + 0.5 * U(rng), 1.0 + 0.5 * U(rng));
    const Eigen::Vector4d w(U(rng), U(rng), U(rng), U(rng));
    const gpcddp::ddp::DerivativeCheck c = gpcddp::ddp::checkDerivatives(car, x, u, zeta, w);
    EXPECT_LT(c.worst(), 1e-7) << "trial " << trial << ": fx " << c.fx << " fu " << c.fu
                               << " fzeta " << c.fzeta << " combined " << c.combined << " hxx "
                               << c.hxx << " hux " << c.hux << " huu " << c.huu;
  }
}

TEST(CarModel, SpeedDecaysAsTheDragOverTheMassSays) {
  // With F = 0 the speed obeys v+ = (1 - dt b / m) v: after k steps v0 (1 - dt b / m)^k.
  const car_example::Car car(0.05);
  Eigen::Vector4d x(0, 0, 0, 2.0), next;
  const Eigen::Vector2d u(0.0, 0.0), zeta(2.0, 1.0);
  for (int k = 0; k < 40; ++k) {
    car.calc(x, u, zeta, next);
    x = next;
  }
  EXPECT_NEAR(x[3], 2.0 * std::pow(1.0 - 0.05 * 1.0 / 2.0, 40), 1e-14);
  EXPECT_NEAR(x[1], 0.0, 0.0);  // straight ahead
}

TEST(ModelRegistry, RefusesDuplicatesAndMalformedEntries) {
  registerCar();
  auto expectRefused = [](ModelEntry e, const std::string& phrase) {
    try {
      registerModel(std::move(e));
      ADD_FAILURE() << "accepted, expected: " << phrase;
    } catch (const std::invalid_argument& ex) {
      EXPECT_NE(std::string(ex.what()).find(phrase), std::string::npos) << ex.what();
    }
  };
  expectRefused(car_example::carModelEntry(), "registered already");
  ModelEntry e = car_example::carModelEntry();
  e.name = "Car 2";
  expectRefused(e, "lower case");
  e.name = "car2";
  e.positions = {0};
  expectRefused(e, "positions");
  e.positions = {1, 1};
  expectRefused(e, "positions");
  e.positions = {0, 1};
  e.make = nullptr;
  expectRefused(e, "factory");
  EXPECT_EQ(findModel("car2"), nullptr);
  ASSERT_NE(findModel("wheeled_robot"), nullptr);
  EXPECT_EQ(findModel("quadrotor")->positions, (std::vector<int>{0, 1, 2}));
}

// A model whose state names are one short of its states (the file would label 3 of 4 columns).
class ShortNames final : public gpcddp::ddp::ParametricModel {
 public:
  int stateSize() const override { return 4; }
  int controlSize() const override { return 2; }
  int parameterSize() const override { return 2; }
  std::vector<std::string> parameterNames() const override { return {"m", "b"}; }
  std::vector<std::string> stateNames() const override { return {"x", "y", "theta"}; }
  void calc(const gpcddp::ddp::ConstVectorRef& x, const gpcddp::ddp::ConstVectorRef&,
            const gpcddp::ddp::ConstVectorRef&, gpcddp::ddp::VectorRef xNext) const override {
    xNext = x;
  }
};

TEST(ModelRegistry, ScenarioNamesTheRegisteredModels) {
  registerCar();
  std::ifstream in(GPCDDP_DATA_DIR "/car.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "\"model\": \"car\"";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "\"model\": \"boat\"");
  try {
    gpcddp::apps::parseScenario(text, "", "test");
    FAIL() << "an unregistered model was accepted";
  } catch (const gpcddp::apps::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("'model'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("car, quadrotor, wheeled_robot"), std::string::npos)
        << e.what();
  }
  // A position index beyond the state: refused when a scenario builds the model.
  ModelEntry wide = car_example::carModelEntry();
  wide.name = "car_wide";
  wide.positions = {0, 4};
  registerModel(wide);
  text.replace(text.find("\"model\": \"boat\""), 15, "\"model\": \"car_wide\"");
  EXPECT_THROW(gpcddp::apps::parseScenario(text, "", "test"), gpcddp::apps::UsageError);
  registerModel(
      {"car_short_names", [](double) { return std::make_shared<const ShortNames>(); }, {0, 1}});
  text.replace(text.find("\"model\": \"car_wide\""), 19, "\"model\": \"car_short_names\"");
  try {
    gpcddp::apps::parseScenario(text, "", "test");
    FAIL() << "a model with 3 state names for 4 states was accepted";
  } catch (const gpcddp::apps::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("declares 3 state names for 4"), std::string::npos)
        << e.what();
  }
}

// gPC CDDP over N from data/car.json: the plan converges, meets its chance constraints, its
// obstacle rows are violated by the realizations no more often than 1 - p allows (pooled over
// three seeds), and its predicted mean follows the realizations' (Monte Carlo of the true model).
TEST(CarModel, GpcCddpPlanFromItsScenarioHoldsItsChanceConstraints) {
  const Scenario sc = carScenario();
  const double p = sc.spec.probability;
  long worstKnotCollisions = 0, trials = 0;
  for (std::uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto r = gpcddp::apps::runExperiment(sc, {"gpc_cddp"}, 400, seed, false);
    const auto& m = method(r, "gpc_cddp");
    EXPECT_EQ(m.plan.status, "converged");
    EXPECT_LE(m.plan.maxViolation, sc.spec.openLoopSolver.constraintTolerance);
    // The worst knot's collision count of this seed's realizations.
    worstKnotCollisions += std::lround(m.statistics.knotCollisionRate.maxCoeff() * 400);
    trials += 400;
    // Predicted mean within a fifth of the realizations' spread at every knot (the empirical
    // mean's own error is 0.05 of it at R = 400).
    EXPECT_LT(m.statistics.meanError.maxCoeff(), 0.2);
  }
  const auto rate = clopperPearson(worstKnotCollisions, trials);
  EXPECT_LT(rate.lower, 1.0 - p) << worstKnotCollisions << " of " << trials;
}

// The gPC MPC from the same file: over three seeds it reaches the goal in (nearly) every
// realization and never collides (pooled Clopper-Pearson bounds).
TEST(CarModel, GpcMpcReachesWithoutCollisionOverThreeSeeds) {
  const Scenario sc = carScenario();
  long reached = 0, collided = 0, total = 0;
  for (std::uint64_t seed : {4, 5, 6}) {
    const auto r = gpcddp::apps::runExperiment(sc, {"gpc_mpc_cddp"}, 40, seed, false);
    const auto& m = method(r, "gpc_mpc_cddp");
    reached += std::lround(m.reachRate * 40);
    collided += std::lround(m.statistics.collisionProbability.estimate * 40);
    EXPECT_EQ(m.problemRealizations, 0) << "seed " << seed;
    total += 40;
  }
  EXPECT_GT(clopperPearson(reached, total).lower, 0.9) << reached << " of " << total;
  EXPECT_LT(clopperPearson(collided, total).upper, 1.0 - sc.spec.probability)
      << collided << " of " << total;
}

TEST(CarModel, ProgramWritesTheExperimentFileOfTheCar) {
  const fs::path dir = gpcddp::testing::scratchDirectory("gpcddp_car_program");
  const fs::path out = dir / "car.h5";
  fs::remove(out);
  const auto o = gpcddp::testing::runApp(
      GPCDDP_CAR_PATH, "--realizations 6 --method gpc_mpc_cddp --out " + out.string(), dir);
  ASSERT_EQ(o.status, 0) << o.stderrText;
  const gpcddp::io::H5Reader r(out);
  EXPECT_EQ(r.readStringAttribute("/scenario", "model"), "car");
  EXPECT_EQ(r.shape("/gpc_mpc_cddp/realizations/x"), (std::vector<std::size_t>{6, 81, 4}));
  EXPECT_TRUE(r.nonFiniteValues().empty());
  fs::remove(out);
  // The other programs do not know the car.
  const auto refused = gpcddp::testing::runApp(
      GPCDDP_WHEELED_ROBOT_PATH,
      std::string("--config ") + GPCDDP_DATA_DIR + "/car.json --out " + out.string(), dir);
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.stderrText.find("model"), std::string::npos) << refused.stderrText;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
