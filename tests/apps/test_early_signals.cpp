// A stop signal in a program's first instant, before it has read its options: every program
// (the experiments, the sweep, the tools) ends with 128 + the signal, says so, and leaves no
// file, as a stop later in the run does. The signal is pending when the program starts
// (runAppWithPendingSignal): no timing involved.
#include <gtest/gtest.h>

#include <csignal>
#include <string>
#include <vector>

#include "app_runner.hpp"

namespace fs = std::filesystem;
using gpcddp::testing::runAppWithPendingSignal;

// A named namespace, not an anonymous one: the unity build (sanitized CI) joins the files of
// test_app_faults into one translation unit.
namespace early_signals {

const fs::path kData = GPCDDP_DATA_DIR;

fs::path scratch() {
  return gpcddp::testing::scratchDirectory("gpcddp_test_early_signals");
}

struct Program {
  std::string name, binary;
  std::vector<std::string> args;  // "OUT" stands for an output file in the run's directory
};

std::vector<Program> programs() {
  const std::string robot = (kData / "wheeled_robot.json").string();
  return {
      {"wheeled_robot",
       GPCDDP_WHEELED_ROBOT_PATH,
       {"--method", "gpc_cddp", "--realizations", "1", "--out", "OUT"}},
      {"quadrotor",
       GPCDDP_QUADROTOR_PATH,
       {"--method", "gpc_cddp", "--realizations", "1", "--out", "OUT"}},
      {"car", GPCDDP_CAR_PATH, {"--method", "gpc_cddp", "--realizations", "1", "--out", "OUT"}},
      {"scenario_sweep",
       GPCDDP_SCENARIO_SWEEP_PATH,
       {"--method", "gpc_cddp", "--layouts", "1", "--realizations", "1", "--out", "OUT"}},
      {"uq_quadrature",
       GPCDDP_UQ_QUADRATURE_PATH,
       {"--family", "hermite", "--order", "5", "--out", "OUT"}},
      {"solver_convergence",
       GPCDDP_SOLVER_CONVERGENCE_PATH,
       {"--config", robot, "--perturbations", "0"}},
      {"gpc_quadrature_study", GPCDDP_GPC_QUADRATURE_STUDY_PATH, {"--degree", "1"}},
      {"quadrature_comparison",
       GPCDDP_QUADRATURE_COMPARISON_PATH,
       {"--config", robot, "--rules", "tensor:3", "--samples", "1000"}},
  };
}


TEST(EarlySignals, ASignalAtTheStartEndsEveryProgramWithItsStatusAndNoFile) {
  const struct {
    int number;
    const char* name;
  } signals[] = {
      {SIGINT, "SIGINT"}, {SIGQUIT, "SIGQUIT"}, {SIGTERM, "SIGTERM"}, {SIGHUP, "SIGHUP"}};
  for (const Program& p : programs()) {
    for (const auto& s : signals) {
      SCOPED_TRACE(p.name + " " + s.name);
      const fs::path dir = scratch() / (p.name + "_" + s.name);
      fs::remove_all(dir);
      fs::create_directories(dir);
      std::vector<std::string> args = p.args;
      for (auto& a : args)
        if (a == "OUT") a = (dir / "out.h5").string();
      const auto o = runAppWithPendingSignal(p.binary, args, s.number, scratch());
      EXPECT_EQ(o.status, 128 + s.number) << o.stderrText;
      EXPECT_NE(o.stderrText.find(p.name + ": interrupted (" + s.name + ")"), std::string::npos)
          << o.stderrText;
      EXPECT_TRUE(fs::is_empty(dir)) << fs::directory_iterator(dir)->path();
      fs::remove_all(dir);
    }
  }
}

}  // namespace early_signals
