#include "gpcddp/apps/experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>

#include "gpcddp/apps/progress_bar.hpp"
#include "gpcddp/io/h5_writer.hpp"
#include "gpcddp/mpc/gpc_planner.hpp"

namespace gpcddp::apps {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  double m = *mid;
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), mid));
  return m;
}

montecarlo::ObstacleSet obstacleSet(const mpc::ExperimentSpec& spec) {
  montecarlo::ObstacleSet set;
  set.positions = spec.positions;
  for (const auto& o : spec.obstacles) {
    set.centers.push_back(o.center);
    set.radii.push_back(o.radius);
  }
  return set;
}

void summarize(MethodOutcome& m, const mpc::ExperimentSpec& spec,
               const montecarlo::Prediction* prediction) {
  m.statistics = montecarlo::validate(m.realizations, obstacleSet(spec), prediction);
  int reached = 0, finite = 0;
  std::vector<double> times;
  for (const auto& r : m.realizations) {
    if (r.status != montecarlo::RealizationStatus::Ok) ++m.problemRealizations;
    if (r.status == montecarlo::RealizationStatus::NonFiniteState) continue;
    ++finite;
    double err2 = 0.0;
    for (int a : spec.positions) {
      const double e = r.states(a, r.states.cols() - 1) - spec.goal[a];
      err2 += e * e;
    }
    if (std::sqrt(err2) <= spec.goalTolerance) ++reached;
    if (m.hasPlan)
      times.push_back(r.solveTime[0]);
    else
      for (Eigen::Index k = 0; k < r.solveTime.size(); ++k) times.push_back(r.solveTime[k]);
  }
  m.reachRate = finite > 0 ? static_cast<double>(reached) / finite : 0.0;
  m.medianSolveTime = median(times);
  m.maxSolveTime = times.empty() ? 0.0 : *std::max_element(times.begin(), times.end());
}

}  // namespace

const std::vector<std::string>& allMethods() {
  static const std::vector<std::string> methods = {"gpc_cddp", "gpc_mpc_cddp", "mpc_cddp"};
  return methods;
}

