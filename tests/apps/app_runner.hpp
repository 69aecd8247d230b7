#pragma once
// Runs an application binary with arguments and captures its exit status and stderr.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace gpcddp::testing {

struct AppOutcome {
  int status = -1;
  std::string stdoutText, stderrText;
};

inline std::filesystem::path scratchDirectory(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::create_directories(dir);
  return dir;
}

// The captures are named by process: ctest runs the tests of one executable as separate
// processes side by side in the same scratch directory, and shared names let one test read
// another's output.
inline std::string slurpFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline AppOutcome runApp(const std::string& binary, const std::string& args,
                         const std::filesystem::path& scratch) {
  const std::string tag = std::to_string(::getpid());
  const auto out = scratch / ("stdout-" + tag + ".txt"), err = scratch / ("stderr-" + tag + ".txt");
  const std::string cmd =
      binary + " " + args + " >" + out.string() + " 2>" + err.string() + " </dev/null";
  const int raw = std::system(cmd.c_str());
  AppOutcome outcome{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurpFile(out), slurpFile(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return outcome;
}

}  // namespace gpcddp::testing
