// The process's stop request: one flag that long work polls (training epochs and batches, sweep
// trials, recording, rendering) so that an interrupt is honoured within about a second.
//
// Only the CLI installs the signal handler (experiments/cli/interrupt.h); it calls
// requestStop(signal), which is async-signal-safe (lock-free atomic stores only). Everything else
// reads the flag: experiments/ code through stopRequested() or throwIfStopRequested(), and core/
// code through a std::function<bool()> it is handed (core knows nothing of signals). Once set, the
// flag stays set for the life of the process.
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace ttlab::experiments {

// Set when a stop was requested; RunOptions::cancel points here in the CLI.
std::atomic<bool>& stopFlag() noexcept;

// Records the request and the signal that made it (0 for a request without a signal). The first
// request's signal is kept. Async-signal-safe.
void requestStop(int signal_number) noexcept;

bool stopRequested() noexcept;
// The signal of the first request, 0 if none or none given.
int stopSignal() noexcept;

// Work stopped on request. `what()` says what was kept and how to go on, e.g.
// "record: 12 of 200 trajectories done, nothing written; rerun to record".
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws Interrupted(what) if a stop was requested.
void throwIfStopRequested(const std::string& what);

}  // namespace ttlab::experiments
