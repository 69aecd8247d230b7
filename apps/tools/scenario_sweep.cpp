// scenario_sweep: the stress suite of the wheeled robot. Generates K seeded layouts (obstacles
// across the straight line, goals in every direction; apps/layout_generator.hpp), runs all three
// methods on each with R realizations, and writes one HDF5 table (per layout and method: reach,
// the largest per-knot collision rate with its Clopper-Pearson interval, the trajectory
// collision probability with its interval, issues, cycle outcomes) plus every layout's scenario
// and trajectories for figures (apps/plot_sweep.py).
//
//   scenario_sweep [--config TEMPLATE] [--layouts K] [--layout-seed L] [--realizations R]
//                  [--seed S] [--threads T] [--out FILE.h5] [--overwrite] [--save-layouts DIR]

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <unistd.h>
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "gpcddp/apps/build_info.hpp"
#include "gpcddp/apps/campaign_ranks.hpp"
#include "gpcddp/apps/experiment.hpp"
#include "gpcddp/apps/layout_generator.hpp"
#include "gpcddp/apps/resource_estimate.hpp"
#include "gpcddp/apps/stop_signals.hpp"
#include "gpcddp/io/h5_writer.hpp"
#include "gpcddp/io/publish_file.hpp"
#include "gpcddp/montecarlo/clopper_pearson.hpp"

namespace {

using namespace gpcddp;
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
};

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

fs::path layoutFile(const std::string& dir, int index) {
  return fs::path(dir) / ("layout_" + std::to_string(index) + ".json");
}

