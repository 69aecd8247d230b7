// quadrature_comparison: the tensor rule against Smolyak sparse grids on a scenario, side by side
// in time and accuracy. Solves the scenario's open-loop gPC CDDP plan once (with its own rule:
// the reference controls), then for each rule of --rules:
//   nodes, the sum of the weights' magnitudes (1 for positive weights: how much the rule can
//   amplify the integrand's error), the gPC system's setup (basis, grid, projector) and one
//   propagation of the plan's controls with Jacobians (the dynamics' share of a DDP iteration), and
//   the error of the propagated position spread sqrt(trace Sigma_pos) against a Monte Carlo of the
//   true model under the same controls (--samples realizations: their parameters and initial states
//   drawn as in the experiment), at the last knot and the largest over the knots; with --solve, the
//   rule's own plan: solve time and iterations.
// A rule is tensor:Q (Q Gauss points per germ), nested:L (also smolyak:L: the sparse grid of level
// L on Genz-Keister / Gauss-Patterson rules, a scenario's default), gauss:L (on Gauss rules) or
// clenshaw_curtis:L; each is read as a scenario with that quadrature would be (its parameter
// nodes must stay in the model's domain) and refused above the programs' memory and time limits
// unless --force. Built-in models only (the wheeled robot, the quadrotor).
//
//   quadrature_comparison [--config data/wheeled_robot_uncertain_pose.json]
//       [--rules tensor:3,tensor:4,gauss:3,gauss:4,nested:3,nested:4] [--samples 200000]
//       [--seed 1] [--solve] [--force]

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <fstream>
#include <nlohmann/json.hpp>

#include "gpcddp/apps/gpc_planner.hpp"
#include "gpcddp/apps/mpc_controllers.hpp"
#include "gpcddp/apps/resource_estimate.hpp"
#include "gpcddp/apps/scenario.hpp"
#include "gpcddp/apps/usage_error.hpp"
#include "gpcddp/ddp/gpc/gpc_dynamics.hpp"
#include "gpcddp/montecarlo/sample_validation.hpp"
#include "gpcddp/montecarlo/validation_accumulator.hpp"
#include "gpcddp/uq/nested_rules.hpp"

namespace {

using namespace gpcddp;
using Clock = std::chrono::steady_clock;
using Eigen::MatrixXd;
using Eigen::VectorXd;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// A rule of --rules: tensor:Q, or a sparse grid of level L on a rule sequence (nested:L, also
// written smolyak:L as in scenario files, gauss:L, clenshaw_curtis:L).
struct Rule {
  std::string text;
  std::string kind;  // tensor, nested, gauss, clenshaw_curtis
  int value;         // points (tensor) or level
};

Rule parseRule(const std::string& text) {
  const auto colon = text.find(':');
  std::string kind = text.substr(0, colon);
  if (kind == "smolyak") kind = "nested";
  int value = 0;
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no number");
    std::size_t used = 0;
    value = std::stoi(text.substr(colon + 1), &used);
    if (used != text.size() - colon - 1) throw std::invalid_argument("trailing text");
  } catch (const std::exception&) {
    throw apps::UsageError("--rules: '" + text +
                           "' is not tensor:Q, nested:L (or smolyak:L), gauss:L or "
                           "clenshaw_curtis:L with a whole number");
  }
  if (kind != "tensor" && kind != "nested" && kind != "gauss" && kind != "clenshaw_curtis")
    throw apps::UsageError("--rules: '" + text +
                           "' is unknown: allowed tensor:Q, nested:L (or smolyak:L), gauss:L, "
                           "clenshaw_curtis:L");
  return {text, kind, value};
}

// The scenario with a rule, read as a scenario file is: the reader checks the points or level
// against the order and every parameter's nodes against its domain (message: --rules 'R': ...).
apps::ExperimentSpec withRule(const nlohmann::json& scenario, const Rule& rule) {
  nlohmann::json j = scenario;
  j.erase("quadrature");
  j.erase("quadrature_points");
  if (rule.kind == "tensor")
    j["quadrature_points"] = rule.value;
  else
    j["quadrature"] = {{"rule", "smolyak"}, {"level", rule.value}, {"sequence", rule.kind}};
  return apps::parseScenario(j.dump(), "", "--rules '" + rule.text + "'").spec;
}

