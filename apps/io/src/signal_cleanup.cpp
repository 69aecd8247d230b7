#include "gpcddp/io/signal_cleanup.hpp"

#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstring>

namespace gpcddp::io {
namespace {

enum SlotState : int { kFree = 0, kBusy = 1, kReady = 2 };

struct Slot {
  std::atomic<int> state{kFree};
  dev_t device = 0;
  ino_t inode = 0;
  char path[PATH_MAX] = {};
};

// Constant-initialized: nothing to construct when a signal handler comes first.
constinit std::array<Slot, 64> table{};

}  // namespace

int registerForSignalCleanup(const char* path, dev_t device, ino_t inode) {
  const std::size_t length = std::strlen(path);
  if (length >= PATH_MAX) return -1;
  for (std::size_t i = 0; i < table.size(); ++i) {
    int expected = kFree;
    if (!table[i].state.compare_exchange_strong(expected, kBusy)) continue;
    std::memcpy(table[i].path, path, length + 1);
    table[i].device = device;
    table[i].inode = inode;
    table[i].state.store(kReady);
    return static_cast<int>(i);
  }
  return -1;
}

void unregisterForSignalCleanup(int slot) {
  if (slot < 0 || slot >= static_cast<int>(table.size())) return;
  table[static_cast<std::size_t>(slot)].state.store(kFree);
}

void removeRegisteredFilesForSignal() {
  for (Slot& slot : table) {
    if (slot.state.load() != kReady) continue;
    struct stat st;
    // Only the file registered: never a name that someone else has taken over since.
    if (::lstat(slot.path, &st) == 0 && st.st_dev == slot.device && st.st_ino == slot.inode)
      ::unlink(slot.path);
  }
}

}  // namespace gpcddp::io
