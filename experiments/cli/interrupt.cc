#include "experiments/cli/interrupt.h"

#include <signal.h>

#include "experiments/harness/cancel.h"

namespace ttlab::experiments {
namespace {

void onStopSignal(int signal_number) {
  requestStop(signal_number);
  // A second signal takes the default action: the user insists.
  struct sigaction action {};
  action.sa_handler = SIG_DFL;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace

void installInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  // SA_RESTART: reads and writes in progress finish instead of failing with EINTR.
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int interruptedExitCode() {
  const int signal_number = stopSignal();
  return 128 + (signal_number > 0 ? signal_number : SIGINT);
}

}  // namespace ttlab::experiments
