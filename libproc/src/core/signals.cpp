#include "proc/core/signals.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

#include "proc/core/error.hpp"

namespace proc {

namespace {

constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;

struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being written, 2 armed
  char path[kPathMax];
};
Slot g_slots[kSlots];
std::atomic<bool> g_installed{false};

extern "C" void onSignal(int sig) {
  // Files first, then (now empty) temporary folders; both calls are
  // async-signal-safe and fail harmlessly on the other kind.
  for (auto& slot : g_slots)
    if (slot.state.load(std::memory_order_acquire) == 2) ::unlink(slot.path);
  for (auto& slot : g_slots)
    if (slot.state.load(std::memory_order_acquire) == 2) ::rmdir(slot.path);
  ::_exit(128 + sig);
}

}  // namespace

void installSignalHandlers() {
  if (g_installed.exchange(true)) return;
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &action, nullptr);
}

int registerTempFile(const std::string& path) {
  if (path.size() >= kPathMax) throw Error(ErrorKind::kIo, cat("path too long: ", path));
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      g_slots[i].state.store(2, std::memory_order_release);
      return i;
    }
  }
  throw Error(ErrorKind::kInternal, "internal error: more than 64 temporary files at once");
}

void unregisterTempFile(int slot) {
  if (slot >= 0 && slot < kSlots) g_slots[slot].state.store(0, std::memory_order_release);
}

}  // namespace proc
