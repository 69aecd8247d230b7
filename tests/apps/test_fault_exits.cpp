// Faults of the environment that used to kill the programs or blur their exit status: a
// file-size limit (ulimit -f, SIGXFSZ) fails the run cleanly (exit 1, one message, no file, no
// temporary file); a full standard output after the file was published says so and that the
// file is complete (exit 3), distinct from a failed run.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "app_runner.hpp"
#include "gpcddp/io/h5_reader.hpp"

namespace fs = std::filesystem;
using gpcddp::io::H5Reader;
using gpcddp::testing::runApp;

// A named namespace, not an anonymous one: the unity build (sanitized CI) joins the files of
// test_app_faults into one translation unit.
namespace fault_exits {

const std::string kRobot = GPCDDP_WHEELED_ROBOT_PATH;
const std::string kSweep = GPCDDP_SCENARIO_SWEEP_PATH;
const std::string kUq = GPCDDP_UQ_QUADRATURE_PATH;
const std::string kStudy = GPCDDP_GPC_QUADRATURE_STUDY_PATH;

fs::path scratch() {
  return gpcddp::testing::scratchDirectory("gpcddp_test_fault_exits");
}

fs::path freshDirectory(const std::string& name) {
  const fs::path dir = scratch() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct Writer {
  std::string name, binary, args;  // the output's directory follows
};

// Each writes well beyond 16 KiB.
const Writer kWriters[] = {
    {"uq_quadrature", kUq, "--family hermite --order 10000 --out "},
    {"wheeled_robot", kRobot, "--method gpc_cddp --realizations 10 --threads 1 --out "},
    {"scenario_sweep", kSweep,
     "--method gpc_cddp --layouts 1 --realizations 10 --threads 1 --out "},
};

// Runs `command` under bash (for ulimit and the redirections of the program's own stdout).
gpcddp::testing::AppOutcome runUnderBash(const std::string& command) {
  return runApp("bash -c", "'" + command + "'", scratch());
}


// SIGXFSZ's default action kills the program where a write crosses the limit, its temporary file
// left behind: the programs ignore it, so that the write fails (EFBIG) and the run fails cleanly.
TEST(FaultExits, AFileSizeLimitFailsTheRunCleanlyWithoutAnyFile) {
  for (const Writer& w : kWriters) {
    SCOPED_TRACE(w.name);
    const fs::path dir = freshDirectory("limit_" + w.name);
    const std::string out = (dir / "out.h5").string();
    const auto o = runUnderBash(
        "ulimit -f 16; exec " + w.binary + " " + w.args + out +
        (w.name == "scenario_sweep" ? " --save-layouts " + dir.string() : std::string()));
    EXPECT_EQ(o.status, 1) << o.stderrText;
    EXPECT_NE(o.stderrText.find(w.name + ": failed: "), std::string::npos) << o.stderrText;
    EXPECT_NE(o.stderrText.find("File too large"), std::string::npos) << o.stderrText;
    EXPECT_EQ(std::count(o.stderrText.begin(), o.stderrText.end(), '\n'), 1) << o.stderrText;
    EXPECT_TRUE(fs::is_empty(dir)) << fs::directory_iterator(dir)->path();
  }
}

// Standard output on a full device (> /dev/full): the file is published first, then the summary
// cannot be printed. Exit 3 and a message that says both; the file is complete.
TEST(FaultExits, AFullStandardOutputAfterThePublishedFileSaysTheFileIsComplete) {
  for (const Writer& w : kWriters) {
    SCOPED_TRACE(w.name);
    const fs::path dir = freshDirectory("stdout_" + w.name), out = dir / "out.h5";
    const auto o = runUnderBash("exec " + w.binary + " " + w.args + out.string() + " >/dev/full");
    EXPECT_EQ(o.status, 3) << o.stderrText;
    EXPECT_NE(o.stderrText.find(w.name + ": error: cannot write to standard output"),
              std::string::npos)
        << o.stderrText;
    const std::string path = out.string();
    EXPECT_NE(o.stderrText.find("'" + path + "' is complete"), std::string::npos) << o.stderrText;
    ASSERT_TRUE(fs::is_regular_file(out));
    const H5Reader r(out);
    const std::string dataset = w.name == "uq_quadrature"   ? "/nodes"
                                : w.name == "wheeled_robot" ? "/gpc_cddp/realizations/x"
                                                            : "/layouts/0/gpc_cddp/x";
    EXPECT_EQ(r.shape(dataset)[0], w.name == "uq_quadrature" ? 10000u : 10u);
    for (const auto& e : fs::directory_iterator(dir))
      EXPECT_EQ(e.path(), out) << "left behind: " << e.path();
  }
  // A program that writes no file: a failure like any other (exit 1).
  const auto o = runUnderBash("exec " + kStudy + " --degree 1 >/dev/full");
  EXPECT_EQ(o.status, 1) << o.stderrText;
  EXPECT_NE(o.stderrText.find("cannot write to standard output"), std::string::npos)
      << o.stderrText;
}

}  // namespace fault_exits
