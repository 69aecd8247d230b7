// scenario_sweep: the stress suites of the wheeled robot and the quadrotor. Generates K seeded
// layouts from the template scenario (the robot: obstacles across the straight line, goals in
// every direction, apps/layout_generator.hpp; the quadrotor: the shipped spheres moved and
// resized, the route rotated, other start heights, apps/quadrotor_layout_generator.hpp), runs
// the methods on each with R realizations, and writes one HDF5 table (per layout and method:
// reach, the largest per-knot collision rate with its Clopper-Pearson interval, the trajectory
// collision probability with its interval, issues, cycle outcomes, step times, the farthest
// final distance from the goal, the deepest point below the goal and the largest tilt) plus
// every layout's scenario and trajectories for figures (apps/plot_sweep.py).
//
//   scenario_sweep [--config TEMPLATE] [--method all|M[,M...]] [--layouts K] [--layout-seed L]
//                  [--realizations R] [--seed S] [--threads T] [--out FILE.h5] [--overwrite]
//                  [--save-layouts DIR]

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>

#include "gpcddp/apps/build_info.hpp"
#include "gpcddp/apps/campaign_ranks.hpp"
#include "gpcddp/apps/experiment.hpp"
#include "gpcddp/apps/experiment_cli.hpp"
#include "gpcddp/apps/layout_generator.hpp"
#include "gpcddp/apps/quadrotor_layout_generator.hpp"
#include "gpcddp/apps/resource_estimate.hpp"
#include "gpcddp/apps/stop_signals.hpp"
#include "gpcddp/io/h5_writer.hpp"
#include "gpcddp/io/temporary_file.hpp"
#include "gpcddp/montecarlo/clopper_pearson.hpp"

namespace {

using namespace gpcddp;
using Eigen::VectorXd;
namespace fs = std::filesystem;

// Keeps every method's trajectories of one layout (R x (N+1) x n, row-major) for the figures.
class TrajectorySink final : public apps::RealizationSink {
 public:
  void beginMethod(const std::string& method) override { x_[method].clear(); }
  void append(const std::string& method, int, const std::vector<montecarlo::Realization>& chunk,
              const Eigen::MatrixXd&) override {
    auto& x = x_[method];
    for (const auto& r : chunk)
      x.insert(x.end(), r.states.data(), r.states.data() + r.states.size());
  }
  const std::vector<double>& trajectories(const std::string& method) { return x_[method]; }

 private:
  std::map<std::string, std::vector<double>> x_;
};

struct Row {
  double reach, maxKnot, maxKnotLow, maxKnotHigh, collision, collisionLow, collisionHigh;
  int issues;
  std::array<long, mpc::kCycleOutcomes> outcomes;
  double medianSolve, maxSolve;
  double farthest = 0.0;  // [m] the largest final distance of a realization from the goal
  double deepest = 0.0;   // [m] the largest drop below the goal's height (3-D positions), >= 0
  double tilt = 0.0;      // [rad] the largest tilt acos(cos phi cos theta) (models with both)
};

// The geometry of the trajectories (R x (N+1) x n, row-major): the final distance from the goal,
// the depth below the goal's height and the tilt, the largest over realizations and knots.
void measureTrajectories(const apps::ExperimentSpec& spec, const std::vector<double>& x, Row& row) {
  const auto n = static_cast<std::size_t>(spec.model->stateSize());
  const std::size_t knots = static_cast<std::size_t>(spec.horizon) + 1;
  const auto names = spec.model->stateNames();
  const auto index = [&](const char* name) {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  };
  const int phi = index("phi"), theta = index("theta");
  const VectorXd goal = spec.positionOf(spec.goal);
  const bool spatial = spec.positions.size() == 3;
  // Not defined for this model: NaN, not a zero that reads as a measurement.
  if (!spatial) row.deepest = std::numeric_limits<double>::quiet_NaN();
  if (phi < 0 || theta < 0) row.tilt = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t j = 0; j * knots * n < x.size(); ++j)
    for (std::size_t k = 0; k < knots; ++k) {
      const Eigen::Map<const VectorXd> xk(&x[(j * knots + k) * n], static_cast<Eigen::Index>(n));
      const VectorXd z = spec.positionOf(xk);
      if (k + 1 == knots) row.farthest = std::max(row.farthest, (z - goal).norm());
      if (spatial) row.deepest = std::max(row.deepest, goal[2] - z[2]);
      if (phi >= 0 && theta >= 0)
        row.tilt = std::max(
            row.tilt, std::acos(std::clamp(std::cos(xk[phi]) * std::cos(xk[theta]), -1.0, 1.0)));
    }
}

