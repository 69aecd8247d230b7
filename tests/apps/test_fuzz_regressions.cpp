// The fuzz corpora and every input a fuzzer ever found (tests/fuzz/regressions), replayed in the
// ordinary build: each must parse or be refused with a UsageError that names a field or option,
// never crash or throw anything else.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "../fuzz/fuzz_input.hpp"
#include "gpcddp/apps/experiment_cli.hpp"
#include "gpcddp/apps/scenario.hpp"

namespace fs = std::filesystem;
using namespace gpcddp::apps;

namespace {

std::vector<std::string> inputs(const std::string& kind) {
  std::vector<std::string> out;
  for (const char* set : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(GPCDDP_FUZZ_DIR) / set / kind;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      std::ifstream in(e.path(), std::ios::binary);
      out.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
  }
  return out;
}

}  // namespace

TEST(FuzzRegressions, ScenarioInputsParseOrAreRefusedWithAUsageError) {
  const auto all = inputs("scenario");
  ASSERT_GE(all.size(), 4u);
  int accepted = 0;
  for (const std::string& data : all) {
    if (data.empty()) continue;
    const std::string model =
        static_cast<unsigned char>(data[0]) % 2 == 0 ? "wheeled_robot" : "quadrotor";
    try {
      const Scenario sc = parseScenario(data.substr(1), model, "regression");
      EXPECT_EQ(sc.spec.x0.size(), sc.spec.model->stateSize());
      ++accepted;
    } catch (const UsageError& e) {
      EXPECT_GT(std::string(e.what()).size(), 10u);
    }
  }
  EXPECT_GE(accepted, 2);  // the two shipped scenario files are in the corpus
}

TEST(FuzzRegressions, CommandLineInputsParseOrAreRefusedWithAUsageError) {
  const auto all = inputs("command_line");
  ASSERT_GE(all.size(), 2u);
  for (const std::string& data : all) {
    const std::vector<std::string> args =
        gpcddp::fuzz::commandLineFromBytes(data.data(), data.size(), "wheeled_robot");
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    try {
      (void)parseExperimentOptions(static_cast<int>(argv.size()), argv.data(), "wheeled_robot",
                                   "/nonexistent/scenario.json");
    } catch (const UsageError& e) {
      EXPECT_GT(std::string(e.what()).size(), 5u);
    }
  }
}
