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
// A rule is tensor:Q (Q Gauss points per germ), smolyak:L (Gauss rules) or nested:L (Genz-Keister
// for normal germs, Clenshaw-Curtis for uniform ones).
//
//   quadrature_comparison [--config data/wheeled_robot_uncertain_pose.json]
//       [--rules tensor:3,tensor:4,smolyak:3,smolyak:4,nested:3,nested:4] [--samples 200000]
//       [--seed 1] [--solve]

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gpcddp/apps/gpc_planner.hpp"
#include "gpcddp/apps/mpc_controllers.hpp"
#include "gpcddp/apps/scenario.hpp"
#include "gpcddp/apps/usage_error.hpp"
#include "gpcddp/ddp/gpc/gpc_dynamics.hpp"
#include "gpcddp/montecarlo/sample_validation.hpp"

namespace {

using namespace gpcddp;
using Clock = std::chrono::steady_clock;
using Eigen::MatrixXd;
using Eigen::VectorXd;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Rule {
  std::string text;
  ddp::QuadratureKind kind;
  int value;  // points (tensor) or level (smolyak)
  bool nested;
};

Rule parseRule(const std::string& text, int degree) {
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  int value = 0;
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no number");
    std::size_t used = 0;
    value = std::stoi(text.substr(colon + 1), &used);
    if (used != text.size() - colon - 1) throw std::invalid_argument("trailing text");
  } catch (const std::exception&) {
    throw apps::UsageError("--rules: '" + text +
                           "' is not tensor:Q, smolyak:L or nested:L with a whole number");
  }
  if (kind == "tensor") {
    if (value <= degree || value > 12)
      throw apps::UsageError("--rules: '" + text + "': Q must be in order + 1 = " +
                             std::to_string(degree + 1) + " .. 12");
    return {text, ddp::QuadratureKind::Tensor, value, false};
  }
  if (kind == "smolyak" || kind == "nested") {
    if (value <= degree || value > 12)
      throw apps::UsageError("--rules: '" + text + "': L must be in order + 1 = " +
                             std::to_string(degree + 1) + " .. 12");
    return {text, ddp::QuadratureKind::Smolyak, value, kind == "nested"};
  }
  throw apps::UsageError("--rules: '" + text +
                         "' is unknown: allowed tensor:Q, smolyak:L, nested:L");
}

apps::ExperimentSpec withRule(apps::ExperimentSpec spec, const Rule& rule) {
  spec.quadratureRule = rule.kind;
  const std::size_t germs = spec.parameters.size() + spec.initialStates.size();
  if (rule.kind == ddp::QuadratureKind::Tensor) {
    spec.quadraturePoints.assign(germs, rule.value);
    spec.sparseLevel = 0;
  } else {
    spec.sparseLevel = rule.value;
    spec.sparseSequence = rule.nested ? uq::SparseSequence::Nested : uq::SparseSequence::Gauss;
    const auto sequence = spec.sparseSequence;
    spec.quadraturePoints.clear();
    for (const auto& v : spec.parameters)
      spec.quadraturePoints.push_back(uq::sparseRulePoints(v.family(), rule.value, sequence));
    for (const auto& x : spec.initialStates)
      spec.quadraturePoints.push_back(
          uq::sparseRulePoints(x.variable.family(), rule.value, sequence));
  }
  return spec;
}

// sqrt(trace) of the position covariance per knot.
double positionSpread(const MatrixXd& cov, const std::vector<int>& positions) {
  double t = 0.0;
  for (int a : positions) t += cov(a, a);
  return std::sqrt(std::max(t, 0.0));
}

