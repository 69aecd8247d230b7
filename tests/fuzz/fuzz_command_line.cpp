// libFuzzer target: the experiment programs' command line. The input is split into arguments at
// NUL and newline bytes. Any argument list must either parse or be refused with a UsageError.
#include <cstdint>
#include <string>
#include <vector>

#include "gpcddp/apps/experiment_cli.hpp"
#include "gpcddp/apps/usage_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args{"wheeled_robot"};
  std::string current;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\0' || c == '\n') {
      args.push_back(current);
      current.clear();
    } else {
      current.push_back(c);
    }
  }
  if (!current.empty()) args.push_back(current);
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