Row summarize(const apps::MethodOutcome& m) {
  const auto& st = m.statistics;
  Row row{};
  row.reach = m.reachRate;
  Eigen::Index worst = 0;
  row.maxKnot = st.knotCollisionRate.size() ? st.knotCollisionRate.maxCoeff(&worst) : 0.0;
  const long trials = std::max(1, st.finiteRealizations);
  const auto knot = montecarlo::clopperPearson(std::lround(row.maxKnot * trials), trials);
  row.maxKnotLow = knot.lower;
  row.maxKnotHigh = knot.upper;
  row.collision = st.collisionProbability.estimate;
  row.collisionLow = st.collisionProbability.lower;
  row.collisionHigh = st.collisionProbability.upper;
  row.issues = m.problemRealizations;
  row.outcomes = m.cycleOutcomes;
  row.medianSolve = m.medianSolveTime;
  row.maxSolve = m.maxSolveTime;
  return row;
}

double fallbackShare(const Row& r) {
  return mpc::fallbackShare(r.outcomes);
}

fs::path layoutFile(const std::string& dir, int index) {
  return fs::path(dir) / ("layout_" + std::to_string(index) + ".json");
}

struct SweepOptions {
  std::string config = GPCDDP_DATA_DIR "/wheeled_robot.json", out = "results/scenario_sweep.h5",
              saveLayouts;
  std::vector<std::string> methods;
  int layouts = 20, realizations = 100, threads = 0;
  long long layoutSeed = 1, seed = -1;
  bool overwrite = false, force = false;
};

// nullopt: --help was printed.
std::optional<SweepOptions> parseOptions(int argc, char** argv) {
  CLI::App app{"Stress suite: the methods on seeded layouts of the robot or quadrotor scenario"};
  SweepOptions o;
  std::string method = "all";
  app.add_option("--config", o.config, "template scenario (JSON; model wheeled_robot or quadrotor)")
      ->capture_default_str();
  app.add_option("--method", method,
                 "all, or a comma-separated list of gpc_cddp, gpc_mpc_cddp, mpc_cddp")
      ->capture_default_str();
  app.add_option("--layouts", o.layouts, "number of layouts K >= 1")
      ->capture_default_str()
      ->check(gpcddp::apps::integerInRange(1, 10000));
  app.add_option("--layout-seed", o.layoutSeed, "seed of the layouts (>= 0)")
      ->capture_default_str()
      ->check(gpcddp::apps::integerInRange(0, 9223372036854775807LL));
  app.add_option("--realizations", o.realizations, "realizations R >= 1 per layout")
      ->capture_default_str()
      ->check(gpcddp::apps::integerInRange(1, 100000000));
  app.add_option("--seed", o.seed, "seed of the realizations (default: the template's)")
      ->check(gpcddp::apps::integerInRange(0, 9223372036854775807LL));
  app.add_option("--threads", o.threads, "worker threads T >= 1 (default: all cores)")
      ->check(gpcddp::apps::integerInRange(1, 1024));
  app.add_option("--out", o.out, "output HDF5 file")->capture_default_str();
  app.add_flag("--overwrite", o.overwrite, "replace an existing output file");
  app.add_flag("--force", o.force,
               "run even where the memory or time estimate is above its limit "
               "(docs/testing.md)");
  app.add_option("--save-layouts", o.saveLayouts, "also write each layout's scenario file here");
  if (!apps::parseCommandLine(app, argc, argv)) return std::nullopt;
  o.methods = apps::methodsFromOption(method);
  apps::requireWritableOutput("--out", o.out);
  apps::requireNotInput("--out", o.out, "--config", o.config);
  if (!o.overwrite && apps::pathExists(o.out))
    throw apps::UsageError("--out '" + o.out + "' exists: pass --overwrite to replace it");
  if (app.count("--save-layouts")) {
    if (o.saveLayouts.empty() || !fs::is_directory(o.saveLayouts))
      throw apps::UsageError("--save-layouts '" + o.saveLayouts + "' is not a directory");
    // A directory where no file can be created is found now, not after the sweep.
    apps::requireWritableOutput("--save-layouts", layoutFile(o.saveLayouts, 0));
    for (int i = 0; i < o.layouts; ++i)
      apps::requireNotInput("--save-layouts", layoutFile(o.saveLayouts, i), "--config", o.config);
    for (int i = 0; i < o.layouts; ++i)
      if (!o.overwrite && apps::pathExists(layoutFile(o.saveLayouts, i)))
        throw apps::UsageError("--save-layouts: '" + layoutFile(o.saveLayouts, i).string() +
                               "' exists: pass --overwrite to replace it");
  }
  return o;
}

