#include "core/cancel.h"

#include <csignal>

#include <atomic>

namespace posebench {
namespace {

// Lock-free, so storing it from a signal handler is async-signal-safe.
std::atomic<bool> g_cancel_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void OnCancelSignal(int /*signal*/) {
  g_cancel_requested.store(true, std::memory_order_relaxed);
}

}  // namespace

void InstallCancelHandlers() {
  struct sigaction action = {};
  action.sa_handler = OnCancelSignal;
  sigemptyset(&action.sa_mask);
  // One-shot: the second Ctrl-C gets the default action (the program ends at once).
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool CancelRequested() { return g_cancel_requested.load(std::memory_order_relaxed); }

void ThrowIfCancelled() {
  if (CancelRequested()) throw Cancelled();
}

void RequestCancel() { g_cancel_requested.store(true, std::memory_order_relaxed); }
void ResetCancelForTesting() { g_cancel_requested.store(false, std::memory_order_relaxed); }

}  // namespace posebench
