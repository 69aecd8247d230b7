// Side by side: the robot's open-loop gPC CDDP problem (scenario file: dynamics, expected cost,
// chance constraints with the same s(p), control bounds, zero initial controls) solved by our
// constrained DDP solver and by IPOPT on its simultaneous transcription (bench/ipopt). Each
// solver runs `--repeats` times; the table gives the median wall time, the final cost, the
// maximum constraint violation, and the ratios. Results are also written as JSON.
#include <CLI/CLI.hpp>
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gpcddp/apps/gpc_planner.hpp"
#include "gpcddp/apps/mpc_controllers.hpp"
#include "gpcddp/apps/scenario.hpp"
#include "gpcddp/apps/usage_error.hpp"
#include "gpcddp/montecarlo/running_median.hpp"
#include "transcribed_ocp.hpp"

using namespace gpcddp;

namespace {

double median(const std::vector<double>& v) {
  montecarlo::RunningMedian m;
  for (double x : v) m.add(x);
  return m.median();
}

// The objective of a control sequence by rollout (the same number for both solvers' controls).
double rolloutCost(const ddp::OptimalControlProblem& p, const Eigen::VectorXd& x0,
                   const Eigen::MatrixXd& controls, double* maxViolation) {
  auto data = p.dynamics->createData();
  Eigen::VectorXd x = x0, g;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(p.controlSize());
  double cost = 0.0, violation = 0.0;
  for (int k = 0; k < p.horizon; ++k) {
    for (const auto& c : p.constraints)
      if (c->dependsOnControl()) {
        g = ddp::constraintValues(*c, k, x, controls.col(k));
        violation = std::max(violation, g.maxCoeff());
      }
    cost += ddp::costValue(*p.cost, k, p.horizon, x, controls.col(k));
    p.dynamics->calc(*data, x, controls.col(k));
    x = data->xNext;
    for (const auto& c : p.constraints)
      if (!c->dependsOnControl()) {
        g = ddp::constraintValues(*c, k + 1, x, zero);
        violation = std::max(violation, g.maxCoeff());
      }
  }
  *maxViolation = violation;
  return cost + ddp::costValue(*p.cost, p.horizon, p.horizon, x, zero);
}

int run(int argc, char** argv) {
  CLI::App cli{"Open-loop gPC CDDP of the robot: our solver against IPOPT on the same problem"};
  std::string scenarioPath = std::string(GPCDDP_DATA_DIR) + "/wheeled_robot.json";
  std::string jsonPath = "ipopt_vs_gpc_cddp.json";
  int repeats = 5;
  int ipoptMaxIterations = 3000;
  double ipoptTolerance = 1e-6;
  cli.add_option("--scenario", scenarioPath, "robot scenario file")->check(CLI::ExistingFile);
  cli.add_option("--repeats", repeats, "solves per solver (median time)")
      ->check(CLI::Range(1, 1000));
  cli.add_option("--json", jsonPath, "where the results go");
  cli.add_option("--ipopt-max-iterations", ipoptMaxIterations)->check(CLI::Range(1, 100000));
  cli.add_option("--ipopt-tol", ipoptTolerance, "IPOPT's tol")->check(CLI::Range(1e-12, 1e-1));
  if (!apps::parseCommandLine(cli, argc, argv)) return 0;

  const apps::Scenario scenario = apps::readScenario(scenarioPath, "wheeled_robot");
  const apps::ExperimentSpec& spec = scenario.spec;
  if (spec.scaling != apps::ScalingSource::Gaussian)
    throw apps::UsageError(
        "scaling.source: must be \"gaussian\" for this comparison (a Monte Carlo s(p) changes "
        "with the trajectory, so IPOPT would see a moving NLP)");

  const auto system = apps::makeGpcSystem(spec, apps::GermSet::OpenLoop);
  apps::GpcPlanner planner(spec, system, spec.horizon, spec.openLoopSolver, scenario.seed);
  const ddp::OptimalControlProblem& problem = planner.solver().problem();
  const Eigen::VectorXd X0 = system->initialCoefficients(spec.x0);
  const Eigen::MatrixXd U0 = apps::initialControls(spec, spec.horizon);

  using Clock = std::chrono::steady_clock;
  std::vector<double> ddpTimes, ipoptTimes;
  ddp::SolverResult ddpResult;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = Clock::now();
    ddpResult = planner.solve(X0, U0);
    ddpTimes.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }

