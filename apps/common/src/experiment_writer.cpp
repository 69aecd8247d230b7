#include "gpcddp/apps/experiment_writer.hpp"

#include <stdexcept>

#include "gpcddp/apps/build_info.hpp"
#include "gpcddp/io/h5_writer.hpp"

namespace gpcddp::apps {

using Element = io::H5Writer::Element;

namespace {
constexpr const char* kCycleOutcomeCodes =
    "0 converged, 1 feasible_at_budget, 2 previous_plan, 3 safe_control, 4 least_violation "
    "(what the cycle applied; mpc/plan_selection.hpp)";
}  // namespace

ExperimentWriter::ExperimentWriter(const std::string& path, const Scenario& scenario,
                                   int realizations, std::uint64_t seed)
    : writer_(std::make_unique<io::H5Writer>(path)),
      spec_(scenario.spec),
      realizations_(realizations) {
  const apps::ExperimentSpec& spec = scenario.spec;
  const int N = spec.horizon;
  io::H5Writer& w = *writer_;
  w.createGroup("/scenario");
  w.setAttribute("/scenario", "dt", spec.dt);
  w.setAttribute("/scenario", "N", N);
  w.setAttribute("/scenario", "H", spec.predictionHorizon);
  w.setAttribute("/scenario", "order", spec.degree);
  w.setAttribute("/scenario", "p", spec.probability);
  w.setAttribute("/scenario", "seed", static_cast<std::int64_t>(seed));
  w.setAttribute("/scenario", "model", spec.modelName);
  w.setAttribute("/scenario", "realizations", realizations);
  w.setAttribute("/scenario", "scaling_source", scalingSourceName(spec.scaling));
  if (spec.scaling == apps::ScalingSource::MonteCarlo) {
    const montecarlo::MonteCarloScalingOptions& o = spec.scalingOptions;
    w.setAttribute("/scenario", "scaling_samples", static_cast<std::int64_t>(o.samples));
    w.setAttribute("/scenario", "scaling_open_loop_samples",
                   static_cast<std::int64_t>(spec.openLoopSamples()));
    w.setAttribute("/scenario", "scaling_sampling", std::string(germSamplingName(o.sampling)));
    w.setAttribute("/scenario", "scaling_randomizations",
                   static_cast<std::int64_t>(o.randomizations));
    w.setAttribute("/scenario", "scaling_reuse_tolerance", o.reuseTolerance);
    w.setAttribute("/scenario", "scaling_variance_floor", o.varianceFloor);
    w.setAttribute("/scenario", "scaling_relaxation", spec.scalingRelaxation);
  }
  w.setAttribute("/scenario", "config", scenario.source.string());
  // Everything after defaults: the file can be checked and rerun without its JSON.
  // With the run's realizations and seed (the command line's, if given).
  Scenario run = scenario;
  run.realizations = realizations;
  run.seed = seed;
  w.setAttribute("/scenario", "resolved", resolvedScenarioJson(run));
  w.setAttribute("/scenario", "dt_units", "s");
  writeBuildAttributes(w, spec.modelName);
  const std::string perState = "per state: /scenario/state_units";
  w.writeVector("/scenario/x0", spec.x0);
  w.setAttribute("/scenario/x0", "units", perState);
  w.writeVector("/scenario/x_goal", spec.goal);
  w.setAttribute("/scenario/x_goal", "units", perState);
  Eigen::MatrixXd obstacles(static_cast<Eigen::Index>(spec.obstacles.size()),
                            static_cast<Eigen::Index>(spec.positions.size()) + 1);
  for (std::size_t o = 0; o < spec.obstacles.size(); ++o) {
    const auto row = static_cast<Eigen::Index>(o);
    obstacles.row(row).head(static_cast<Eigen::Index>(spec.positions.size())) =
        spec.obstacles[o].center.transpose();
    obstacles(row, obstacles.cols() - 1) = spec.obstacles[o].radius;
  }
  w.writeMatrix("/scenario/obstacles", obstacles);
  // Which states are the position (the obstacles' coordinates, in this order).
  w.writeIntegers("/scenario/positions",
                  std::vector<std::int64_t>(spec.positions.begin(), spec.positions.end()));
  const auto stateNames = spec.model->stateNames();
  const auto stateUnits = spec.model->stateUnits();
  std::vector<std::string> columns, columnUnits;
  for (int p : spec.positions) {
    columns.push_back(stateNames[static_cast<std::size_t>(p)]);
    columnUnits.push_back(stateUnits[static_cast<std::size_t>(p)]);
  }
  columns.push_back("radius");
  columnUnits.push_back(stateUnits[static_cast<std::size_t>(spec.positions.front())]);
  w.writeStrings("/scenario/obstacle_columns", columns);
  w.writeStrings("/scenario/obstacle_units", columnUnits);
  w.setAttribute("/scenario/obstacles", "units", "per column: /scenario/obstacle_units");
  // The guide path the receding horizons track (one path; `methods` says which follow it).
  if (const auto& guide = spec.anyGuidePath()) {
    w.writeMatrix("/scenario/guide", guide->waypoints().transpose());
    w.setAttribute("/scenario/guide", "units", columnUnits.front());
    std::string methods;
    for (const auto& name : spec.guidedMethods()) methods += (methods.empty() ? "" : ",") + name;
    w.setAttribute("/scenario/guide", "methods", methods);
  }
  w.writeStrings("/scenario/param_names", spec.model->parameterNames());
  w.writeStrings("/scenario/param_units", spec.model->parameterUnits());
  w.writeStrings("/scenario/state_names", stateNames);
  w.writeStrings("/scenario/state_units", stateUnits);
  w.writeStrings("/scenario/control_names", spec.model->controlNames());
  w.writeStrings("/scenario/control_units", spec.model->controlUnits());
  // <prefix>_distribution, <prefix>_a, <prefix>_b of a list of random variables.
  auto writeDistributions = [&](const std::string& prefix,
                                const std::vector<const uq::RandomVariable*>& variables) {
    std::vector<std::string> names;
    Eigen::VectorXd a(static_cast<Eigen::Index>(variables.size())), b(a.size());
    for (std::size_t i = 0; i < variables.size(); ++i) {
      names.push_back(variables[i]->distributionName());
      a[static_cast<Eigen::Index>(i)] = variables[i]->parameterA();
      b[static_cast<Eigen::Index>(i)] = variables[i]->parameterB();
    }
    w.writeStrings(prefix + "_distribution", names);
    w.writeVector(prefix + "_a", a);
    w.writeVector(prefix + "_b", b);
  };
  std::vector<const uq::RandomVariable*> parameters;
  for (const auto& v : spec.parameters) parameters.push_back(&v);
  writeDistributions("/scenario/param", parameters);
  // A gamma's param_a is its shape, dimensionless; the others' a and b are the parameter's.
  w.setAttribute("/scenario/param_a", "units",
                 "per parameter: /scenario/param_units (a gamma's shape: 1)");
  w.setAttribute("/scenario/param_b", "units", "per parameter: /scenario/param_units");
  // Uncertain initial states (germs after the parameters'): x(0) = x0 + offset.
  if (!spec.initialStates.empty()) {
    std::vector<std::string> names;
    std::vector<const uq::RandomVariable*> offsets;
    for (const ddp::UncertainInitialState& x : spec.initialStates) {
      names.push_back(stateNames[static_cast<std::size_t>(x.stateIndex)]);
      offsets.push_back(&x.variable);
    }
    w.writeStrings("/scenario/initial_state_names", names);
    writeDistributions("/scenario/initial_state", offsets);
    w.setAttribute("/scenario/initial_state_a", "units",
                   "per entry: its state's (/scenario/state_units; a gamma's shape: 1); an offset "
                   "added to /scenario/x0");
    w.setAttribute("/scenario/initial_state_b", "units",
                   "per entry: its state's (/scenario/state_units)");
  }
}

ExperimentWriter::~ExperimentWriter() = default;

void ExperimentWriter::beginMethod(const std::string& method) {
  const std::string g = "/" + method + "/realizations";
  const auto n = static_cast<std::size_t>(spec_.model->stateSize());
  const auto m = static_cast<std::size_t>(spec_.model->controlSize());
  const auto N = static_cast<std::size_t>(spec_.horizon);
  const auto d = spec_.parameters.size();
  const auto chunk = static_cast<std::size_t>(kRealizationChunk);
  writer_->createRowStream(g + "/params", {d}, Element::Float64, chunk);
  writer_->setAttribute(g + "/params", "units", "per parameter: /scenario/param_units");
  writer_->createRowStream(g + "/x", {N + 1, n}, Element::Float64, chunk);
  writer_->setAttribute(g + "/x", "units", "per state: /scenario/state_units");
  writer_->createRowStream(g + "/u", {N, m}, Element::Float64, chunk);
  writer_->setAttribute(g + "/u", "units", "per control: /scenario/control_units");
  writer_->createRowStream(g + "/solve_time", {N}, Element::Float64, chunk);
  writer_->setAttribute(g + "/solve_time", "units", "s");
  writer_->createRowStream(g + "/status", {}, Element::Int64, chunk);
  writer_->createRowStream(g + "/collided", {}, Element::Int64, chunk);
  if (method != "gpc_cddp") {
    writer_->createRowStream(g + "/cycle_outcome", {N}, Element::Int64, chunk);
    writer_->createRowStream(g + "/cycle_iterations", {N}, Element::Int64, chunk);
    writer_->setAttribute(g + "/cycle_iterations", "units", "iterations");
    writer_->createRowStream(g + "/cycle_violation", {N}, Element::Float64, chunk);
    writer_->setAttribute(g + "/cycle_violation", "units",
                          "the constraints': m (obstacles), the state's unit (state bounds)");
    writer_->createRowStream(g + "/cycle_stationarity", {N}, Element::Float64, chunk);
    writer_->setAttribute(g + "/cycle_stationarity", "units",
                          "1 (the solve's final ||P grad L||_inf / (1 + |L|))");
    writer_->createRowStream(g + "/longest_fallback_run", {}, Element::Int64, chunk);
    writer_->setAttribute(g + "/longest_fallback_run", "units", "cycles");
  }
}

void ExperimentWriter::append(const std::string& method, int,
                              const std::vector<montecarlo::Realization>& chunk,
                              const Eigen::MatrixXd& collisions) {
  const std::string g = "/" + method + "/realizations";
  const std::size_t rows = chunk.size();
  for (const auto& r : chunk) parameterRedraws_[method] += r.parameterRedraws;
  std::vector<double> params, x, u, solve;
  std::vector<std::int64_t> status, collided, outcomes, iterations, longestRun;
  std::vector<double> violation, stationarity;
  for (std::size_t i = 0; i < rows; ++i) {
    const montecarlo::Realization& r = chunk[i];
    params.insert(params.end(), r.parameters.data(), r.parameters.data() + r.parameters.size());
    // Row-major (knot, state): column k of the n x (N+1) matrix is contiguous.
    x.insert(x.end(), r.states.data(), r.states.data() + r.states.size());
    u.insert(u.end(), r.controls.data(), r.controls.data() + r.controls.size());
    solve.insert(solve.end(), r.solveTime.data(), r.solveTime.data() + r.solveTime.size());
    status.push_back(static_cast<std::int64_t>(r.status));
    outcomes.insert(outcomes.end(), r.cycleOutcome.data(),
                    r.cycleOutcome.data() + r.cycleOutcome.size());
    iterations.insert(iterations.end(), r.cycleIterations.data(),
                      r.cycleIterations.data() + r.cycleIterations.size());
    violation.insert(violation.end(), r.cycleViolation.data(),
                     r.cycleViolation.data() + r.cycleViolation.size());
    stationarity.insert(stationarity.end(), r.cycleStationarity.data(),
                        r.cycleStationarity.data() + r.cycleStationarity.size());
    longestRun.push_back(mpc::longestFallbackRun(r.cycleOutcome));
    collided.push_back(collisions.row(static_cast<Eigen::Index>(i)).maxCoeff() > 0 ? 1 : 0);
  }
  writer_->appendRows(g + "/params", rows, params.data());
  writer_->appendRows(g + "/x", rows, x.data());
  writer_->appendRows(g + "/u", rows, u.data());
  writer_->appendRows(g + "/solve_time", rows, solve.data());
  writer_->appendRows(g + "/status", rows, status.data());
  writer_->appendRows(g + "/collided", rows, collided.data());
  if (method != "gpc_cddp") {
    writer_->appendRows(g + "/cycle_outcome", rows, outcomes.data());
    writer_->appendRows(g + "/cycle_iterations", rows, iterations.data());
    writer_->appendRows(g + "/cycle_violation", rows, violation.data());
    writer_->appendRows(g + "/cycle_stationarity", rows, stationarity.data());
    writer_->appendRows(g + "/longest_fallback_run", rows, longestRun.data());
  }
}

void ExperimentWriter::finish(const ExperimentResult& res, bool replaceExisting) {
  if (res.realizations != realizations_)
    throw std::logic_error("ExperimentWriter::finish: a different experiment's result");
  const apps::ExperimentSpec& spec = spec_;
  const ddp::GpcSystem& sys = *res.system;
  const int n = sys.stateSize(), N = spec.horizon, K1 = sys.terms();
  io::H5Writer& w = *writer_;
  w.writeIntegerMatrix("/basis/multi_indices", sys.basis().multiIndices().indices());
  w.writeVector("/basis/norms", sys.basis().norms());
  w.setAttribute("/basis/norms", "units", "1 (<Psi_j^2> of the germs' polynomials)");
  std::string families;
  for (const auto& f : sys.basis().families()) {
    if (!families.empty()) families += ",";
    families += f.name();
  }
  w.setAttribute("/basis", "families", families);
  // Tensor rule: the Gauss points per dimension; sparse grid: its largest 1-D rule's.
  const std::vector<int>& points = sys.pointsPerDimension();
  const std::vector<std::int64_t> perDimension(points.begin(), points.end());
  w.setAttribute("/basis", "quadrature_points", perDimension);
  w.setAttribute("/basis", "quadrature_rule", sys.quadrature().description());
  w.setAttribute("/basis", "quadrature_nodes", static_cast<std::int64_t>(sys.quadrature().size()));

  for (const MethodOutcome& mo : res.methods) {
    const std::string g = "/" + mo.name;
    // Realizations whose sampled parameters left the model's domain and were redrawn.
    w.setAttribute(g + "/realizations", "parameter_redraws", parameterRedraws_[mo.name]);
    w.setAttribute(
        g + "/realizations/status", "codes",
        mo.hasPlan
            ? "0 ok, 1 solver issue (the plan did not converge), 2 non-finite state or control"
            : "0 ok, 1 solver issue (a cycle without a feasible candidate: "
              "cycle_outcome 4), 2 non-finite state or control");
    w.setAttribute(g + "/realizations/collided", "meaning",
                   "1 if the realization entered an obstacle at some knot");
    const auto& st = mo.statistics;
    w.createGroup(g + "/summary");
    if (!mo.hasPlan) {
      w.setAttribute(g + "/realizations/cycle_outcome", "codes", kCycleOutcomeCodes);
      w.setAttribute(g + "/summary", "cycle_outcome_counts",
                     std::vector<std::int64_t>(mo.cycleOutcomes.begin(), mo.cycleOutcomes.end()));
      w.setAttribute(g + "/summary", "longest_fallback_run", mo.longestFallbackRun);
    }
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
    w.setAttribute(g + "/summary", "solver_issue_realizations", mo.solverIssueRealizations);
    w.setAttribute(g + "/summary", "non_finite_realizations", mo.nonFiniteRealizations);
    w.setAttribute(g + "/summary", "median_solve_time_exact", mo.medianExact ? 1 : 0);
    w.setAttribute(g + "/summary", "units",
                   "median_solve_time, max_solve_time, total_time: s; rates, probabilities and "
                   "interval bounds: 1 (fractions); cycle_outcome_counts, longest_fallback_run: "
                   "cycles");
    w.writeVector(g + "/summary/knot_collision_rate", st.knotCollisionRate);
    w.setAttribute(g + "/summary/knot_collision_rate", "units", "1 (fraction of realizations)");
    if (st.coverage.size() > 0) {
      w.writeVector(g + "/summary/coverage", st.coverage);
      w.setAttribute(g + "/summary/coverage", "units", "1 (fraction of realizations)");
      const Eigen::MatrixXd ci = coverageInterval(mo);
      if (ci.rows() > 0) {  // none without a finite realization
        w.writeMatrix(g + "/summary/coverage_ci", ci);
        w.setAttribute(g + "/summary/coverage_ci", "units",
                       "1 (Clopper-Pearson 95 % interval of the coverage: lower, upper)");
      }
      w.setAttribute(g + "/summary", "coverage_too_narrow_from_knot",
                     static_cast<std::int64_t>(coverageTooNarrowFrom(ci, spec_.probability)));
      w.setAttribute(g + "/summary", "coverage_below_p_knots",
                     static_cast<std::int64_t>(coverageBelow(ci, spec_.probability).size()));
    }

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
      w.setAttribute(g + "/plan/s_p", "samples",
                     static_cast<std::int64_t>(spec_.scaling == apps::ScalingSource::MonteCarlo
                                                   ? spec_.openLoopSamples()
                                                   : 0));
      w.writeMatrix(g + "/plan/s_p_ci", p.scalingInterval);
      w.setAttribute(g + "/plan/s_p_ci", "units",
                     "1 (the s(p) estimator's 95 % interval at the plan's states: lower, upper)");
      w.writeVector(g + "/plan/s_p_gaussian", p.scalingGaussian);
      w.setAttribute(
          g + "/plan/s_p_gaussian", "units",
          "1 (the Gaussian reference: chi2inv(p, rank of the position covariance), 0 without "
          "spread; = s_p with scaling.source gaussian)");
      // Sobol' indices per knot, state and germ dimension (the germs: /plan attr sobol_germs).
      const auto d = static_cast<std::size_t>(sys.germDimension());
      std::vector<double> first, total;
      for (int k = 0; k <= N; ++k) {
        const uq::SobolIndices si = sys.sobolIndices(p.states.col(k));
        for (int i = 0; i < n; ++i)
          for (std::size_t a = 0; a < d; ++a) {
            first.push_back(si.first(i, static_cast<Eigen::Index>(a)));
            total.push_back(si.total(i, static_cast<Eigen::Index>(a)));
          }
      }
      const std::vector<std::size_t> sobolShape = {static_cast<std::size_t>(N + 1),
                                                   static_cast<std::size_t>(n), d};
      w.writeArray(g + "/plan/sobol_first", sobolShape, first.data());
      w.writeArray(g + "/plan/sobol_total", sobolShape, total.data());
      w.writeStrings(g + "/plan/sobol_germs", sys.germNames());
      for (const char* name : {"/plan/sobol_first", "/plan/sobol_total"})
        w.setAttribute(g + name, "units",
                       "1 (share of the state's variance; [knot, state, germ], germs in "
                       "/gpc_cddp/plan/sobol_germs; 0 without spread)");
      w.writeMatrix(g + "/plan/truncation_indicator", truncationIndicator(sys, p.states));
      w.setAttribute(g + "/plan/truncation_indicator", "units",
                     "1 (per knot and state: share of the variance in the degree-r terms)");
      w.setAttribute(g + "/plan/u", "units", "per control: /scenario/control_units");
      w.setAttribute(g + "/plan/mean", "units", "per state: /scenario/state_units");
      w.setAttribute(g + "/plan/cov", "units", "(i, j): state_units[i] * state_units[j]");
      w.setAttribute(g + "/plan/coeffs", "units", "per state: /scenario/state_units");
      w.setAttribute(g + "/plan/s_p", "units", "1 (squared radius in standard deviations)");
      w.setAttribute(g + "/plan", "solve_time_units", "s");
      w.setAttribute(g + "/plan", "solve_time", p.solveTime);
      w.setAttribute(g + "/plan", "iterations", p.iterations);
      w.setAttribute(g + "/plan", "outer_iterations", p.outerIterations);
      w.setAttribute(g + "/plan", "relative_stationarity", p.relativeStationarity);
      w.setAttribute(g + "/plan", "status", p.status);
      w.setAttribute(g + "/plan", "max_violation", p.maxViolation);
      w.setAttribute(g + "/plan", "quadrature_points", perDimension);
    }
    if (!mo.cycles.empty()) {
      const std::size_t cycles = mo.cycles.size(),
                        h1 = static_cast<std::size_t>(mo.cycles[0].mean.cols());
      std::vector<double> mean, cov;
      Eigen::MatrixXd scaling(static_cast<Eigen::Index>(cycles), static_cast<Eigen::Index>(h1));
      std::vector<std::int64_t> solverStatus, outcome;
      for (std::size_t c = 0; c < cycles; ++c) {
        scaling.row(static_cast<Eigen::Index>(c)) = mo.cycles[c].scaling.transpose();
        solverStatus.push_back(mo.cycles[c].solverStatus);
        outcome.push_back(mo.cycles[c].outcome);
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
      std::vector<double> sobol;
      for (const auto& c : mo.cycles)
        for (const auto& t : c.sobolTotal)
          for (Eigen::Index i = 0; i < t.rows(); ++i)
            for (Eigen::Index a = 0; a < t.cols(); ++a) sobol.push_back(t(i, a));
      const auto germs = static_cast<std::size_t>(mo.cycles[0].sobolTotal.front().cols());
      w.writeArray(g + "/cycles/sobol_total", {cycles, h1, static_cast<std::size_t>(n), germs},
                   sobol.data());
      w.setAttribute(g + "/cycles/sobol_total", "units",
                     "1 (share of the state's variance; [cycle, knot, state, germ]; the germs "
                     "the parameters', then the measurement noise's; 0 without spread)");
      w.setAttribute(g + "/cycles/mean", "units", "per state: /scenario/state_units");
      w.setAttribute(g + "/cycles/cov", "units", "(i, j): state_units[i] * state_units[j]");
      w.setAttribute(g + "/cycles/s_p", "units", "1 (squared radius in standard deviations)");
      w.writeIntegers(g + "/cycles/solver_status", solverStatus);
      w.setAttribute(g + "/cycles/solver_status", "codes",
                     "0 converged, 1 stalled, 2 max_iterations, 3 infeasible, 4 numerical_failure");
      w.writeIntegers(g + "/cycles/outcome", outcome);
      w.setAttribute(g + "/cycles/outcome", "codes", kCycleOutcomeCodes);
    }
  }
  w.commit(replaceExisting);
}

}  // namespace gpcddp::apps
