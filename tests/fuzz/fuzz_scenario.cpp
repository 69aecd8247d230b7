// libFuzzer target: the scenario-file reader. The first byte picks the program's model
// (even: wheeled_robot, odd: quadrotor), the rest is the file's text. Any input must either
// parse into a valid scenario or be refused with a UsageError; any other exception, a crash or a
// sanitizer report is a bug.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "gpcddp/apps/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string model = data[0] % 2 == 0 ? "wheeled_robot" : "quadrotor";
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const gpcddp::apps::Scenario sc = gpcddp::apps::parseScenario(text, model, "fuzz");
    // What the reader accepts must be consistent: sizes match the model, numbers are finite.
    const auto& s = sc.spec;
    if (s.x0.size() != s.model->stateSize() || s.goal.size() != s.model->stateSize() ||
        !s.x0.allFinite() || !s.goal.allFinite() || s.predictionHorizon > s.horizon ||
        !(s.dt > 0.0) || !std::isfinite(s.probability))
      std::abort();
  } catch (const gpcddp::apps::UsageError&) {
  }
  return 0;
}