// The template's model: the sweep knows how to perturb the robot's and the quadrotor's layouts.
std::string templateModel(const nlohmann::json& t, const std::string& config) {
  if (t.contains("model") && !t["model"].is_string())
    throw apps::UsageError("--config '" + config + "': field 'model' must be a string");
  const std::string model = t.value("model", std::string("wheeled_robot"));
  if (model != "wheeled_robot" && model != "quadrotor")
    throw apps::UsageError("--config '" + config + "': field model is '" + model +
                           "': the sweep makes layouts of wheeled_robot or quadrotor scenarios");
  return model;
}

// "m, m, rad (x, y, theta)": the units of a trajectory's last axis.
std::string stateUnitsText(const ddp::ParametricModel& model) {
  const auto units = model.stateUnits(), names = model.stateNames();
  std::string u, n;
  for (std::size_t i = 0; i < names.size(); ++i) {
    u += (i ? ", " : "") + (i < units.size() ? units[i] : std::string());
    n += (i ? ", " : "") + names[i];
  }
  return u + " (" + n + ")";
}

void writeColumns(io::H5Writer& w, const std::map<std::string, std::vector<Row>>& rows) {
  for (const auto& entry : rows) {
    // Not a structured binding: C++17 lambdas cannot capture one (clang refuses).
    const std::vector<Row>& list = entry.second;
    const std::string g = "/sweep/" + entry.first;
    auto column = [&](const char* name, const char* units, auto field) {
      Eigen::VectorXd v(static_cast<Eigen::Index>(list.size()));
      for (std::size_t i = 0; i < list.size(); ++i)
        v[static_cast<Eigen::Index>(i)] = field(list[i]);
      w.writeVector(g + "/" + name, v);
      w.setAttribute(g + "/" + name, "units", units);
    };
    const char* fraction = "1 (fraction of realizations)";
    column("reach", fraction, [](const Row& r) { return r.reach; });
    column("max_knot_collision_rate", fraction, [](const Row& r) { return r.maxKnot; });
    column("max_knot_ci_low", fraction, [](const Row& r) { return r.maxKnotLow; });
    column("max_knot_ci_high", fraction, [](const Row& r) { return r.maxKnotHigh; });
    column("collision_prob", fraction, [](const Row& r) { return r.collision; });
    column("collision_ci_low", fraction, [](const Row& r) { return r.collisionLow; });
    column("collision_ci_high", fraction, [](const Row& r) { return r.collisionHigh; });
    column("median_solve_time", "s", [](const Row& r) { return r.medianSolve; });
    column("max_solve_time", "s", [](const Row& r) { return r.maxSolve; });
    column("fallback_share", "1 (fraction of cycles)", fallbackShare);
    column("farthest_final_distance", "m", [](const Row& r) { return r.farthest; });
    column("deepest_below_goal", "m (NaN: a model with 2-D positions)",
           [](const Row& r) { return r.deepest; });
    column("largest_tilt", "rad (NaN: a model without phi and theta states)",
           [](const Row& r) { return r.tilt; });
    std::vector<std::int64_t> issues;
    Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> outcomes(
        static_cast<Eigen::Index>(list.size()), mpc::kCycleOutcomes);
    for (std::size_t i = 0; i < list.size(); ++i) {
      issues.push_back(list[i].issues);
      for (int c = 0; c < mpc::kCycleOutcomes; ++c)
        outcomes(static_cast<Eigen::Index>(i), c) = static_cast<int>(list[i].outcomes[c]);
    }
    w.writeIntegers(g + "/issues", issues);
    w.setAttribute(g + "/issues", "units", "realizations");
    w.writeIntegerMatrix(g + "/cycle_outcome_counts", outcomes);
    w.setAttribute(g + "/cycle_outcome_counts", "units", "cycles");
  }
}

