#pragma once
// The command line shared by the experiment programs (wheeled_robot, quadrotor, car, and any
// program over a registered model):
//   --config FILE  --method all|M[,M...] (M: gpc_cddp, gpc_mpc_cddp, mpc_cddp)  --realizations R
//   --seed S
//   --threads T  --out FILE.h5  [--overwrite]
// Bad input: one-line error naming the option or scenario field, exit status 2, no output file.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gpcddp::apps {

/// The experiment programs' validated command line.
struct ExperimentOptions {
  std::string config, out;
  std::vector<std::string> methods;  ///< from --method (all: every method)
  int realizations = -1;             ///< -1: the scenario's
  long long seed = -1;               ///< -1: the scenario's
  int threads = 0;                   ///< 0: all cores
  bool overwrite = false;
  bool force = false;  ///< run even where the resource estimate is above its limit
};

/// The methods of a --method value: "all" (allMethods()) or a comma-separated list of distinct
/// method names, in the order given. Throws UsageError naming the bad entry.
std::vector<std::string> methodsFromOption(const std::string& method);

/// Parses and checks the command line (options, ranges, the output path: writable directory,
/// not an existing file unless --overwrite). nullopt: --help was printed. Bad input throws
/// UsageError naming the option.
std::optional<ExperimentOptions> parseExperimentOptions(int argc, const char* const* argv,
                                                        const std::string& model,
                                                        const std::string& defaultConfig);

/// Runs the experiment program for `model` (a registered model's name); returns the exit code.
int experimentMain(int argc, char** argv, const std::string& model,
                   const std::string& defaultConfig);

}  // namespace gpcddp::apps