ExperimentResult runExperiment(const Scenario& scenario, const std::vector<std::string>& methods,
                               int realizations, std::uint64_t seed, bool progress,
                               const std::atomic<bool>* stop) {
  const auto start = Clock::now();
  const mpc::ExperimentSpec& spec = scenario.spec;
  ExperimentResult out;
  out.scenario = scenario;
  out.realizations = realizations;
  out.seed = seed;
  out.system = mpc::makeGpcSystem(spec, false);
  const montecarlo::SimulationSetup setup{spec.model, spec.parameters, spec.x0, spec.horizon};

  for (const std::string& name : methods) {
    const auto methodStart = Clock::now();
    MethodOutcome m;
    m.name = name;
    std::unique_ptr<ProgressBar> bar;
    auto tick = [&] {
      if (stop && stop->load()) throw Interrupted("interrupted");  // unwinds the TBB loop
      if (bar) bar->advance();
    };
    if (name == "gpc_cddp") {
      // One full-horizon gPC CDDP plan, applied open loop to every realization.
      mpc::GpcPlanner planner(spec, out.system, spec.horizon, spec.openLoopSolver, seed);
      const ddp::SolverResult& r = planner.solve(out.system->initialCoefficients(spec.x0),
                                                 mpc::initialControls(spec, spec.horizon));
      m.hasPlan = true;
      m.plan.controls = r.controls;
      m.plan.states = r.states;
      m.plan.solveTime = r.wallTime;
      m.plan.iterations = r.iterations;
      m.plan.status = ddp::toString(r.status);
      m.plan.maxViolation = r.maxViolation;
      m.plan.scaling = spec.obstacles.empty() ? Eigen::VectorXd::Zero(spec.horizon + 1)
                                              : planner.constraints().scalingPerKnot();
      const bool planOk = r.status == ddp::SolverStatus::Converged;
      if (progress) bar = std::make_unique<ProgressBar>(name, realizations);
      m.realizations = montecarlo::simulate(setup, montecarlo::OpenLoopPolicy(r.controls),
                                            realizations, seed, true, tick);
      for (auto& real : m.realizations) {
        real.solveTime.setZero();
        real.solveTime[0] = m.plan.solveTime;
        if (!planOk && real.status == montecarlo::RealizationStatus::Ok)
          real.status = montecarlo::RealizationStatus::SolverIssue;
      }
      montecarlo::Prediction prediction;
      for (Eigen::Index k = 0; k < r.states.cols(); ++k) {
        prediction.mean.push_back(out.system->mean(r.states.col(k)));
        prediction.covariance.push_back(out.system->covariance(r.states.col(k)));
      }
      prediction.scaling = m.plan.scaling;
      if (bar) bar->finish();
      summarize(m, spec, &prediction);
    } else if (name == "gpc_mpc_cddp") {
      if (progress) bar = std::make_unique<ProgressBar>(name, realizations);
      const mpc::GpcMpcPolicy policy(spec, seed, &m.cycles);  // realization 0 records its cycles
      m.realizations = montecarlo::simulate(setup, policy, realizations, seed, true, tick);
      if (bar) bar->finish();
      summarize(m, spec, nullptr);
    } else if (name == "mpc_cddp") {
      if (progress) bar = std::make_unique<ProgressBar>(name, realizations);
      const mpc::DeterministicMpcPolicy policy(spec);
      m.realizations = montecarlo::simulate(setup, policy, realizations, seed, true, tick);
      if (bar) bar->finish();
      summarize(m, spec, nullptr);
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

// Row-major flattening helpers for the N-d datasets.
std::vector<double> realizationsTensor(const std::vector<montecarlo::Realization>& rs,
                                       bool controls) {
  std::vector<double> flat;
  for (const auto& r : rs) {
    const Eigen::MatrixXd& m = controls ? r.controls : r.states;
    for (Eigen::Index k = 0; k < m.cols(); ++k)
      for (Eigen::Index i = 0; i < m.rows(); ++i) flat.push_back(m(i, k));
  }
  return flat;
}

}  // namespace

void writeResults(const std::string& path, const ExperimentResult& res) {
  const mpc::ExperimentSpec& spec = res.scenario.spec;
  const ddp::GpcSystem& sys = *res.system;
  const int n = sys.stateSize(), m = sys.controlSize(), N = spec.horizon, K1 = sys.terms();
  const auto R = static_cast<std::size_t>(res.realizations);
  io::H5Writer w(path);

  w.createGroup("/scenario");
  w.setAttribute("/scenario", "dt", spec.dt);
  w.setAttribute("/scenario", "N", N);
  w.setAttribute("/scenario", "H", spec.predictionHorizon);
  w.setAttribute("/scenario", "order", spec.degree);
  w.setAttribute("/scenario", "p", spec.probability);
  w.setAttribute("/scenario", "seed", static_cast<std::int64_t>(res.seed));
  w.setAttribute("/scenario", "model", spec.modelName);
  w.setAttribute("/scenario", "realizations", res.realizations);
  w.setAttribute("/scenario", "scaling_source",
                 spec.scaling == mpc::ScalingSource::MonteCarlo ? "monte_carlo" : "gaussian_chi2");
  w.setAttribute("/scenario", "config", res.scenario.source.string());
  w.writeVector("/scenario/x0", spec.x0);
  w.writeVector("/scenario/x_goal", spec.goal);
  Eigen::MatrixXd obstacles(static_cast<Eigen::Index>(spec.obstacles.size()),
                            static_cast<Eigen::Index>(spec.positions.size()) + 1);
  for (std::size_t o = 0; o < spec.obstacles.size(); ++o) {
    const auto row = static_cast<Eigen::Index>(o);
    obstacles.row(row).head(static_cast<Eigen::Index>(spec.positions.size())) =
        spec.obstacles[o].center.transpose();
    obstacles(row, obstacles.cols() - 1) = spec.obstacles[o].radius;
  }
  w.writeMatrix("/scenario/obstacles", obstacles);
  w.writeStrings("/scenario/param_names", spec.model->parameterNames());
  w.writeStrings("/scenario/state_names", spec.model->stateNames());
  std::vector<std::string> dist;
  Eigen::VectorXd pa(static_cast<Eigen::Index>(spec.parameters.size())), pb(pa.size());
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    dist.push_back(spec.parameters[i].distributionName());
    pa[static_cast<Eigen::Index>(i)] = spec.parameters[i].parameterA();
    pb[static_cast<Eigen::Index>(i)] = spec.parameters[i].parameterB();
  }
  w.writeStrings("/scenario/param_distribution", dist);
  w.writeVector("/scenario/param_a", pa);
  w.writeVector("/scenario/param_b", pb);

  w.writeIntegerMatrix("/basis/multi_indices", sys.basis().multiIndices().indices());
  w.writeVector("/basis/norms", sys.basis().norms());
  std::string families;
  for (const auto& f : sys.basis().families()) {
    if (!families.empty()) families += ",";
    families += f.name();
  }
  w.setAttribute("/basis", "families", families);
  Eigen::VectorXd points(static_cast<Eigen::Index>(sys.quadrature().pointsPerDimension().size()));
  for (Eigen::Index i = 0; i < points.size(); ++i)
    points[i] = sys.quadrature().pointsPerDimension()[static_cast<std::size_t>(i)];
  w.setAttribute("/basis", "quadrature_points", points);
  w.setAttribute("/basis", "quadrature_rule",
                 "tensor-product Gauss (Golub-Welsch), per-dimension points in quadrature_points");

  for (const MethodOutcome& mo : res.methods) {
    const std::string g = "/" + mo.name;
    Eigen::MatrixXd params(static_cast<Eigen::Index>(R),
                           static_cast<Eigen::Index>(spec.parameters.size()));
    Eigen::MatrixXd solve(static_cast<Eigen::Index>(R), N);
    std::vector<std::int64_t> status;
    for (std::size_t i = 0; i < R; ++i) {
      params.row(static_cast<Eigen::Index>(i)) = mo.realizations[i].parameters.transpose();
      solve.row(static_cast<Eigen::Index>(i)) = mo.realizations[i].solveTime.transpose();
      status.push_back(static_cast<std::int64_t>(mo.realizations[i].status));
    }
    w.writeMatrix(g + "/realizations/params", params);
    const auto xs = realizationsTensor(mo.realizations, false);
    const auto us = realizationsTensor(mo.realizations, true);
    w.writeArray(g + "/realizations/x",
                 {R, static_cast<std::size_t>(N + 1), static_cast<std::size_t>(n)}, xs.data());
    w.writeArray(g + "/realizations/u",
                 {R, static_cast<std::size_t>(N), static_cast<std::size_t>(m)}, us.data());
    w.writeMatrix(g + "/realizations/solve_time", solve);
    w.writeIntegers(g + "/realizations/status", status);
    w.setAttribute(g + "/realizations/status", "codes", "0 ok, 1 solver issue, 2 non-finite state");

    const auto& st = mo.statistics;
    w.createGroup(g + "/summary");
    w.setAttribute(g + "/summary", "reach_rate", mo.reachRate);
    w.setAttribute(g + "/summary", "collision_prob", st.collisionProbability.estimate);
    w.setAttribute(g + "/summary", "collision_ci_low", st.collisionProbability.lower);
    w.setAttribute(g + "/summary", "collision_ci_high", st.collisionProbability.upper);
    w.setAttribute(g + "/summary", "max_knot_collision_rate",
                   st.knotCollisionRate.size() ? st.knotCollisionRate.maxCoeff() : 0.0);
    w.setAttribute(g + "/summary", "median_solve_time", mo.medianSolveTime);
    w.setAttribute(g + "/summary", "max_solve_time", mo.maxSolveTime);
    w.setAttribute(g + "/summary", "total_time", mo.totalTime);
    w.setAttribute(g + "/summary", "problem_realizations", mo.problemRealizations);
    w.writeVector(g + "/summary/knot_collision_rate", st.knotCollisionRate);
    if (st.coverage.size() > 0) w.writeVector(g + "/summary/coverage", st.coverage);

    if (mo.hasPlan) {
      const OpenLoopPlan& p = mo.plan;
      w.writeMatrix(g + "/plan/u", p.controls.transpose());
      Eigen::MatrixXd mean(N + 1, n);
      std::vector<double> cov, coeffs;
      for (int k = 0; k <= N; ++k) {
        mean.row(k) = sys.mean(p.states.col(k)).transpose();
        const Eigen::MatrixXd c = sys.covariance(p.states.col(k));
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) cov.push_back(c(i, j));
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < K1; ++j) coeffs.push_back(p.states(sys.index(i, j), k));
      }
      w.writeMatrix(g + "/plan/mean", mean);
      w.writeArray(g + "/plan/cov",
                   {static_cast<std::size_t>(N + 1), static_cast<std::size_t>(n),
                    static_cast<std::size_t>(n)},
                   cov.data());
      w.writeArray(g + "/plan/coeffs",
                   {static_cast<std::size_t>(N + 1), static_cast<std::size_t>(n),
                    static_cast<std::size_t>(K1)},
                   coeffs.data());
      w.writeVector(g + "/plan/s_p", p.scaling);
      w.setAttribute(g + "/plan", "solve_time", p.solveTime);
      w.setAttribute(g + "/plan", "iterations", p.iterations);
      w.setAttribute(g + "/plan", "status", p.status);
      w.setAttribute(g + "/plan", "max_violation", p.maxViolation);
      w.setAttribute(g + "/plan", "quadrature_points", points);
    }
    if (!mo.cycles.empty()) {
      const std::size_t cycles = mo.cycles.size(),
                        h1 = static_cast<std::size_t>(mo.cycles[0].mean.cols());
      std::vector<double> mean, cov;
      Eigen::MatrixXd scaling(static_cast<Eigen::Index>(cycles), static_cast<Eigen::Index>(h1));
      std::vector<std::int64_t> solverStatus;
      for (std::size_t c = 0; c < cycles; ++c) {
        scaling.row(static_cast<Eigen::Index>(c)) = mo.cycles[c].scaling.transpose();
        solverStatus.push_back(mo.cycles[c].solverStatus);
      }
      for (const auto& c : mo.cycles) {
        for (Eigen::Index j = 0; j < c.mean.cols(); ++j)
          for (int i = 0; i < n; ++i) mean.push_back(c.mean(i, j));
        for (const auto& s : c.covariance)
          for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) cov.push_back(s(i, j));
      }
      w.writeArray(g + "/cycles/mean", {cycles, h1, static_cast<std::size_t>(n)}, mean.data());
      w.writeArray(g + "/cycles/cov",
                   {cycles, h1, static_cast<std::size_t>(n), static_cast<std::size_t>(n)},
                   cov.data());
      w.writeMatrix(g + "/cycles/s_p", scaling);
      w.writeIntegers(g + "/cycles/solver_status", solverStatus);
      w.setAttribute(
          g + "/cycles/solver_status", "codes",
          "0 converged, 1 max_iterations, 2 no_descent, 3 infeasible, 4 numerical_error");
    }
  }
  w.commit();
}

