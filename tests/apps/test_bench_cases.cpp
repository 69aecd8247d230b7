// bench_mpc's set-ups, written out with the library's API (bench/gpc_mpc_cases.hpp), are the
// scenario files': from the library and from the experiment layer, the robot's open-loop plan,
// the plan before the start and the first gPC MPC cycles of both models (the guide target, the
// shared germ table) give the same controls.
#include <gtest/gtest.h>

#include "../../bench/gpc_mpc_cases.hpp"
#include "gpcddp/apps/gpc_planner.hpp"
#include "gpcddp/apps/mpc_controllers.hpp"
#include "gpcddp/apps/scenario.hpp"

using namespace gpcddp;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// A named namespace, not an anonymous one: the sanitized CI's unity build joins this file with
// the other sources of its test target.
namespace bench_cases_test {

apps::Scenario scenarioFile(const std::string& model) {
  const std::string file = model == "quadrotor" ? "/quadrotor.json" : "/wheeled_robot.json";
  return apps::readScenario(GPCDDP_DATA_DIR + file, model);
}

// `cycles` cycles of realization 0 from x0, the plant the model at its mean parameters: the
// controls to 1e-9 relative. (Not bit for bit: with GCC -O3 the robot's agree bit for bit for 3
// cycles and to about 1e-15 after, with clang's sanitized -O1 build from the third cycle on; a
// controller built by the experiment layer agrees bit for bit with another built there, one
// built here with another built here; the cause is not found. Bitwise identity is promised
// across threads and ranks, not across two ways of building a problem.)
void expectSameCycles(const bench::GpcMpcCase& c, const apps::Scenario& sc, int cycles) {
  const apps::ExperimentSpec& spec = sc.spec;
  ASSERT_EQ(sc.seed, c.seed);
  const apps::GpcMpcPolicy policy(spec, sc.seed);
  const auto app = policy.start(0);
  const auto system = bench::makeSystem(c);
  const auto germs = bench::makeGerms(c, *system);
  const ddp::SolverResult plan = bench::planBeforeStart(c, system, germs.get());
  gpc::GpcMpcController controller = bench::makeController(c, system, germs.get(), &plan);
  const VectorXd mean = spec.meanParameters();
  VectorXd x = c.x0, u(c.initialControl.size()), next(x.size());
  double progress = 0.0;
  for (int k = 0; k < cycles; ++k) {
    app->control(k, x, u);
    if (c.guide) controller.setTarget(bench::guideTarget(c, x, progress));
    const VectorXd& v = controller.control(x);
    EXPECT_LE((v - u).norm(), 1e-9 * u.norm()) << "cycle " << k;
    c.model->calc(x, u, mean, next);
    x = next;
  }
}


TEST(BenchCases, TheRobotsOpenLoopPlanIsTheScenarioFiles) {
  const apps::Scenario sc = scenarioFile("wheeled_robot");
  const apps::ExperimentSpec& spec = sc.spec;
  apps::GpcPlanner app(spec, apps::makeGpcSystem(spec, apps::GermSet::OpenLoop), spec.horizon,
                       spec.openLoopSolver, sc.seed);
  const bench::GpcMpcCase c = bench::robotCase();
  const auto system = bench::makeSystem(c);
  gpc::GpcProblemSettings settings = c.problem;
  settings.scaling = bench::makeScaling(c, *system, false);
  settings.margin = c.openLoopSolver.constraintTolerance;
  gpc::GpcPlanner library(gpc::GpcProblem(system, settings, c.horizon), c.openLoopSolver);
  const MatrixXd U0 = c.initialControl.replicate(1, c.horizon);
  const ddp::SolverResult& expected = app.solve(system->initialCoefficients(c.x0), U0);
  const ddp::SolverResult& r = library.solveFrom(c.x0, U0);
  // The same plan (to rounding: the two problems are built along different paths).
  EXPECT_LE((r.controls - expected.controls).norm(), 1e-9 * expected.controls.norm());
}

TEST(BenchCases, TheRobotsGpcMpcCyclesAreTheScenarioFiles) {
  expectSameCycles(bench::robotCase(), scenarioFile("wheeled_robot"), 8);
}

TEST(BenchCases, TheQuadrotorsGpcMpcCyclesAreTheScenarioFiles) {
  const bench::GpcMpcCase c = bench::quadrotorCase();
  ASSERT_NE(c.guide, nullptr);
  expectSameCycles(c, scenarioFile("quadrotor"), 4);
}

}  // namespace bench_cases_test
