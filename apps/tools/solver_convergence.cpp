// solver_convergence: does the open-loop gPC CDDP plan of a scenario converge, and to the same
// solution, from different starts? Solves the scenario's full-horizon problem (N, the
// open-loop solver settings) from
//   initial  the scenario's initial_control (0 in both scenarios),
//   hover    the hover forces m g / 4 (quadrotor only),
//   and --perturbations random relative perturbations of each of them per --sizes eps:
//   u = u0 + eps s xi, xi ~ N(0, 1) per entry, s = |u0| where u0 != 0 and the control box's
//   half-width (1 where unbounded) where u0 = 0, then clamped into the box,
// and prints one line per solve and a summary per start and size: how many ended Converged and
// the largest relative cost difference to the unperturbed start's cost.
//
//   solver_convergence --config data/quadrotor.json [--perturbations 20] [--sizes 1e-6,1e-2]
//                      [--seed 1] [--start initial|hover] [--trace] [--gauss-newton]

#include <CLI/CLI.hpp>
#include <algorithm>
#include <boost/random/normal_distribution.hpp>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gpcddp/apps/gpc_planner.hpp"
#include "gpcddp/apps/mpc_controllers.hpp"
#include "gpcddp/apps/scenario.hpp"
#include "gpcddp/apps/usage_error.hpp"
#include "gpcddp/ddp/models/quadrotor.hpp"
#include "gpcddp/montecarlo/random_stream.hpp"