// The memory of a rule's planner (bytes), against the programs' limit.
double plannerMemory(const apps::ExperimentSpec& spec) {
  return apps::estimateResources(spec, 1).memoryBytes;
}

// sqrt(trace) of the position covariance per knot.
double positionSpread(const MatrixXd& cov, const std::vector<int>& positions) {
  double t = 0.0;
  for (int a : positions) t += cov(a, a);
  return std::sqrt(std::max(t, 0.0));
}

// The true model's position spread per knot under open-loop controls, from `samples`
// realizations folded chunk by chunk (bounded memory) into montecarlo::ValidationAccumulator's
// streaming covariances, with its standard error by the delta method:
// se(sqrt(T)) ~ sd(|z - c|^2) / (2 sqrt(T) sqrt(R)), z the position, c the first chunk's mean.
void monteCarloSpread(const apps::ExperimentSpec& spec, const MatrixXd& controls, long samples,
                      std::uint64_t seed, VectorXd& spread, VectorXd& standardError) {
  const int knots = spec.horizon + 1, n = spec.model->stateSize();
  const montecarlo::SimulationSetup setup{spec.model, spec.parameters, spec.x0, spec.horizon,
                                          spec.initialStates};
  const montecarlo::OpenLoopPolicy policy(controls);
  montecarlo::ValidationAccumulator moments(n, knots, montecarlo::ObstacleSet{});
  VectorXd collisions(knots), d2Sum = VectorXd::Zero(knots), d2Squares = VectorXd::Zero(knots);
  MatrixXd centre;
  const int chunk = 20000;
  for (long first = 0; first < samples; first += chunk) {
    const int count = static_cast<int>(std::min<long>(chunk, samples - first));
    const auto reals =
        montecarlo::simulateRange(setup, policy, static_cast<int>(first), count, seed);
    if (first == 0) {
      centre = MatrixXd::Zero(n, knots);
      for (const auto& r : reals) centre += r.states;
      centre /= count;
    }
    for (const auto& r : reals) {
      moments.add(r, collisions);
      for (int k = 0; k < knots; ++k) {
        double d2 = 0.0;
        for (int a : spec.positions) d2 += std::pow(r.states(a, k) - centre(a, k), 2);
        d2Sum[k] += d2;
        d2Squares[k] += d2 * d2;
      }
    }
  }
  const montecarlo::ValidationStatistics stats = moments.statistics();
  spread.resize(knots);
  standardError.resize(knots);
  const double R = static_cast<double>(samples);
  for (int k = 0; k < knots; ++k) {
    spread[k] = positionSpread(stats.covariance[static_cast<std::size_t>(k)], spec.positions);
    const double d2Mean = d2Sum[k] / R;
    const double d2Sd = std::sqrt(std::max(d2Squares[k] / R - d2Mean * d2Mean, 0.0));
    standardError[k] = spread[k] > 0.0 ? d2Sd / (2.0 * spread[k] * std::sqrt(R)) : 0.0;
  }
}

// The position spread per knot of the gPC propagation of `controls` under a rule, and the
// times of the system's setup and of the propagation with Jacobians.
struct Propagation {
  int nodes = 0;
  double setup = 0.0, seconds = 0.0;
  VectorXd spread;
  std::shared_ptr<ddp::GpcSystem> system;
};

Propagation propagate(const apps::ExperimentSpec& spec, const MatrixXd& controls) {
  Propagation p;
  const auto t0 = Clock::now();
  p.system = apps::makeGpcSystem(spec, apps::GermSet::OpenLoop);
  p.setup = since(t0);
  p.nodes = p.system->quadrature().size();
  const ddp::GpcDynamics f(p.system);
  auto data = f.createData();
  VectorXd X = p.system->initialCoefficients(spec.x0);
  p.spread.resize(controls.cols() + 1);
  p.spread[0] = positionSpread(p.system->covariance(X), spec.positions);
  const auto t1 = Clock::now();
  for (Eigen::Index k = 0; k < controls.cols(); ++k) {
    f.calc(*data, X, controls.col(k));
    f.calcDiff(*data, X, controls.col(k));
    X = data->xNext;
    p.spread[k + 1] = positionSpread(p.system->covariance(X), spec.positions);
  }
  p.seconds = since(t1);
  return p;
}

