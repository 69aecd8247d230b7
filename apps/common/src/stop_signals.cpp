#include "gpcddp/apps/stop_signals.hpp"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstring>

#include "gpcddp/io/signal_cleanup.hpp"

namespace gpcddp::apps {
namespace {

constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

enum Phase : int { kNone = 0, kImmediate = 1, kRecording = 2 };

std::atomic<int> phase{kNone};
std::atomic<int> stopSignal{0};
char programName[64] = "gpcddp";  // written before the handlers are installed

// Async-signal-safe: write(2) of "<program>: interrupted (SIGxxx): stopped, no output written".
void sayInterrupted(int signal) {
  char line[160];
  std::size_t n = 0;
  auto add = [&](const char* text) {
    for (; *text != '\0' && n < sizeof line; ++text) line[n++] = *text;
  };
  add(programName);
  add(": interrupted (");
  add(stopSignalName(signal));
  add("): stopped, no output written\n");
  [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, line, n);
}

extern "C" void onStopSignal(int signal) {
  if (phase.load() == kRecording) {
    stopSignal.store(signal);
    std::signal(signal, SIG_DFL);
    return;
  }
  io::removeRegisteredFilesForSignal();
  sayInterrupted(signal);
  ::_exit(128 + signal);
}

void installHandlers() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigset_t stops;
  sigemptyset(&stops);
  for (int s : kStopSignals) {
    ::sigaction(s, &action, nullptr);
    sigaddset(&stops, s);
  }
  ::sigprocmask(SIG_UNBLOCK, &stops, nullptr);
}

}  // namespace

void installStartupSignals(const std::string& program) {
  int expected = kNone;
  if (!phase.compare_exchange_strong(expected, kImmediate)) return;
  const std::size_t n = std::min(program.size(), sizeof programName - 1);
  std::memcpy(programName, program.data(), n);
  programName[n] = '\0';
  std::signal(SIGXFSZ, SIG_IGN);
  installHandlers();
}

std::atomic<int>& installStopSignals() {
  if (phase.exchange(kRecording) != kRecording) installHandlers();
  return stopSignal;
}

const char* stopSignalName(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    case SIGQUIT:
      return "SIGQUIT";
    default:
      return "signal";
  }
}

}  // namespace gpcddp::apps