// Only a finished sweep leaves layout files, each written whole under a temporary name; one
// whose name cannot be taken is kept (io::publishOrKeep).
void saveLayoutFiles(const SweepOptions& o, const std::vector<std::string>& configs) {
  for (int i = 0; i < o.layouts; ++i) {
    const fs::path file = layoutFile(o.saveLayouts, i);
    io::TemporaryFile partial(file);
    partial.write(configs[static_cast<std::size_t>(i)] + "\n");
    io::publishOrKeep(partial, file, o.overwrite);
  }
}

// The stress criteria of the gPC MPC (docs/experiments.md): the per-knot bound in every layout,
// reach >= 0.9, the median fallback share; the quadrotor's too: tilt and drop.
void printCriteria(const std::vector<Row>& gpc, double bound, bool spatial) {
  int withinBound = 0, reached = 0, upright = 0, high = 0;
  std::vector<double> shares;
  for (const Row& r : gpc) {
    withinBound += r.maxKnot <= bound;
    reached += r.reach >= 0.9;
    upright += r.tilt < 0.5 * std::numbers::pi;  // false for NaN: printed for 3-D only
    high += r.deepest <= 0.5;
    shares.push_back(fallbackShare(r));
  }
  std::sort(shares.begin(), shares.end());
  const std::size_t h = shares.size() / 2;
  const double median = shares.empty()      ? 0.0
                        : shares.size() % 2 ? shares[h]
                                            : 0.5 * (shares[h - 1] + shares[h]);
  const int k = static_cast<int>(gpc.size());
  std::printf(
      "gpc_mpc_cddp: max knot collision rate <= %.2f in %d of %d layouts, reach >= 0.9 in %d, "
      "median fallback share %.3f\n",
      bound, withinBound, k, reached, median);
  if (spatial)
    std::printf(
        "gpc_mpc_cddp: tilt below 90 deg in %d of %d layouts, within 0.5 m of the goal's "
        "height in %d\n",
        upright, k, high);
}

