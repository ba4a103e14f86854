#include "experiments/harness/cancel.h"

namespace ttlab::experiments {
namespace {

// Statics of namespace scope rather than function-local ones: a signal handler must not be the
// first to touch a guarded static.
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "requestStop must be async-signal-safe");

}  // namespace

std::atomic<bool>& stopFlag() noexcept { return g_stop; }

void requestStop(int signal_number) noexcept {
  int none = 0;
  g_signal.compare_exchange_strong(none, signal_number);
  g_stop.store(true);
}

bool stopRequested() noexcept { return g_stop.load(); }

int stopSignal() noexcept { return g_signal.load(); }

void throwIfStopRequested(const std::string& what) {
  if (stopRequested()) throw Interrupted(what);
}

}  // namespace ttlab::experiments