// |a / b - 1| at the last knot and the largest over knots 1..N (|a| where b is 0).
std::pair<double, double> relativeErrors(const VectorXd& a, const VectorXd& b) {
  double worst = 0.0, last = 0.0;
  for (Eigen::Index k = 1; k < a.size(); ++k) {
    last = b[k] > 0.0 ? std::abs(a[k] / b[k] - 1.0) : std::abs(a[k]);
    worst = std::max(worst, last);
  }
  return {last, worst};
}

int run(int argc, char** argv) {
  CLI::App app{"Tensor rule against sparse grids on a scenario: time and accuracy"};
  std::string config = std::string(GPCDDP_DATA_DIR) + "/wheeled_robot_uncertain_pose.json";
  std::string rulesText = "tensor:3,tensor:4,gauss:3,gauss:4,nested:3,nested:4";
  long samples = 200000;
  long seed = 1;
  bool solve = false, force = false;
  app.add_option("--config", config, "scenario file (JSON) of a built-in model")
      ->capture_default_str();
  app.add_option("--rules", rulesText,
                 "comma-separated tensor:Q (Q Gauss points per germ), nested:L (the sparse grid "
                 "of level L on Genz-Keister / Gauss-Patterson rules, as a scenario's smolyak; "
                 "also smolyak:L), gauss:L (on Gauss rules), clenshaw_curtis:L")
      ->capture_default_str();
  app.add_option("--samples", samples, "Monte Carlo realizations of the reference (1000..10^7)")
      ->check(apps::decimalIntegerCheck);
  app.add_option("--seed", seed, "random seed S >= 0")->check(apps::decimalIntegerCheck);
  app.add_flag("--solve", solve, "also solve each rule's own plan (time, iterations)");
  app.add_flag("--force", force,
               "run even where a rule's memory or time estimate is above its limit "
               "(docs/testing.md)");
  if (!apps::parseCommandLine(app, argc, argv)) return 0;
  if (samples < 1000 || samples > 10000000)
    throw apps::UsageError("--samples must be in 1000..10^7");
  if (seed < 0) throw apps::UsageError("--seed must be >= 0");
  const apps::Scenario scenario = apps::readScenario(config, "");
  const apps::ExperimentSpec& spec = scenario.spec;
  // The rules' variants are read from the same JSON (readScenario has checked it).
  nlohmann::json scenarioJson;
  {
    std::ifstream in(config);
    scenarioJson = nlohmann::json::parse(in);
  }
  // Every rule is checked (and its cost estimated) before anything runs.
  std::vector<Rule> rules;
  std::vector<apps::ExperimentSpec> variants;
  for (std::size_t start = 0; start <= rulesText.size();) {
    const std::size_t comma = std::min(rulesText.find(',', start), rulesText.size());
    rules.push_back(parseRule(rulesText.substr(start, comma - start)));
    variants.push_back(withRule(scenarioJson, rules.back()));
    // Propagating needs the planner's memory; solving (--solve) also its time per iteration.
    const double bytes = plannerMemory(variants.back());
    if (!force && bytes > apps::kMemoryLimitBytes)
      throw apps::UsageError(
          "--rules '" + rules.back().text + "': its gPC system needs about " +
          std::to_string(static_cast<long>(bytes / (1 << 20))) + " MiB, above the limit of " +
          std::to_string(static_cast<long>(apps::kMemoryLimitBytes / (1 << 20))) +
          " MiB; pass --force to run it anyway");
    if (solve) {
      try {
        apps::requireAffordable(variants.back(), 1, force, {"gpc_cddp"});
      } catch (const apps::UsageError& e) {
        throw apps::UsageError("--rules '" + rules.back().text + "' with --solve: " + e.what());
      }
    }
    start = comma + 1;
  }
  // The quadrature's own error: against the tensor rule of order + 4 points per germ (fewer,
  // down to order + 2, where that needs more than 2e5 nodes or, without --force, the memory
  // limit; none fits: no such column).
  int finePoints = 0;
  apps::ExperimentSpec fineSpec;
  for (int q = spec.degree + 4; q >= spec.degree + 2 && finePoints == 0; --q) {
    const int germs = static_cast<int>(spec.parameters.size() + spec.initialStates.size());
    if (std::pow(q, germs) > 2e5) continue;
    try {
      fineSpec = withRule(scenarioJson, Rule{"tensor:" + std::to_string(q), "tensor", q});
    } catch (const apps::UsageError&) {
      continue;  // its nodes leave a parameter's domain
    }
    if (force || plannerMemory(fineSpec) <= apps::kMemoryLimitBytes) finePoints = q;
  }
  // The nested rules are computed once per process: not in the first grid's setup time.
  uq::genzKeister(0);
  uq::gaussPatterson(0);

  // The reference controls: the plan under the scenario's own rule.
  const auto system = apps::makeGpcSystem(spec, apps::GermSet::OpenLoop);
  apps::GpcPlanner planner(spec, system, spec.horizon, spec.openLoopSolver,
                           static_cast<std::uint64_t>(seed));
  const ddp::SolverResult& plan = planner.solve(system->initialCoefficients(spec.x0),
                                                apps::initialControls(spec, spec.horizon));
  const MatrixXd controls = plan.controls;
  VectorXd reference, standardError;
  monteCarloSpread(spec, controls, samples, static_cast<std::uint64_t>(seed), reference,
                   standardError);
  const int N = spec.horizon;
  std::printf(
      "%s: %d germs, order %d; the plan of its own rule (%s): %s after %d iterations\n"
      "Monte Carlo (%ld realizations): position spread sqrt(trace Sigma) at knot %d = %.5f m "
      "(standard error %.1e m)\n\n",
      config.c_str(), system->germDimension(), spec.degree,
      system->quadrature().description().c_str(), ddp::toString(plan.status).c_str(),
      plan.iterations, samples, N, reference[N], standardError[N]);
  Propagation tensorReference;
  if (finePoints > 0) tensorReference = propagate(fineSpec, controls);
  const std::string fineName =
      finePoints > 0 ? "tensor:" + std::to_string(finePoints) : std::string("a fine tensor rule");
  std::printf(
      "| rule | nodes | sum \\|w\\| | setup [ms] | propagation [ms] | vs Monte Carlo: knot %d | "
      "largest | vs %s: knot %d | largest |%s\n|---|---|---|---|---|---|---|---|---|%s\n",
      N, fineName.c_str(), N, solve ? " own plan [s] | iterations | status |" : "",
      solve ? "---|---|---|" : "");
  for (std::size_t r = 0; r < rules.size(); ++r) {
    const Rule& rule = rules[r];
    const apps::ExperimentSpec& variant = variants[r];
    const Propagation p = propagate(variant, controls);
    const auto [last, worst] = relativeErrors(p.spread, reference);
    std::printf("| %s | %d | %.1f | %.1f | %.1f | %.2e | %.2e |", rule.text.c_str(), p.nodes,
                p.system->quadrature().weights().cwiseAbs().sum(), 1e3 * p.setup, 1e3 * p.seconds,
                last, worst);
    if (finePoints > 0) {
      const auto [lastQ, worstQ] = relativeErrors(p.spread, tensorReference.spread);
      std::printf(" %.1e | %.1e |", lastQ, worstQ);
    } else {
      std::printf(" - | - |");  // no tensor rule fits the memory limit
    }
    const auto& sys = p.system;
    if (solve) {
      apps::GpcPlanner own(variant, sys, spec.horizon, spec.openLoopSolver,
                           static_cast<std::uint64_t>(seed));
      const auto t2 = Clock::now();
      const ddp::SolverResult& r =
          own.solve(sys->initialCoefficients(spec.x0), apps::initialControls(spec, spec.horizon));
      std::printf(" %.2f | %d | %s |", since(t2), r.iterations, ddp::toString(r.status).c_str());
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  std::printf(
      "\nerrors: |sqrt(trace Sigma_pos) / reference - 1|; against Monte Carlo they include the "
      "truncation to order %d (Monte Carlo's relative standard error at knot %d: %.1e), against "
      "%s only the quadrature's%s\n",
      spec.degree, N, standardError[N] / reference[N], fineName.c_str(),
      finePoints > 0 ? "" : " (none of order + 2 .. order + 4 points fits the memory limit)");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return gpcddp::apps::runGuarded("quadrature_comparison", [&] { return run(argc, argv); });
}
