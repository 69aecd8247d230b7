// Temporary and final output files under a hostile neighbour: symbolic links planted under the
// names a program's temporary files could take, or under its output name, are never written
// through; a finished result whose final name became unusable while it was written is kept
// under a name the program prints, never deleted.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "app_runner.hpp"
#include "gpcddp/io/h5_reader.hpp"

namespace fs = std::filesystem;
using gpcddp::io::H5Reader;
using gpcddp::testing::runApp;
using gpcddp::testing::slurpFile;

// A named namespace, not an anonymous one: the unity build (sanitized CI) joins the files of
// test_app_faults into one translation unit.
namespace temporary_files {

const std::string kRobot = GPCDDP_WHEELED_ROBOT_PATH;
const std::string kSweep = GPCDDP_SCENARIO_SWEEP_PATH;
const std::string kUq = GPCDDP_UQ_QUADRATURE_PATH;
const std::string kVictimText = "someone else's file: must stay as it is\n";

fs::path scratch() {
  return gpcddp::testing::scratchDirectory("gpcddp_test_temporary_files");
}

fs::path freshDirectory(const std::string& name) {
  const fs::path dir = scratch() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

long readNumber(const char* file, long fallback) {
  std::ifstream in(file);
  long value = fallback;
  in >> value;
  return value;
}

// Links to `victim` under every name the programs once used for their temporary files of
// `finalPath` ("<final>.partial-<pid>", "-<pid>-1"), for the next 400 process ids.
void plantLinksAtPredictableNames(const fs::path& finalPath, const fs::path& victim) {
  const long last = readNumber("/proc/sys/kernel/ns_last_pid", ::getpid());
  const long maxPid = readNumber("/proc/sys/kernel/pid_max", 32768);
  for (long i = 1; i <= 400; ++i) {
    const std::string pid = std::to_string((last + i) % maxPid);
    for (const std::string& suffix : {".partial-" + pid, ".partial-" + pid + "-1"})
      fs::create_symlink(victim, finalPath.string() + suffix);
  }
}

// Every entry of dir is one of `outputs` (a regular file) or a planted link still to `victim`.
void expectOnlyOutputsAndPlantedLinks(const fs::path& dir, const std::vector<fs::path>& outputs,
                                      const fs::path& victim) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (std::find(outputs.begin(), outputs.end(), e.path()) != outputs.end()) {
      EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(e.path()))) << e.path();
      continue;
    }
    ASSERT_TRUE(fs::is_symlink(fs::symlink_status(e.path()))) << "left behind: " << e.path();
    EXPECT_EQ(fs::read_symlink(e.path()), victim) << e.path();
  }
}

struct Writer {
  std::string name, binary, args;  // args: OUT and DIR stand for the output and its directory
};

std::string expand(std::string args, const fs::path& out, const fs::path& dir) {
  for (std::size_t at; (at = args.find("OUT")) != std::string::npos;)
    args.replace(at, 3, out.string());
  for (std::size_t at; (at = args.find("DIR")) != std::string::npos;)
    args.replace(at, 3, dir.string());
  return args;
}

const Writer kWriters[] = {
    {"uq_quadrature", kUq, "--family hermite --order 5 --out OUT"},
    {"wheeled_robot", kRobot, "--method gpc_cddp --realizations 1 --threads 1 --out OUT"},
    {"scenario_sweep", kSweep,
     "--method gpc_cddp --layouts 1 --realizations 1 --threads 1 --out OUT --save-layouts DIR"},
};


// A neighbour who can write to the results directory plants links to one of your files under
// the temporary names the next runs would use: the runs write their own files, and the link's
// target keeps its bytes.
TEST(TemporaryFiles, LinksPlantedAtPredictableTemporaryNamesAreNeverWrittenThrough) {
  for (const Writer& w : kWriters) {
    SCOPED_TRACE(w.name);
    const fs::path dir = freshDirectory("planted_" + w.name), victim = scratch() / "victim.txt";
    std::ofstream(victim) << kVictimText;
    const fs::path out = dir / "out.h5", layout = dir / "layout_0.json";
    plantLinksAtPredictableNames(out, victim);
    const bool sweep = w.name == "scenario_sweep";
    if (sweep) plantLinksAtPredictableNames(layout, victim);
    const auto o = runApp(w.binary, expand(w.args, out, dir), scratch());
    EXPECT_EQ(o.status, 0) << o.stderrText;
    EXPECT_TRUE(slurpFile(victim) == kVictimText) << "the link's target was written through";
    if (!fs::is_regular_file(fs::symlink_status(out))) {
      ADD_FAILURE() << out << " is not a regular file";
      continue;
    }
    EXPECT_NO_THROW(H5Reader{out});
    if (sweep) {
      ASSERT_TRUE(fs::is_regular_file(fs::symlink_status(layout)));
      EXPECT_TRUE(nlohmann::json::accept(slurpFile(layout)));
    }
    expectOnlyOutputsAndPlantedLinks(dir, sweep ? std::vector{out, layout} : std::vector{out},
                                     victim);
  }
}

