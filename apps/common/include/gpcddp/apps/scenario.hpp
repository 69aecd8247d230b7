#pragma once
// Scenario files (JSON): everything that defines an experiment, read with nlohmann::json and
// validated field by field. Any problem throws UsageError naming the field and its allowed range
// (the apps then exit with status 2 and write nothing). The format is documented in the README
// and by data/wheeled_robot.json, data/quadrotor.json.

#include <cstdint>
#include <filesystem>
#include <string>

#include "gpcddp/apps/experiment_spec.hpp"
#include "gpcddp/apps/usage_error.hpp"

namespace gpcddp::apps {

struct Scenario {
  apps::ExperimentSpec spec;
  int realizations = 100;
  std::uint64_t seed = 1;
  std::filesystem::path source;
};

/// Reads and validates a scenario file; expectedModel (a registered model's name) must match
/// its "model" field (empty: any model).
Scenario readScenario(const std::filesystem::path& path, const std::string& expectedModel);
/// The same from JSON text (for tests and fuzzing); `origin` names it in messages.
Scenario parseScenario(const std::string& text, const std::string& expectedModel,
                       const std::string& origin);

/// The s(p) source as the scenario file spells it ("gaussian", "monte_carlo").
const char* scalingSourceName(apps::ScalingSource source);
/// "sobol" or "random": the spelling of scaling.sampling in scenario files and HDF5 attributes.
const char* germSamplingName(montecarlo::GermSampling sampling);

/// The scenario with every field written out, defaults included, as a scenario file (JSON
/// text): parsing it gives the same experiment (the output files keep it, so that a file can
/// be checked and rerun without its original JSON).
std::string resolvedScenarioJson(const Scenario& scenario);

}  // namespace gpcddp::apps