// The true model's position spread per knot under open-loop controls, from `samples`
// realizations (chunk by chunk: bounded memory), with its standard error by the delta method:
// se(sqrt(T)) ~ sd(|z - c|^2) / (2 sqrt(T) sqrt(R)), z the position, c the first chunk's mean
// (a fixed centre that also keeps the shifted sums' rounding small).
void monteCarloSpread(const apps::ExperimentSpec& spec, const MatrixXd& controls, long samples,
                      std::uint64_t seed, VectorXd& spread, VectorXd& standardError) {
  const int knots = spec.horizon + 1, n = spec.model->stateSize();
  const montecarlo::SimulationSetup setup{spec.model, spec.parameters, spec.x0, spec.horizon,
                                          spec.initialStates};
  const montecarlo::OpenLoopPolicy policy(controls);
  std::vector<VectorXd> sum(knots, VectorXd::Zero(n));
  std::vector<MatrixXd> outer(knots, MatrixXd::Zero(n, n));
  VectorXd d2Sum = VectorXd::Zero(knots), d2Squares = VectorXd::Zero(knots);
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
    for (const auto& r : reals)
      for (int k = 0; k < knots; ++k) {
        const VectorXd z = r.states.col(k) - centre.col(k);
        sum[k] += z;
        outer[k] += z * z.transpose();
        double d2 = 0.0;
        for (int a : spec.positions) d2 += z[a] * z[a];
        d2Sum[k] += d2;
        d2Squares[k] += d2 * d2;
      }
  }
  spread.resize(knots);
  standardError.resize(knots);
  const double R = static_cast<double>(samples);
  for (int k = 0; k < knots; ++k) {
    const VectorXd mean = sum[k] / R;
    const MatrixXd cov = (outer[k] - R * mean * mean.transpose()) / (R - 1);
    spread[k] = positionSpread(cov, spec.positions);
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
  std::string rulesText = "tensor:3,tensor:4,smolyak:3,smolyak:4,nested:3,nested:4";
  long samples = 200000;
  long seed = 1;
  bool solve = false;
  app.add_option("--config", config, "scenario file (JSON)");
  app.add_option("--rules", rulesText, "comma-separated tensor:Q, smolyak:L, nested:L");
  app.add_option("--samples", samples, "Monte Carlo realizations of the reference (1000..10^7)")
      ->check(apps::decimalIntegerCheck);
  app.add_option("--seed", seed, "random seed S >= 0")->check(apps::decimalIntegerCheck);
  app.add_flag("--solve", solve, "also solve each rule's own plan (time, iterations)");
  if (!apps::parseCommandLine(app, argc, argv)) return 0;
  if (samples < 1000 || samples > 10000000)
    throw apps::UsageError("--samples must be in 1000..10^7");
  if (seed < 0) throw apps::UsageError("--seed must be >= 0");
  const apps::Scenario scenario = apps::readScenario(config, "");
  const apps::ExperimentSpec& spec = scenario.spec;
  std::vector<Rule> rules;
  for (std::size_t start = 0; start <= rulesText.size();) {
    const std::size_t comma = std::min(rulesText.find(',', start), rulesText.size());
    rules.push_back(parseRule(rulesText.substr(start, comma - start), spec.degree));
    start = comma + 1;
  }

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
  // The quadrature's own error: against the tensor rule of order + 4 points per germ (fewer,
  // down to order + 2, where that would exceed 2e5 nodes).
  const int germs = system->germDimension();
  int finePoints = spec.degree + 4;
  while (finePoints > spec.degree + 2 && std::pow(finePoints, germs) > 2e5) --finePoints;
  const Rule fine{"tensor:" + std::to_string(finePoints), ddp::QuadratureKind::Tensor, finePoints,
                  false};
  const Propagation tensorReference = propagate(withRule(spec, fine), controls);
  std::printf(
      "| rule | nodes | sum \\|w\\| | setup [ms] | propagation [ms] | vs Monte Carlo: knot %d | "
      "largest | vs "
      "tensor:%d: knot %d | largest |%s\n|---|---|---|---|---|---|---|---|---|%s\n",
      N, finePoints, N, solve ? " own plan [s] | iterations | status |" : "",
      solve ? "---|---|---|" : "");
  for (const Rule& rule : rules) {
    const apps::ExperimentSpec variant = withRule(spec, rule);
    const Propagation p = propagate(variant, controls);
    const auto [last, worst] = relativeErrors(p.spread, reference);
    const auto [lastQ, worstQ] = relativeErrors(p.spread, tensorReference.spread);
    std::printf("| %s | %d | %.1f | %.1f | %.1f | %.2e | %.2e | %.1e | %.1e |", rule.text.c_str(),
                p.nodes, p.system->quadrature().weights().cwiseAbs().sum(), 1e3 * p.setup,
                1e3 * p.seconds, last, worst, lastQ, worstQ);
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
      "the tensor rule of %d points per germ only the quadrature's\n",
      spec.degree, N, standardError[N] / reference[N], finePoints);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return gpcddp::apps::runGuarded("quadrature_comparison", [&] { return run(argc, argv); });
}