// The output name itself a link to someone else's file: refused without --overwrite (it
// exists); with --overwrite the link is replaced by the result, its target left as it was.
TEST(TemporaryFiles, AnOutputNameThatIsALinkIsReplacedNeverWrittenThrough) {
  for (const Writer& w : kWriters) {
    SCOPED_TRACE(w.name);
    const fs::path dir = freshDirectory("linked_" + w.name), victim = scratch() / "victim2.txt";
    std::ofstream(victim) << kVictimText;
    const fs::path out = dir / "out.h5", layout = dir / "layout_0.json";
    fs::create_symlink(victim, out);
    const bool sweep = w.name == "scenario_sweep";
    if (sweep) fs::create_symlink(victim, layout);
    auto o = runApp(w.binary, expand(w.args, out, dir), scratch());
    EXPECT_EQ(o.status, 2) << o.stderrText;
    EXPECT_NE(o.stderrText.find("exists: pass --overwrite"), std::string::npos) << o.stderrText;
    EXPECT_TRUE(fs::is_symlink(fs::symlink_status(out)));
    o = runApp(w.binary, expand(w.args, out, dir) + " --overwrite", scratch());
    EXPECT_EQ(o.status, 0) << o.stderrText;
    EXPECT_TRUE(slurpFile(victim) == kVictimText) << "the link's target was written through";
    ASSERT_TRUE(fs::is_regular_file(fs::symlink_status(out)));
    EXPECT_NO_THROW(H5Reader{out});
    if (sweep) {
      EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(layout)));
    }
    expectOnlyOutputsAndPlantedLinks(dir, sweep ? std::vector{out, layout} : std::vector{out},
                                     victim);
  }
}

// A directory made at the output name while the run writes (the run is paused with SIGSTOP
// once its temporary file has data, then resumed): the finished result cannot take that name, and
// is kept under the name the run prints; exit 2 without --overwrite (as if the name had existed
// at the start), 1 with it. Nothing else is left behind.
TEST(TemporaryFiles, AFinishedResultIsKeptWhenTheOutputNameBecomesADirectory) {
  for (const bool overwrite : {false, true}) {
    SCOPED_TRACE(overwrite ? "--overwrite" : "no --overwrite");
    const fs::path dir = freshDirectory(overwrite ? "made_dir_overwrite" : "made_dir");
    const fs::path out = dir / "out.h5", err = scratch() / "made_dir.err",
                   code = scratch() / "made_dir.code";
    const std::string run = kRobot + " --method gpc_cddp --realizations 2 --threads 1 --out " +
                            out.string() + (overwrite ? " --overwrite" : "");
    // Paused once its temporary file has data (the start-up probe stays empty), resumed after.
    const std::string script =
        run + " >/dev/null 2>" + err.string() + " & pid=$!; for i in $(seq 3000); do f=$(ls -d " +
        dir.string() +
        "/*.partial-* 2>/dev/null | head -1); [ -n \"$f\" ] && [ -s \"$f\" ] && break; sleep 0.01; "
        "done; kill -STOP $pid; mkdir " +
        out.string() + "; kill -CONT $pid; wait $pid; echo $? >" + code.string();
    ASSERT_EQ(std::system(("bash -c '" + script + "'").c_str()), 0);
    const std::string text = slurpFile(err);
    EXPECT_EQ(std::stoi(slurpFile(code)), overwrite ? 1 : 2) << text;
    EXPECT_TRUE(fs::is_directory(out) && fs::is_empty(out));
    const std::string said = "the finished result is kept in '";
    const std::size_t at = text.find(said);
    ASSERT_NE(at, std::string::npos) << text;
    const fs::path kept =
        text.substr(at + said.size(), text.find('\'', at + said.size()) - at - said.size());
    EXPECT_EQ(kept.parent_path(), dir);
    EXPECT_EQ(kept.filename().string().rfind("out.h5.kept-", 0), 0u) << kept;
    ASSERT_TRUE(fs::is_regular_file(fs::symlink_status(kept))) << text;
    EXPECT_EQ(H5Reader(kept).shape("/gpc_cddp/realizations/x")[0], 2u);
    for (const auto& e : fs::directory_iterator(dir))
      EXPECT_TRUE(e.path() == out || e.path() == kept) << "left behind: " << e.path();
  }
}

}  // namespace temporary_files
