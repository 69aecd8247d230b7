#pragma once
// Clean stops of the programs: SIGINT, SIGTERM (what kill, timeout and batch schedulers send),
// SIGHUP and SIGQUIT only record the signal; the program polls it between realizations, stops,
// removes its temporary output and exits with 128 + the signal's number. A second signal of
// the same kind acts as the default (terminates at once; still no file under the final name).

#include <atomic>

namespace gpcddp::apps {

/// Installs the handlers (idempotent) and returns the flag they set: 0 until a signal arrived,
/// then its number (also set, through the reference, when another MPI rank was stopped).
std::atomic<int>& installStopSignals();

/// The name of a stop signal ("SIGTERM", ...).
const char* stopSignalName(int signal);

}  // namespace gpcddp::apps
