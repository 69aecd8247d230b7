#include "gpcddp/apps/experiment_cli.hpp"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <filesystem>
#include <iostream>
#include <memory>

#include "gpcddp/apps/campaign_ranks.hpp"
#include "gpcddp/apps/experiment.hpp"
#include "gpcddp/apps/experiment_writer.hpp"
#include "gpcddp/apps/resource_estimate.hpp"
#include "gpcddp/apps/stop_signals.hpp"

namespace gpcddp::apps {

std::vector<std::string> methodsFromOption(const std::string& method) {
  if (method == "all") return allMethods();
  // A comma-separated list, run in the order given.
  std::vector<std::string> methods;
  std::size_t start = 0;
  while (start <= method.size()) {
    const std::size_t comma = std::min(method.find(',', start), method.size());
    const std::string name = method.substr(start, comma - start);
    if (name == "all")
      throw UsageError("--method all stands alone: not in a list with other methods");
    if (std::find(allMethods().begin(), allMethods().end(), name) == allMethods().end())
      throw UsageError("--method '" + name +
                       "' is unknown: allowed all, or a comma-separated list of gpc_cddp, "
                       "gpc_mpc_cddp, mpc_cddp");
    if (std::find(methods.begin(), methods.end(), name) != methods.end())
      throw UsageError("--method '" + name + "' is given twice");
    methods.push_back(name);
    start = comma + 1;
  }
  return methods;
}

std::optional<ExperimentOptions> parseExperimentOptions(int argc, const char* const* argv,
                                                        const std::string& model,
                                                        const std::string& defaultConfig) {
  CLI::App app{"gpcddp: the " + model +
               " experiment (gPC CDDP, gPC MPC CDDP, MPC CDDP) from a scenario file"};
  ExperimentOptions o;
  std::string method = "all";
  o.config = defaultConfig;
  o.out = "results/" + model + ".h5";
  app.add_option("--config", o.config, "scenario file (JSON)")->capture_default_str();
  app.add_option("--method", method,
                 "all, or a comma-separated list of gpc_cddp, gpc_mpc_cddp, mpc_cddp")
      ->capture_default_str();
  app.add_option("--realizations", o.realizations,
                 "closed-loop realizations R >= 1 (default: the scenario's)")
      ->check(gpcddp::apps::integerInRange(1, 100000000));
  app.add_option("--seed", o.seed, "random seed S >= 0 (default: the scenario's)")
      ->check(gpcddp::apps::integerInRange(0, 9223372036854775807LL));
  app.add_option("--threads", o.threads, "worker threads T >= 1 (default: all cores)")
      ->check(gpcddp::apps::integerInRange(1, 1024));
  app.add_option("--out", o.out, "output HDF5 file")->capture_default_str();
  app.add_flag("--overwrite", o.overwrite, "replace an existing output file");
  app.add_flag("--force", o.force,
               "run even where the memory or time estimate is above its limit "
               "(docs/testing.md)");
  if (!parseCommandLine(app, argc, argv)) return std::nullopt;
  o.methods = methodsFromOption(method);
  if (app.count("--realizations") && o.realizations < 1)
    throw UsageError("--realizations " + std::to_string(o.realizations) +
                     " is out of range: must be >= 1");
  if (app.count("--seed") && o.seed < 0) throw UsageError("--seed must be >= 0");
  if (app.count("--threads") && o.threads < 1)
    throw UsageError("--threads " + std::to_string(o.threads) + " is out of range: must be >= 1");
  // The default output directory is made on first use (a fresh clone has none); a directory
  // given with --out must exist.
  if (!app.count("--out")) std::filesystem::create_directories("results");
  requireWritableOutput("--out", o.out);
  requireNotInput("--out", o.out, "--config", o.config);
  if (!o.overwrite && pathExists(o.out))
    throw UsageError("--out '" + o.out + "' exists: pass --overwrite to replace it");
  return o;
}

namespace {

int run(int argc, char** argv, const std::string& model, const std::string& defaultConfig,
        const CampaignRanks& ranks) {
  const std::optional<ExperimentOptions> parsed =
      parseExperimentOptions(argc, argv, model, defaultConfig);
  if (!parsed) return 0;
  const ExperimentOptions& o = *parsed;
  const std::vector<std::string>& methods = o.methods;
  const Scenario scenario = readScenario(o.config, model);
  const int realizations = o.realizations > 0 ? o.realizations : scenario.realizations;
  requireAffordable(scenario.spec,
                    o.threads > 0 ? o.threads : tbb::this_task_arena::max_concurrency(), o.force,
                    methods);
  const std::uint64_t seed = o.seed >= 0 ? static_cast<std::uint64_t>(o.seed) : scenario.seed;

  std::unique_ptr<tbb::global_control> limit;
  if (o.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  static_cast<std::size_t>(o.threads));
  std::atomic<int>& stop = installStopSignals();
  // Rank 0 writes (under a temporary name until finished); every rank simulates.
  std::unique_ptr<ExperimentWriter> writer;
  if (ranks.owner())
    writer = std::make_unique<ExperimentWriter>(o.out, scenario, realizations, seed);
  const auto scheduler = ranks.scheduler(realizations, &stop);
  const ExperimentResult result = runExperiment(
      scenario, methods, realizations, seed, ranks.owner(), &stop, writer.get(), scheduler.get());
  ranks.stopIfAnyRankStopped(stop);
  if (!writer) return 0;
  writer->finish(result, o.overwrite);
  std::cout << summaryTable(result) << "wrote " << printable(o.out) << "\n";
  return 0;
}

}  // namespace

int experimentMain(int argc, char** argv, const std::string& model,
                   const std::string& defaultConfig) {
  return runCampaignProgram(model, &argc, &argv, [&](const CampaignRanks& ranks) {
    return run(argc, argv, model, defaultConfig, ranks);
  });
}

}  // namespace gpcddp::apps
