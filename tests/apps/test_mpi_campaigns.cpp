// Campaigns over MPI ranks (GPCDDP_WITH_MPI): mpirun with 2 and 3 ranks writes the datasets of
// a one-process run bit for bit (the realizations are handed out dynamically, folded on rank 0
// in order); a SIGTERM to one rank stops every rank with no file; a rank killed outright leaves
// no file under the final name.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app_runner.hpp"
#include "gpcddp/io/h5_reader.hpp"

namespace fs = std::filesystem;
using gpcddp::io::H5Reader;
using gpcddp::testing::runApp;

namespace {

#ifdef GPCDDP_MPIRUN
const std::string kMpiRobot = GPCDDP_WHEELED_ROBOT_PATH;

fs::path mpiScratch() {
  return gpcddp::testing::scratchDirectory("gpcddp_mpi_tests");
}

// mpirun with K ranks, oversubscribed (more ranks than cores is fine here), as root if need be.
std::string mpirun(int ranks) {
  return std::string(GPCDDP_MPIRUN) + " -np " + std::to_string(ranks) + " --oversubscribe" +
         (::geteuid() == 0 ? " --allow-run-as-root" : "");
}

TEST(MpiCampaigns, AnyRankCountWritesTheOneProcessDatasets) {
  const std::string args = " --realizations 30 --seed 5 --threads 1 --overwrite --out ";
  const fs::path one = mpiScratch() / "one.h5";
  ASSERT_EQ(runApp(kMpiRobot, args + one.string(), mpiScratch()).status, 0);
  const H5Reader reference(one);
  for (int ranks : {2, 3}) {
    SCOPED_TRACE(std::to_string(ranks) + " ranks");
    const fs::path out = mpiScratch() / ("ranks" + std::to_string(ranks) + ".h5");
    const auto o = runApp(mpirun(ranks) + " " + kMpiRobot, args + out.string(), mpiScratch());
    ASSERT_EQ(o.status, 0) << o.stderrText;
    // One summary, from rank 0.
    EXPECT_EQ(o.stdoutText.find("gpc_mpc_cddp"), o.stdoutText.rfind("gpc_mpc_cddp"));
    const H5Reader r(out);
    for (const char* m : {"gpc_cddp", "gpc_mpc_cddp", "mpc_cddp"}) {
      const std::string g = std::string("/") + m;
      for (const char* d : {"/realizations/x", "/realizations/u", "/realizations/params",
                            "/summary/knot_collision_rate"})
        EXPECT_EQ(r.readFlat(g + d), reference.readFlat(g + d)) << g + d;
      for (const char* d : {"/realizations/status", "/realizations/collided"})
        EXPECT_EQ(r.readIntegers(g + d), reference.readIntegers(g + d)) << g + d;
      for (const char* a : {"reach_rate", "collision_prob", "max_knot_collision_rate"})
        EXPECT_EQ(r.readDoubleAttribute(g + "/summary", a),
                  reference.readDoubleAttribute(g + "/summary", a))
            << g << " " << a;
    }
    EXPECT_EQ(r.readIntegers("/gpc_mpc_cddp/realizations/cycle_outcome"),
              reference.readIntegers("/gpc_mpc_cddp/realizations/cycle_outcome"));
    for (const char* d :
         {"/gpc_cddp/plan/coeffs", "/gpc_cddp/plan/s_p", "/gpc_cddp/summary/coverage",
          "/gpc_mpc_cddp/cycles/mean", "/gpc_mpc_cddp/cycles/cov"})
      EXPECT_EQ(r.readFlat(d), reference.readFlat(d)) << d;
    fs::remove(out);
  }
  fs::remove(one);
}

// Starts a two-rank campaign in the background, signals one rank (rank `rank`, found by the
// MPI environment of the processes running with this output name) after `delay` seconds, and
// waits: the outcome of mpirun.
gpcddp::testing::AppOutcome signalOneRank(const fs::path& out, const std::string& signal,
                                          int rank) {
  const fs::path script = mpiScratch() / ("signal-" + std::to_string(::getpid()) + ".sh");
  std::ofstream(script) << mpirun(2) << " " << kMpiRobot
                        << " --realizations 2000 --seed 1 --threads 1 --out " << out.string()
                        << " &\njob=$!\nsleep 4\n"
                        << "for p in $(pgrep -f -- '--out " << out.string() << "'); do\n"
                        << "  if tr '\\0' '\\n' < /proc/$p/environ 2>/dev/null | "
                        << "grep -qx OMPI_COMM_WORLD_RANK=" << rank << "; then kill -" << signal
                        << " $p; fi\ndone\nwait $job\n";
  const auto outcome = runApp("sh " + script.string(), "", mpiScratch());
  fs::remove(script);
  return outcome;
}

TEST(MpiCampaigns, ASignalToOneRankStopsAllWithNoFile) {
  for (int rank : {1, 0}) {
    SCOPED_TRACE("SIGTERM to rank " + std::to_string(rank));
    const fs::path out = mpiScratch() / ("term" + std::to_string(rank) + ".h5");
    fs::remove(out);
    const auto o = signalOneRank(out, "TERM", rank);
    EXPECT_EQ(o.status, 128 + 15) << o.stderrText;
    EXPECT_NE(o.stderrText.find("interrupted (SIGTERM): stopped, no output written"),
              std::string::npos)
        << o.stderrText;
    EXPECT_FALSE(fs::exists(out));
    for (const auto& entry : fs::directory_iterator(mpiScratch()))  // nor a temporary one
      EXPECT_EQ(entry.path().filename().string().find(out.filename().string() + ".partial"),
                std::string::npos)
          << entry.path();
  }
}

TEST(MpiCampaigns, ARankKilledMidRunLeavesNoFileUnderTheFinalName) {
  const fs::path out = mpiScratch() / "killed.h5";
  fs::remove(out);
  const auto o = signalOneRank(out, "KILL", 1);
  EXPECT_NE(o.status, 0);
  EXPECT_FALSE(fs::exists(out));
  // A temporary file may remain where rank 0 had no time to remove it.
  for (const auto& entry : fs::directory_iterator(mpiScratch()))
    if (entry.path().filename().string().rfind("killed.h5.partial", 0) == 0)
      fs::remove(entry.path());
}
#else
TEST(MpiCampaigns, NeedsMpi) {
  GTEST_SKIP() << "built without GPCDDP_WITH_MPI";
}
#endif

}  // namespace
