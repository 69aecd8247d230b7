#pragma once
// Runs an application binary with arguments and captures its exit status and stderr.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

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

// Runs binary with `signal` already pending when it starts (blocked and raised before exec: the
// pending set and the mask survive exec): the signal is delivered the moment the program unblocks
// it, i.e. as if it had arrived in its first instant. Status: the exit status, or minus the
// number of the signal that ended it.
inline AppOutcome runAppWithPendingSignal(const std::string& binary,
                                          const std::vector<std::string>& args, int signal,
                                          const std::filesystem::path& scratch) {
  const std::string tag = std::to_string(::getpid());
  const auto out = scratch / ("stdout-" + tag + ".txt"), err = scratch / ("stderr-" + tag + ".txt");
  std::vector<char*> argv{const_cast<char*>(binary.c_str())};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int in = ::open("/dev/null", O_RDONLY);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (in < 0 || o < 0 || e < 0 || ::dup2(in, 0) < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0)
      ::_exit(126);
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, signal);
    ::sigprocmask(SIG_BLOCK, &set, nullptr);
    ::kill(::getpid(), signal);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  AppOutcome outcome{WIFEXITED(raw) ? WEXITSTATUS(raw) : -WTERMSIG(raw), slurpFile(out),
                     slurpFile(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return outcome;
}

}  // namespace gpcddp::testing