  Ipopt::SmartPtr<bench::TranscribedOcp> nlp;
  int ipoptIterations = 0;
  Ipopt::ApplicationReturnStatus ipoptStatus = Ipopt::Internal_Error;
  for (int i = 0; i < repeats; ++i) {
    nlp = new bench::TranscribedOcp(problem, X0, U0);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetStringValue("hessian_approximation", "limited-memory");
    app->Options()->SetNumericValue("tol", ipoptTolerance);
    app->Options()->SetNumericValue("constr_viol_tol", spec.openLoopSolver.constraintTolerance);
    app->Options()->SetIntegerValue("max_iter", ipoptMaxIterations);
    if (app->Initialize() != Ipopt::Solve_Succeeded)
      throw std::runtime_error("IPOPT failed to initialize");
    const auto t0 = Clock::now();
    ipoptStatus = app->OptimizeTNLP(nlp);
    ipoptTimes.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    const Ipopt::SmartPtr<Ipopt::SolveStatistics> statistics = app->Statistics();
    ipoptIterations = Ipopt::IsValid(statistics) ? statistics->IterationCount() : -1;
  }

  double ddpViolation = 0.0, ipoptViolation = 0.0;
  const double ddpCost = rolloutCost(problem, X0, ddpResult.controls, &ddpViolation);
  const double ipoptCost = rolloutCost(problem, X0, nlp->controls(), &ipoptViolation);
  const double ddpTime = median(ddpTimes), ipoptTime = median(ipoptTimes);

  std::printf(
      "robot open-loop gPC CDDP: n(K+1) = %d, m = %d, N = %d, %d chance-constraint rows/knot\n",
      problem.stateSize(), problem.controlSize(), problem.horizon, problem.constraintRows());
  std::printf("IPOPT NLP: %d variables, %d constraints, limited-memory Hessian, tol %.0e\n\n",
              nlp->variableCount(), nlp->constraintCount(), ipoptTolerance);
  std::printf("%-12s %12s %12s %16s %14s %s\n", "solver", "time [ms]", "iterations",
              "cost (rollout)", "max violation", "status");
  std::printf("%-12s %12.2f %12d %16.6f %14.2e %s\n", "gpc_cddp", 1e3 * ddpTime,
              ddpResult.iterations, ddpCost, ddpViolation, ddp::toString(ddpResult.status).c_str());
  std::printf("%-12s %12.2f %12d %16.6f %14.2e %d (IPOPT ApplicationReturnStatus)\n", "ipopt",
              1e3 * ipoptTime, ipoptIterations, ipoptCost, ipoptViolation,
              static_cast<int>(ipoptStatus));
  const double speedup = ipoptTime / ddpTime;
  const double costGap = (ddpCost - ipoptCost) / std::abs(ipoptCost);
  std::printf("IPOPT: %.0f %% of its time in our callbacks (model/cost/constraint evaluations)\n",
              100.0 * nlp->evaluationSeconds() / ipoptTimes.back());
  std::printf("\nspeed-up (IPOPT time / ours): %.1fx;  cost gap (ours - IPOPT) / IPOPT: %+.3f %%\n",
              speedup, 100.0 * costGap);

  nlohmann::json out = {{"scenario", scenarioPath},
                        {"repeats", repeats},
                        {"problem",
                         {{"expanded_state_size", problem.stateSize()},
                          {"controls", problem.controlSize()},
                          {"horizon", problem.horizon},
                          {"constraint_rows_per_knot", problem.constraintRows()}}},
                        {"gpc_cddp",
                         {{"median_time_s", ddpTime},
                          {"times_s", ddpTimes},
                          {"iterations", ddpResult.iterations},
                          {"cost", ddpCost},
                          {"max_violation", ddpViolation},
                          {"status", ddp::toString(ddpResult.status)}}},
                        {"ipopt",
                         {{"median_time_s", ipoptTime},
                          {"times_s", ipoptTimes},
                          {"iterations", ipoptIterations},
                          {"cost", ipoptCost},
                          {"objective_reported", nlp->objective()},
                          {"max_violation", ipoptViolation},
                          {"max_violation_nlp", nlp->maxViolation()},
                          {"callback_time_s_last_run", nlp->evaluationSeconds()},
                          {"return_status", static_cast<int>(ipoptStatus)},
                          {"tol", ipoptTolerance},
                          {"hessian", "limited-memory"}}},
                        {"speedup", speedup},
                        {"relative_cost_gap", costGap}};
  const std::string tmp = jsonPath + ".partial";
  {
    std::ofstream f(tmp);
    f << out.dump(2) << "\n";
    if (!f) throw std::runtime_error("cannot write " + tmp);
  }
  std::rename(tmp.c_str(), jsonPath.c_str());
  std::printf("results: %s\n", jsonPath.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return apps::runGuarded("ipopt_vs_gpc_cddp", [&] { return run(argc, argv); });
}
