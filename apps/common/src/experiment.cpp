#include "gpcddp/apps/experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

#include "gpcddp/apps/gpc_planner.hpp"
#include "gpcddp/apps/progress_bar.hpp"
#include "gpcddp/montecarlo/clopper_pearson.hpp"
#include "gpcddp/montecarlo/monte_carlo_scaling.hpp"
#include "gpcddp/montecarlo/running_median.hpp"
#include "gpcddp/montecarlo/validation_accumulator.hpp"

namespace gpcddp::apps {
namespace {

// The plan's s(p) estimator, re-run at the plan's states with its interval, and the Gaussian
// reference chi2inv(p, rank) beside it.
void recordScalingReference(OpenLoopPlan& plan, const apps::GpcPlanner& planner,
                            const apps::ExperimentSpec& spec, const ddp::GpcSystem& system) {
  const Eigen::Index knots = plan.states.cols();
  plan.scalingInterval.resize(knots, 2);
  plan.scalingGaussian.resize(knots);
  auto* monteCarlo = dynamic_cast<montecarlo::MonteCarloScaling*>(planner.scaling().get());
  const int dim = static_cast<int>(spec.positions.size());
  for (Eigen::Index k = 0; k < knots; ++k) {
    if (monteCarlo) {
      const montecarlo::ScalingEstimate e =
          monteCarlo->estimate(system, spec.positions, plan.states.col(k), spec.probability);
      plan.scalingInterval.row(k) << e.quantile.lower, e.quantile.upper;
      plan.scalingGaussian[k] = e.gaussian;
      // No spread (knot 0): no region, s = 0 as its interval; the relaxed refresh leaves the
      // remainder of a geometric decay there (1e-12 and below), which scales nothing.
      if (e.rank == 0) plan.scaling[k] = 0.0;
    } else {
      plan.scalingInterval.row(k).setConstant(plan.scaling[k]);
      plan.scalingGaussian[k] = ddp::GaussianScaling::chiSquareQuantile(spec.probability, dim);
    }
  }
}

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

montecarlo::ObstacleSet obstacleSet(const apps::ExperimentSpec& spec) {
  montecarlo::ObstacleSet set;
  set.positions = spec.positions;
  for (const auto& o : spec.obstacles) {
    set.centers.push_back(o.center);
    set.radii.push_back(o.radius);
  }
  return set;
}

bool reachedGoal(const montecarlo::Realization& r, const apps::ExperimentSpec& spec) {
  double err2 = 0.0;
  for (int a : spec.positions) {
    const double e = r.states(a, r.states.cols() - 1) - spec.goal[a];
    err2 += e * e;
  }
  return std::sqrt(err2) <= spec.goalTolerance;
}

}  // namespace

const std::vector<std::string>& allMethods() {
  static const std::vector<std::string> methods = {"gpc_cddp", "gpc_mpc_cddp", "mpc_cddp"};
  return methods;
}

ExperimentResult runExperiment(const Scenario& scenario, const std::vector<std::string>& methods,
                               int realizations, std::uint64_t seed, bool progress,
                               const std::atomic<int>* stop, RealizationSink* sink,
                               montecarlo::RealizationScheduler* scheduler) {
  montecarlo::LocalScheduler local(kRealizationChunk);
  if (!scheduler) scheduler = &local;
  const bool owner = scheduler->ownsResults();
  const auto start = Clock::now();
  const apps::ExperimentSpec& spec = scenario.spec;
  ExperimentResult out;
  out.scenario = scenario;
  out.realizations = realizations;
  out.seed = seed;
  out.system = apps::makeGpcSystem(spec, apps::GermSet::OpenLoop);
  const montecarlo::SimulationSetup setup{spec.model, spec.parameters, spec.x0, spec.horizon,
                                          spec.initialStates};
  const int knots = spec.horizon + 1;

  // Simulates the realizations of one method chunk by chunk; `adjust` (optional) edits each
  // realization before it enters the statistics and the sink.
  auto runMethod = [&](MethodOutcome& m, const montecarlo::Policy& policy,
                       const montecarlo::Prediction* prediction,
                       const std::function<void(montecarlo::Realization&)>& adjust) {
    std::unique_ptr<ProgressBar> bar;
    if (progress && owner) bar = std::make_unique<ProgressBar>(m.name, realizations);
    auto tick = [&] {
      if (stop && stop->load() != 0) throw Interrupted("interrupted");  // unwinds the TBB loop
      if (bar) bar->advance();
    };
    montecarlo::ValidationAccumulator statistics(spec.model->stateSize(), knots, obstacleSet(spec),
                                                 prediction);
    montecarlo::RunningMedian solveTimes;
    int reached = 0, finite = 0;
    if (sink && owner) sink->beginMethod(m.name);
    Eigen::MatrixXd collisions;
    Eigen::VectorXd row(knots);
    auto simulate = [&](int first, int count) {
      return montecarlo::simulateRange(setup, policy, first, count, seed, true, tick);
    };
    auto consume = [&](int first, std::vector<montecarlo::Realization>& chunk) {
      const int count = static_cast<int>(chunk.size());
      collisions.resize(count, knots);
      for (int i = 0; i < count; ++i) {
        montecarlo::Realization& r = chunk[static_cast<std::size_t>(i)];
        if (adjust) adjust(r);
        statistics.add(r, row);
        collisions.row(i) = row.transpose();
        if (r.status == montecarlo::RealizationStatus::SolverIssue) ++m.solverIssueRealizations;
        if (!m.hasPlan) {
          for (Eigen::Index k = 0; k < r.cycleOutcome.size(); ++k) {
            const int code = r.cycleOutcome[k];
            if (code >= 0 && code < static_cast<int>(m.cycleOutcomes.size()))
              ++m.cycleOutcomes[code];
          }
          m.longestFallbackRun =
              std::max(m.longestFallbackRun, mpc::longestFallbackRun(r.cycleOutcome));
        }
        if (r.status == montecarlo::RealizationStatus::NonFiniteState) {
          ++m.nonFiniteRealizations;
          continue;
        }
        ++finite;
        if (reachedGoal(r, spec)) ++reached;
        if (m.hasPlan)
          solveTimes.add(r.solveTime[0]);
        else
          for (Eigen::Index k = 0; k < r.solveTime.size(); ++k) solveTimes.add(r.solveTime[k]);
      }
      if (sink) sink->append(m.name, first, chunk, collisions);
    };
    try {
      scheduler->run(realizations, simulate, consume, [&](int n) {
        if (bar) bar->advance(n);
      });
    } catch (const montecarlo::StoppedByRank& e) {
      throw Interrupted(e.what());  // another MPI rank was stopped: as a signal here
    }
    if (bar) bar->finish();
    m.statistics = statistics.statistics();
    m.problemRealizations = m.solverIssueRealizations + m.nonFiniteRealizations;
    m.reachRate = finite > 0 ? static_cast<double>(reached) / finite : 0.0;
    m.medianSolveTime = solveTimes.median();
    m.medianExact = solveTimes.exact();
    m.maxSolveTime = solveTimes.max();
  };

  for (const std::string& name : methods) {
    const auto methodStart = Clock::now();
    MethodOutcome m;
    m.name = name;
    if (name == "gpc_cddp") {
      // One full-horizon gPC CDDP plan, applied open loop to every realization.
      apps::GpcPlanner planner(spec, out.system, spec.horizon, spec.openLoopSolver, seed);
      // A stop signal ends the plan's solve too (it can take a minute), between iterations.
      planner.solver().setCallback([stop](const ddp::IterationInfo&) {
        if (stop && stop->load() != 0) throw Interrupted("interrupted");
      });
      const ddp::SolverResult& r = planner.solve(out.system->initialCoefficients(spec.x0),
                                                 apps::initialControls(spec, spec.horizon));
      m.hasPlan = true;
      m.plan.controls = r.controls;
      m.plan.states = r.states;
      m.plan.solveTime = r.wallTime;
      m.plan.iterations = r.iterations;
      m.plan.outerIterations = r.outerIterations;
      m.plan.relativeStationarity = r.relativeStationarity;
      m.plan.status = ddp::toString(r.status);
      m.plan.maxViolation = r.maxViolation;
      m.plan.scaling = spec.obstacles.empty() ? Eigen::VectorXd::Zero(spec.horizon + 1)
                                              : planner.constraints()->scalingPerKnot();
      recordScalingReference(m.plan, planner, spec, *out.system);
      const bool planOk = r.status == ddp::SolverStatus::Converged;
      montecarlo::Prediction prediction;
      for (Eigen::Index k = 0; k < r.states.cols(); ++k) {
        prediction.mean.push_back(out.system->mean(r.states.col(k)));
        prediction.covariance.push_back(out.system->covariance(r.states.col(k)));
      }
      prediction.scaling = m.plan.scaling;
      if (spec.scaling == apps::ScalingSource::MonteCarlo)
        prediction.varianceFloor = spec.scalingOptions.varianceFloor;
      const double planTime = m.plan.solveTime;
      runMethod(m, montecarlo::OpenLoopPolicy(r.controls), &prediction,
                [&](montecarlo::Realization& real) {
                  real.solveTime.setZero();
                  real.solveTime[0] = planTime;
                  if (!planOk && real.status == montecarlo::RealizationStatus::Ok)
                    real.status = montecarlo::RealizationStatus::SolverIssue;
                });
    } else if (name == "gpc_mpc_cddp") {
      const apps::GpcMpcPolicy policy(spec, seed, &m.cycles);  // realization 0 records its cycles
      runMethod(m, policy, nullptr, {});
    } else if (name == "mpc_cddp") {
      const apps::DeterministicMpcPolicy policy(spec, seed);
      runMethod(m, policy, nullptr, {});
    } else {
      throw UsageError("--method '" + name +
                       "' is unknown: allowed all, gpc_cddp, gpc_mpc_cddp, mpc_cddp");
    }
    m.totalTime = since(methodStart);
    out.methods.push_back(std::move(m));
  }
  out.totalTime = since(start);
  return out;
}

namespace {
// Where the open-loop plan's gPC prediction is not to be trusted: its p-region covers fewer
// than p of the realizations, with 95 % confidence. (The truncation indicator is recorded, not
// warned on: a coordinate whose linear terms vanish, such as the robot's lateral position early
// on, has a large degree-r share while the expansion is accurate.)
// "3-11, 20": runs of consecutive knots.
std::string knotRanges(const std::vector<int>& knots) {
  std::string out;
  for (std::size_t i = 0; i < knots.size();) {
    std::size_t j = i;
    while (j + 1 < knots.size() && knots[j + 1] == knots[j] + 1) ++j;
    if (!out.empty()) out += ", ";
    out += std::to_string(knots[i]);
    if (j > i) {
      out += '-';
      out += std::to_string(knots[j]);
    }
    i = j + 1;
  }
  return out;
}

std::string validityWarnings(const ExperimentResult& res) {
  std::ostringstream s;
  const apps::ExperimentSpec& spec = res.scenario.spec;
  for (const auto& m : res.methods) {
    if (!m.hasPlan) continue;
    // Its realizations count as issues (status 1); say why once, with the solver's numbers.
    if (m.plan.status != ddp::toString(ddp::SolverStatus::Converged)) {
      char line[256];
      std::snprintf(line, sizeof line,
                    "warning: %s: the open-loop plan did not converge (%s after %d iterations, "
                    "max violation %.2e, relative stationarity %.2e)\n",
                    m.name.c_str(), m.plan.status.c_str(), m.plan.iterations, m.plan.maxViolation,
                    m.plan.relativeStationarity);
      s << line;
    }
    const Eigen::MatrixXd ci = coverageInterval(m);
    const int from = coverageTooNarrowFrom(ci, spec.probability);
    if (from >= 0) {
      char line[256];
      std::snprintf(line, sizeof line,
                    "warning: %s: gPC prediction too narrow from knot %d: its p-region holds %.3f "
                    "[%.3f, %.3f] of the realizations there, p = %.3g\n",
                    m.name.c_str(), from, m.statistics.coverage[from], ci(from, 0), ci(from, 1),
                    spec.probability);
      s << line;
    }
    // Knots before that (or without it) where the bound dips below p: said too, more softly
    // (with R realizations and N + 1 knots one such dip is expected now and then by chance).
    std::vector<int> below = coverageBelow(ci, spec.probability);
    if (from >= 0) below.erase(std::find(below.begin(), below.end(), from), below.end());
    if (!below.empty()) {
      int lowest = below.front();
      for (int k : below)
        if (m.statistics.coverage[k] < m.statistics.coverage[lowest]) lowest = k;
      s << "warning: " << m.name << ": gPC prediction too narrow at knots " << knotRanges(below)
        << " (the upper bound of the coverage's 95 % interval below p = " << spec.probability
        << "; lowest ";
      char numbers[96];
      std::snprintf(numbers, sizeof numbers, "%.3f [%.3f, %.3f] at knot %d)\n",
                    m.statistics.coverage[lowest], ci(lowest, 0), ci(lowest, 1), lowest);
      s << numbers;
    }
  }
  return s.str();
}
}  // namespace

Eigen::MatrixXd coverageInterval(const MethodOutcome& method) {
  const Eigen::VectorXd& c = method.statistics.coverage;
  const long n = method.statistics.finiteRealizations;
  if (n == 0) return Eigen::MatrixXd(0, 2);  // no coverage to bound (c is 0 / 0 there)
  Eigen::MatrixXd ci(c.size(), 2);
  for (Eigen::Index k = 0; k < c.size(); ++k) {
    const auto inside = static_cast<long>(std::llround(c[k] * static_cast<double>(n)));
    const montecarlo::ProportionInterval i = montecarlo::clopperPearson(inside, n);
    ci(k, 0) = i.lower;
    ci(k, 1) = i.upper;
  }
  return ci;
}

int coverageTooNarrowFrom(const Eigen::MatrixXd& ci, double probability) {
  int from = -1;
  for (Eigen::Index k = ci.rows() - 1; k >= 0 && ci(k, 1) < probability; --k)
    from = static_cast<int>(k);
  return from;
}

std::vector<int> coverageBelow(const Eigen::MatrixXd& ci, double probability) {
  std::vector<int> knots;
  for (Eigen::Index k = 0; k < ci.rows(); ++k)
    if (ci(k, 1) < probability) knots.push_back(static_cast<int>(k));
  return knots;
}

Eigen::MatrixXd truncationIndicator(const ddp::GpcSystem& system, const Eigen::MatrixXd& states) {
  const int n = system.stateSize(), K1 = system.terms();
  const uq::MultiIndexSet& indices = system.basis().multiIndices();
  const int r = system.basis().degree();
  const Eigen::VectorXd& gamma = system.basis().norms();
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(states.cols(), n);
  for (Eigen::Index k = 0; k < states.cols(); ++k)
    for (int i = 0; i < n; ++i) {
      double all = 0.0, top = 0.0;
      for (int j = 1; j < K1; ++j) {
        const double c = states(system.index(i, j), k), v = c * c * gamma[j];
        all += v;
        if (indices.indices().row(j).sum() == r) top += v;
      }
      const double mean = std::abs(states(system.index(i, 0), k));
      // No variance, or only rounding's (GpcSystem::kRoundingSpread): no truncation to measure.
      out(k, i) = ddp::GpcSystem::isRoundingSpread(all, mean) ? 0.0 : top / all;
    }
  return out;
}

std::string summaryTable(const ExperimentResult& res) {
  std::ostringstream s;
  char line[512];
  std::snprintf(line, sizeof line, "%-14s %8s %10s %24s %12s %12s %9s %9s %9s %8s\n", "method",
                "reach", "max knot", "collision prob [95% CI]", "solve med", "solve max",
                "fallback", "longest", "total", "issues");
  s << line;
  std::snprintf(line, sizeof line, "%-14s %8s %10s %24s %12s %12s %9s %9s %9s %8s\n", "", "rate",
                "coll. rate", "(trajectory)", "[ms]", "[ms]", "cycles", "fallback", "[s]", "");
  s << line;
  for (const auto& m : res.methods) {
    const auto& c = m.statistics.collisionProbability;
    char ci[64];
    std::snprintf(ci, sizeof ci, "%.3f [%.3f, %.3f]", c.estimate, c.lower, c.upper);
    // Receding horizon: the share of cycles that did not apply their own solve's plan
    // (outcomes previous_plan, safe_control, least_violation), so a stalling setup is visible.
    char fallback[32] = "-", longest[32] = "-";
    if (!m.hasPlan) {
      std::snprintf(longest, sizeof longest, "%d", m.longestFallbackRun);
      long cycles = 0;
      for (long c : m.cycleOutcomes) cycles += c;
      if (cycles > 0)
        std::snprintf(fallback, sizeof fallback, "%.3f", mpc::fallbackShare(m.cycleOutcomes));
    }
    std::snprintf(
        line, sizeof line, "%-14s %8.3f %10.3f %24s %12.3f %12.3f %9s %9s %9.2f %8d\n",
        m.name.c_str(), m.reachRate,
        m.statistics.knotCollisionRate.size() ? m.statistics.knotCollisionRate.maxCoeff() : 0.0, ci,
        1e3 * m.medianSolveTime, 1e3 * m.maxSolveTime, fallback, longest, m.totalTime,
        m.problemRealizations);
    s << line;
  }
  std::snprintf(line, sizeof line, "realizations %d, seed %llu, total %.2f s\n", res.realizations,
                static_cast<unsigned long long>(res.seed), res.totalTime);
  s << line;
  s << validityWarnings(res);
  return s.str();
}

}  // namespace gpcddp::apps
