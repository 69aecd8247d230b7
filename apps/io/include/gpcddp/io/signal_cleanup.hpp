#pragma once
// The temporary files a signal handler removes before it ends the process at once
// (apps/stop_signals.hpp): io::TemporaryFile registers each of its files here while it exists.
// A fixed table (no allocation), so that the handler is async-signal-safe.

#include <sys/types.h>

namespace gpcddp::io {

/// Registers a file (its name and identity) for removal on a signal: the slot, or -1 when the
/// table is full or the name too long (the file is then not removed by a signal).
int registerForSignalCleanup(const char* path, dev_t device, ino_t inode);

/// Forgets a slot of registerForSignalCleanup (-1: nothing).
void unregisterForSignalCleanup(int slot);

/// Async-signal-safe: unlinks every registered file whose name still is the registered file.
void removeRegisteredFilesForSignal();

}  // namespace gpcddp::io