std::string summaryTable(const ExperimentResult& res) {
  std::ostringstream s;
  char line[512];
  std::snprintf(line, sizeof line, "%-14s %8s %10s %24s %12s %12s %9s %8s\n", "method", "reach",
                "max knot", "collision prob [95% CI]", "solve med", "solve max", "total", "issues");
  s << line;
  std::snprintf(line, sizeof line, "%-14s %8s %10s %24s %12s %12s %9s %8s\n", "", "rate",
                "coll. rate", "(trajectory)", "[ms]", "[ms]", "[s]", "");
  s << line;
  for (const auto& m : res.methods) {
    const auto& c = m.statistics.collisionProbability;
    char ci[64];
    std::snprintf(ci, sizeof ci, "%.3f [%.3f, %.3f]", c.estimate, c.lower, c.upper);
    std::snprintf(
        line, sizeof line, "%-14s %8.3f %10.3f %24s %12.3f %12.3f %9.2f %8d\n", m.name.c_str(),
        m.reachRate,
        m.statistics.knotCollisionRate.size() ? m.statistics.knotCollisionRate.maxCoeff() : 0.0, ci,
        1e3 * m.medianSolveTime, 1e3 * m.maxSolveTime, m.totalTime, m.problemRealizations);
    s << line;
  }
  std::snprintf(line, sizeof line, "realizations %d, seed %llu, total %.2f s\n", res.realizations,
                static_cast<unsigned long long>(res.seed), res.totalTime);
  s << line;
  return s.str();
}

}  // namespace gpcddp::apps
