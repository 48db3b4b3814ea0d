#include "base/signal_cleanup.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <mutex>

namespace nullspace::internal {
namespace {

// A slot is free (0), being filled or emptied by the program (1), or holds a
// path the handler may unlink (2). Lock-free atomics are async-signal-safe.
struct Slot {
  std::atomic<int> state{0};
  char path[kMaxRegisteredPathBytes];
};

Slot slots[kMaxRegisteredTemporaries];
constexpr int kCaught[] = {SIGINT, SIGTERM, SIGHUP};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void RemoveTemporariesAndReraise(int signal_number) {
  for (Slot& slot : slots) {
    if (slot.state.load() == 2) unlink(slot.path);
  }
  struct sigaction action;
  std::memset(&action, 0, sizeof(action));
  action.sa_handler = SIG_DFL;
  sigemptyset(&action.sa_mask);
  sigaction(signal_number, &action, nullptr);
  // The signal is blocked while its handler runs: unblock it so that it is
  // delivered, with the default action, right away.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, signal_number);
  sigprocmask(SIG_UNBLOCK, &set, nullptr);
  raise(signal_number);
}

void InstallHandlers() {
  for (const int signal_number : kCaught) {
    struct sigaction previous;
    if (sigaction(signal_number, nullptr, &previous) != 0) continue;
    // Only the default action (ending the process) is replaced: an ignored
    // signal (SIGHUP under nohup) stays ignored, and a host program's own
    // handler (Python's KeyboardInterrupt, a controller's) is left alone.
    if ((previous.sa_flags & SA_SIGINFO) != 0 ||
        previous.sa_handler != SIG_DFL) {
      continue;
    }
    struct sigaction action;
    std::memset(&action, 0, sizeof(action));
    action.sa_handler = RemoveTemporariesAndReraise;
    sigemptyset(&action.sa_mask);
    // Other caught signals wait while one handler removes the files.
    for (const int other : kCaught) sigaddset(&action.sa_mask, other);
    sigaction(signal_number, &action, nullptr);
  }
}

}  // namespace

int RegisterTemporaryFile(const std::string& path) {
  static std::once_flag installed;
  std::call_once(installed, InstallHandlers);
  if (path.size() + 1 > static_cast<size_t>(kMaxRegisteredPathBytes)) return -1;
  for (int i = 0; i < kMaxRegisteredTemporaries; ++i) {
    int expected = 0;
    if (slots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(slots[i].path, path.c_str(), path.size() + 1);
      slots[i].state.store(2);
      return i;
    }
  }
  return -1;
}

void UnregisterTemporaryFile(int slot) {
  if (slot < 0 || slot >= kMaxRegisteredTemporaries) return;
  slots[slot].state.store(0);
}

}  // namespace nullspace::internal
