#include "gpcddp/apps/stop_signals.hpp"

#include <csignal>

namespace gpcddp::apps {
namespace {

std::atomic<int> stopSignal{0};

extern "C" void onStopSignal(int signal) {
  stopSignal.store(signal);
  std::signal(signal, SIG_DFL);
}

}  // namespace

std::atomic<int>& installStopSignals() {
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) std::signal(s, onStopSignal);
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
