#pragma once
// Clean stops of the programs on SIGINT, SIGTERM (what kill, timeout and batch schedulers send),
// SIGHUP and SIGQUIT: exit status 128 + the signal's number, "<program>: interrupted (SIGxxx)"
// on stderr, and no output file, from the program's first instant on.
//
// Two phases. From the start of main (installStartupSignals, which runGuarded calls first) a
// stop signal removes the process's temporary files (io/signal_cleanup.hpp) and ends it at once.
// A campaign then calls installStopSignals: from there the handlers only record the signal; the
// campaign polls it between realizations, stops, removes its temporary output and exits with
// 128 + the signal. A second signal of the same kind then acts as the default (terminates at
// once; still no file under the final name).

#include <atomic>
#include <string>

namespace gpcddp::apps {

/// First thing in a program (idempotent; no effect once installStopSignals was called): the
/// immediate stop above for the four stop signals, which are also unblocked (a mask inherited
/// from the parent would hold them back), and SIGXFSZ ignored: a file-size limit (ulimit -f) then
/// fails the write (EFBIG), reported as an error with the temporary file removed, instead of
/// killing the program with its temporary file left behind. program: the name in the message.
void installStartupSignals(const std::string& program);

/// Switches to recording (installing the handlers if need be; idempotent) and returns the flag
/// they set: 0 until a signal arrived, then its number (also set, through the reference, when
/// another MPI rank was stopped).
std::atomic<int>& installStopSignals();

/// The name of a stop signal ("SIGTERM", ...).
const char* stopSignalName(int signal);

}  // namespace gpcddp::apps
