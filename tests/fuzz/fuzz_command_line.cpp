// libFuzzer target: the experiment programs' command line. The input is split into arguments at
// NUL and newline bytes. Any argument list must either parse or be refused with a UsageError.
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "gpcddp/apps/experiment_cli.hpp"
#include "gpcddp/apps/usage_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::string> args = gpcddp::fuzz::commandLineFromBytes(
      reinterpret_cast<const char*>(data), size, "wheeled_robot");
  if (args.size() > 64) return 0;
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    // --help prints and returns nullopt; everything else parses or throws UsageError.
    (void)gpcddp::apps::parseExperimentOptions(static_cast<int>(argv.size()), argv.data(),
                                               "wheeled_robot", "/nonexistent/scenario.json");
  } catch (const gpcddp::apps::UsageError&) {
  }
  return 0;
}