int run(int argc, char** argv, const apps::CampaignRanks& ranks) {
  CLI::App app{"Stress suite: all three methods on seeded robot layouts with blocked paths"};
  std::string config = GPCDDP_DATA_DIR "/wheeled_robot.json", out = "results/scenario_sweep.h5",
              saveLayouts;
  int layouts = 20, realizations = 100, threads = 0;
  long long layoutSeed = 1, seed = -1;
  bool overwrite = false, force = false;
  app.add_option("--config", config, "template scenario (JSON)")->capture_default_str();
  app.add_option("--layouts", layouts, "number of layouts K >= 1")
      ->capture_default_str()
      ->check(gpcddp::apps::integerInRange(1, 10000));
  app.add_option("--layout-seed", layoutSeed, "seed of the layouts (>= 0)")
      ->capture_default_str()
      ->check(gpcddp::apps::integerInRange(0, 9223372036854775807LL));
  app.add_option("--realizations", realizations, "realizations R >= 1 per layout")
      ->capture_default_str()
      ->check(gpcddp::apps::integerInRange(1, 100000000));
  app.add_option("--seed", seed, "seed of the realizations (default: the template's)")
      ->check(gpcddp::apps::integerInRange(0, 9223372036854775807LL));
  app.add_option("--threads", threads, "worker threads T >= 1 (default: all cores)")
      ->check(gpcddp::apps::integerInRange(1, 1024));
  app.add_option("--out", out, "output HDF5 file")->capture_default_str();
  app.add_flag("--overwrite", overwrite, "replace an existing output file");
  app.add_flag("--force", force,
               "run even where the memory or time estimate is above its limit "
               "(docs/testing.md)");
  app.add_option("--save-layouts", saveLayouts, "also write each layout's scenario file here");
  if (!apps::parseCommandLine(app, argc, argv)) return 0;
  if (layouts < 1 || layouts > 10000)
    throw apps::UsageError("--layouts " + std::to_string(layouts) + " is out of range: 1..10000");
  if (realizations < 1)
    throw apps::UsageError("--realizations " + std::to_string(realizations) +
                           " is out of range: must be >= 1");
  if (layoutSeed < 0) throw apps::UsageError("--layout-seed must be >= 0");
  if (app.count("--seed") && seed < 0) throw apps::UsageError("--seed must be >= 0");
  if (app.count("--threads") && threads < 1) throw apps::UsageError("--threads must be >= 1");
  apps::requireWritableOutput("--out", out);
  if (!overwrite && apps::pathExists(out))
    throw apps::UsageError("--out '" + out + "' exists: pass --overwrite to replace it");
  if (app.count("--save-layouts")) {
    if (saveLayouts.empty() || !fs::is_directory(saveLayouts))
      throw apps::UsageError("--save-layouts '" + saveLayouts + "' is not a directory");
    // A directory where no file can be created is found now, not after the sweep.
    apps::requireWritableOutput("--save-layouts", layoutFile(saveLayouts, 0));
    for (int i = 0; i < layouts; ++i)
      if (!overwrite && apps::pathExists(layoutFile(saveLayouts, i)))
        throw apps::UsageError("--save-layouts: '" + layoutFile(saveLayouts, i).string() +
                               "' exists: pass --overwrite to replace it");
  }
  const apps::Scenario base = apps::readScenario(config, "wheeled_robot");
  apps::requireAffordable(base.spec,
                          threads > 0 ? threads : tbb::this_task_arena::max_concurrency(), force);
  std::ifstream in(config);
  const nlohmann::json templateJson = nlohmann::json::parse(in);
  const std::uint64_t realizationSeed = seed >= 0 ? static_cast<std::uint64_t>(seed) : base.seed;

  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  static_cast<std::size_t>(threads));
  std::atomic<int>& stop = apps::installStopSignals();
  // Over MPI every rank simulates the same campaigns in the same order; rank 0 writes.
  const auto scheduler = ranks.scheduler(realizations, &stop);
  auto layoutScenario = [&](int i) {
    nlohmann::json layout =
        apps::generateLayout(templateJson, static_cast<std::uint64_t>(layoutSeed), i);
    // The sweep's R and seed, so that the layout file alone reruns this row.
    layout["realizations"] = realizations;
    layout["seed"] = realizationSeed;
    return layout.dump(2);
  };
  if (!ranks.owner()) {
    for (int i = 0; i < layouts; ++i) {
      const apps::Scenario scenario =
          apps::parseScenario(layoutScenario(i), "wheeled_robot", "layout " + std::to_string(i));
      apps::runExperiment(scenario, apps::allMethods(), realizations, realizationSeed, false, &stop,
                          nullptr, scheduler.get());
    }
    ranks.stopIfAnyRankStopped(stop);
    return 0;
  }
  io::H5Writer w(out);
  w.createGroup("/sweep");
  apps::writeBuildAttributes(w, "scenario_sweep");
  w.setAttribute("/sweep", "layouts", layouts);
  w.setAttribute("/sweep", "layout_seed", static_cast<std::int64_t>(layoutSeed));
  w.setAttribute("/sweep", "realizations", realizations);
  w.setAttribute("/sweep", "seed", static_cast<std::int64_t>(realizationSeed));
  w.setAttribute("/sweep", "template", config);
  const std::vector<std::string>& methods = apps::allMethods();
  std::map<std::string, std::vector<Row>> rows;
  std::vector<std::string> configs;
  std::printf("%-6s %-13s %7s %22s %24s %7s\n", "layout", "method", "reach",
              "max knot coll. [95% CI]", "trajectory coll. [95% CI]", "issues");
  for (int i = 0; i < layouts; ++i) {
    const std::string text = layoutScenario(i);
    configs.push_back(text);
    const apps::Scenario scenario =
        apps::parseScenario(text, "wheeled_robot", "layout " + std::to_string(i));
    TrajectorySink sink;
    const apps::ExperimentResult result = apps::runExperiment(
        scenario, methods, realizations, realizationSeed, false, &stop, &sink, scheduler.get());
    const std::string g = "/layouts/" + std::to_string(i);
    w.createGroup(g);
    w.setAttribute(g, "config", text);
    if (const auto& guide = scenario.spec.anyGuidePath()) {
      w.writeMatrix(g + "/guide", guide->waypoints().transpose());
      w.setAttribute(g + "/guide", "units", "m");
    }
    for (const auto& m : result.methods) {
      const Row row = summarize(m);
      rows[m.name].push_back(row);
      const auto& x = sink.trajectories(m.name);
      const std::size_t knots = static_cast<std::size_t>(scenario.spec.horizon) + 1, n = 3;
      w.writeArray(g + "/" + m.name + "/x", {static_cast<std::size_t>(realizations), knots, n},
                   x.data());
      w.setAttribute(g + "/" + m.name + "/x", "units", "m, m, rad (x, y, theta)");
      char line[256];
      std::snprintf(line, sizeof line,
                    "%-6d %-13s %7.3f %7.3f [%5.3f, %5.3f] %8.3f [%5.3f, %5.3f] %7d\n", i,
                    m.name.c_str(), row.reach, row.maxKnot, row.maxKnotLow, row.maxKnotHigh,
                    row.collision, row.collisionLow, row.collisionHigh, row.issues);
      std::cout << line << std::flush;
    }
  }
  w.writeStrings("/sweep/config", configs);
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
  ranks.stopIfAnyRankStopped(stop);
  w.commit(overwrite);
  // Only a finished sweep leaves layout files, each written whole under a temporary name.
  if (!saveLayouts.empty())
    for (int i = 0; i < layouts; ++i) {
      const fs::path file = layoutFile(saveLayouts, i);
      const fs::path partial = file.string() + ".partial-" + std::to_string(::getpid());
      {
        std::ofstream f(partial);
        f << configs[static_cast<std::size_t>(i)] << "\n";
        if (!f.flush()) throw std::runtime_error("cannot write " + partial.string());
      }
      if (!io::publishFile(partial, file, overwrite))
        throw apps::UsageError("'" + file.string() +
                               "' appeared while the sweep ran and is left as it is (no "
                               "--overwrite): this layout is kept in '" +
                               partial.string() + "'");
    }
  // The stress criteria of the gPC MPC.
  const double bound = 1.0 - base.spec.probability;
  int withinBound = 0, reached = 0;
  for (const Row& r : rows["gpc_mpc_cddp"]) {
    withinBound += r.maxKnot <= bound;
    reached += r.reach >= 0.8;
  }
  std::printf(
      "gpc_mpc_cddp: max knot collision rate <= %.2f in %d of %d layouts, reach >= 0.8 in %d\n"
      "wrote %s\n",
      bound, withinBound, layouts, reached, apps::printable(out).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return gpcddp::apps::runCampaignProgram(
      "scenario_sweep", &argc, &argv,
      [&](const gpcddp::apps::CampaignRanks& ranks) { return run(argc, argv, ranks); });
}