namespace {

using namespace gpcddp;
using Eigen::MatrixXd;

struct Start {
  std::string name;
  MatrixXd controls;
};

MatrixXd perturbed(const MatrixXd& u0, const apps::ExperimentSpec& spec, double eps,
                   std::uint64_t seed, int index) {
  montecarlo::RandomStream stream(seed, static_cast<std::uint64_t>(index),
                                  montecarlo::StreamPurpose::Perturbations);
  boost::random::normal_distribution<double> n01;
  MatrixXd u = u0;
  for (Eigen::Index k = 0; k < u.cols(); ++k)
    for (Eigen::Index i = 0; i < u.rows(); ++i) {
      const double half = 0.5 * (spec.controlUpper[i] - spec.controlLower[i]);
      const double scale = u0(i, k) != 0.0 ? std::abs(u0(i, k)) : std::isfinite(half) ? half : 1.0;
      u(i, k) = std::clamp(u0(i, k) + eps * scale * n01(stream), spec.controlLower[i],
                           spec.controlUpper[i]);
    }
  return u;
}

int run(int argc, char** argv) {
  CLI::App app{"Convergence of the open-loop gPC CDDP plan from perturbed starts"};
  std::string config;
  int perturbations = 20;
  std::string sizes = "1e-6,1e-2";
  long long seed = 1;
  bool trace = false, gaussNewton = false;
  std::string only;
  app.add_option("--config", config, "scenario file (JSON)")->required();
  app.add_option("--perturbations", perturbations, "perturbed starts per start and size (>= 0)")
      ->capture_default_str()
      ->check(gpcddp::apps::integerInRange(0, 1000000));
  app.add_option("--sizes", sizes, "comma-separated relative sizes eps > 0")->capture_default_str();
  app.add_option("--seed", seed, "seed of the perturbations (>= 0)")
      ->capture_default_str()
      ->check(gpcddp::apps::integerInRange(0, 9223372036854775807LL));
  app.add_option("--start", only,
                 "run only this start (initial or hover); the perturbations stay those of the "
                 "full study")
      ->check(CLI::IsMember({"initial", "hover"}));
  app.add_flag("--trace", trace, "print every iteration of every solve");
  app.add_flag("--gauss-newton", gaussNewton,
               "expand the dynamics to first order only (iLQR), for comparison");
  if (!apps::parseCommandLine(app, argc, argv)) return 0;
  if (perturbations < 0) throw apps::UsageError("--perturbations must be >= 0");
  if (seed < 0) throw apps::UsageError("--seed must be >= 0");
  std::vector<double> eps;
  for (std::size_t start = 0; start <= sizes.size();) {
    const std::size_t comma = std::min(sizes.find(',', start), sizes.size());
    const std::string item = sizes.substr(start, comma - start);
    // from_chars: decimal or scientific only (no hex, no locale), and the whole item.
    double value = 0.0;
    const auto [end, error] = std::from_chars(item.data(), item.data() + item.size(), value);
    if (item.empty() || error != std::errc() || end != item.data() + item.size() ||
        !(value > 0.0) || !std::isfinite(value))
      throw apps::UsageError("--sizes: '" + item + "' is not a number > 0");
    eps.push_back(value);
    start = comma + 1;
  }
  const apps::Scenario scenario = apps::readScenario(config, "");
  apps::ExperimentSpec spec = scenario.spec;
  if (gaussNewton) spec.openLoopSolver.secondOrderDynamics = false;
  const auto system = apps::makeGpcSystem(spec, apps::GermSet::OpenLoop);
  apps::GpcPlanner planner(spec, system, spec.horizon, spec.openLoopSolver, scenario.seed);
  const Eigen::VectorXd X0 = system->initialCoefficients(spec.x0);

  std::vector<Start> starts = {{"initial", apps::initialControls(spec, spec.horizon)}};
  if (spec.modelName == "quadrotor")
    starts.push_back({"hover", MatrixXd::Constant(spec.model->controlSize(), spec.horizon,
                                                  ddp::Quadrotor::hoverForce())});
  else if (only == "hover")
    throw apps::UsageError("--start hover: only the quadrotor has a hover start");
  std::printf("%-8s %-9s %-18s %6s %5s %14s %10s %10s %8s\n", "start", "size", "status", "iter",
              "outer", "cost", "rel.stat", "violation", "time[s]");
  auto line = [](const std::string& start, const std::string& size, const ddp::SolverResult& r) {
    std::printf("%-8s %-9s %-18s %6d %5d %14.8g %10.2e %10.2e %8.3f\n", start.c_str(), size.c_str(),
                ddp::toString(r.status).c_str(), r.iterations, r.outerIterations, r.cost,
                r.relativeStationarity, r.maxViolation, r.wallTime);
  };
  if (trace)
    planner.solver().setCallback([](const ddp::IterationInfo& i) {
      std::printf(
          "  it %4d outer %2d merit %.10g cost %.10g viol %.2e stat %.2e reg %.1e "
          "step %.3g\n",
          i.iteration, i.outerIteration, i.merit, i.cost, i.maxViolation, i.stationarity,
          i.regularization, i.stepSize);
    });
  int failures = 0;
  int index = 0;
  for (const Start& s : starts) {
    if (!only.empty() && s.name != only) {
      index += perturbations * static_cast<int>(eps.size());
      continue;
    }
    const ddp::SolverResult reference = planner.solve(X0, s.controls);
    line(s.name, "0", reference);
    for (double e : eps) {
      int converged = 0;
      double worst = 0.0;
      char label[32];
      std::snprintf(label, sizeof label, "%g", e);
      for (int i = 0; i < perturbations; ++i) {
        const ddp::SolverResult& r = planner.solve(
            X0, perturbed(s.controls, spec, e, static_cast<std::uint64_t>(seed), index++));
        line(s.name, label, r);
        if (r.status == ddp::SolverStatus::Converged) ++converged;
        worst = std::max(worst, std::abs(r.cost - reference.cost) / std::abs(reference.cost));
      }
      std::printf("summary %s %s: %d of %d converged, largest relative cost difference %.2e\n",
                  s.name.c_str(), label, converged, perturbations, worst);
      failures += perturbations - converged;
    }
    if (reference.status != ddp::SolverStatus::Converged) ++failures;
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return gpcddp::apps::runGuarded("solver_convergence", [&] { return run(argc, argv); });
}