int run(int argc, char** argv, const apps::CampaignRanks& ranks) {
  const auto parsed = parseOptions(argc, argv);
  if (!parsed) return 0;
  const SweepOptions& o = *parsed;
  std::ifstream in(o.config);
  if (!in) throw apps::UsageError("--config '" + o.config + "' cannot be read");
  nlohmann::json templateJson;
  try {
    templateJson = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    templateJson = nlohmann::json::object();  // readScenario below names the error
  }
  const std::string model = templateModel(templateJson, o.config);
  const apps::Scenario base = apps::readScenario(o.config, model);
  apps::requireAffordable(
      base.spec, o.threads > 0 ? o.threads : tbb::this_task_arena::max_concurrency(), o.force);
  const std::uint64_t realizationSeed =
      o.seed >= 0 ? static_cast<std::uint64_t>(o.seed) : base.seed;
  // A template the generator cannot perturb is found now, before the table starts.
  if (model == "quadrotor") try {
      apps::generateQuadrotorLayout(templateJson, static_cast<std::uint64_t>(o.layoutSeed), 0);
    } catch (const std::invalid_argument& e) {
      throw apps::UsageError("--config '" + o.config + "': " + e.what());
    }

  std::unique_ptr<tbb::global_control> limit;
  if (o.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  static_cast<std::size_t>(o.threads));
  std::atomic<int>& stop = apps::installStopSignals();
  // Over MPI every rank simulates the same campaigns in the same order; rank 0 writes.
  const auto scheduler = ranks.scheduler(o.realizations, &stop);
  auto layoutScenario = [&](int i) {
    const auto seed = static_cast<std::uint64_t>(o.layoutSeed);
    nlohmann::json layout = model == "quadrotor"
                                ? apps::generateQuadrotorLayout(templateJson, seed, i)
                                : apps::generateLayout(templateJson, seed, i);
    // The sweep's R and seed, so that the layout file alone reruns this row.
    layout["realizations"] = o.realizations;
    layout["seed"] = realizationSeed;
    return layout.dump(2);
  };
  if (!ranks.owner()) {
    for (int i = 0; i < o.layouts; ++i) {
      const apps::Scenario scenario =
          apps::parseScenario(layoutScenario(i), model, "layout " + std::to_string(i));
      apps::runExperiment(scenario, o.methods, o.realizations, realizationSeed, false, &stop,
                          nullptr, scheduler.get());
    }
    ranks.stopIfAnyRankStopped(stop);
    return 0;
  }
  io::H5Writer w(o.out);
  w.createGroup("/sweep");
  apps::writeBuildAttributes(w, "scenario_sweep");
  w.setAttribute("/sweep", "layouts", o.layouts);
  w.setAttribute("/sweep", "layout_seed", static_cast<std::int64_t>(o.layoutSeed));
  w.setAttribute("/sweep", "realizations", o.realizations);
  w.setAttribute("/sweep", "seed", static_cast<std::int64_t>(realizationSeed));
  w.setAttribute("/sweep", "template", o.config);
  w.setAttribute("/sweep", "model", model);
  std::map<std::string, std::vector<Row>> rows;
  std::vector<std::string> configs;
  std::printf("%-6s %-13s %7s %22s %24s %7s %8s %9s\n", "layout", "method", "reach",
              "max knot coll. [95% CI]", "trajectory coll. [95% CI]", "issues", "fallback",
              "farthest");
  for (int i = 0; i < o.layouts; ++i) {
    const std::string text = layoutScenario(i);
    configs.push_back(text);
    const apps::Scenario scenario = apps::parseScenario(text, model, "layout " + std::to_string(i));
    TrajectorySink sink;
    const apps::ExperimentResult result = apps::runExperiment(
        scenario, o.methods, o.realizations, realizationSeed, false, &stop, &sink, scheduler.get());
    const std::string g = "/layouts/" + std::to_string(i);
    w.createGroup(g);
    w.setAttribute(g, "config", text);
    if (const auto& guide = scenario.spec.anyGuidePath()) {
      w.writeMatrix(g + "/guide", guide->waypoints().transpose());
      w.setAttribute(g + "/guide", "units", "m");
    }
    for (const auto& m : result.methods) {
      Row row = summarize(m);
      const auto& x = sink.trajectories(m.name);
      measureTrajectories(scenario.spec, x, row);
      rows[m.name].push_back(row);
      const std::size_t knots = static_cast<std::size_t>(scenario.spec.horizon) + 1,
                        n = static_cast<std::size_t>(scenario.spec.model->stateSize());
      w.writeArray(g + "/" + m.name + "/x", {static_cast<std::size_t>(o.realizations), knots, n},
                   x.data());
      w.setAttribute(g + "/" + m.name + "/x", "units", stateUnitsText(*scenario.spec.model));
      char line[256];
      std::snprintf(line, sizeof line,
                    "%-6d %-13s %7.3f %7.3f [%5.3f, %5.3f] %8.3f [%5.3f, %5.3f] %7d %8.3f %9.2f\n",
                    i, m.name.c_str(), row.reach, row.maxKnot, row.maxKnotLow, row.maxKnotHigh,
                    row.collision, row.collisionLow, row.collisionHigh, row.issues,
                    fallbackShare(row), row.farthest);
      std::cout << line << std::flush;
    }
  }
  w.writeStrings("/sweep/config", configs);
  writeColumns(w, rows);
  ranks.stopIfAnyRankStopped(stop);
  w.commit(o.overwrite);
  if (!o.saveLayouts.empty()) saveLayoutFiles(o, configs);
  if (rows.count("gpc_mpc_cddp"))
    printCriteria(rows["gpc_mpc_cddp"], 1.0 - base.spec.probability,
                  base.spec.positions.size() == 3);
  std::printf("wrote %s\n", apps::printable(o.out).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return gpcddp::apps::runCampaignProgram(
      "scenario_sweep", &argc, &argv,
      [&](const gpcddp::apps::CampaignRanks& ranks) { return run(argc, argv, ranks); });
}
