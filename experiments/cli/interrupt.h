// SIGINT / SIGTERM for the commands whose long loops poll the stop flag
// (experiments/harness/cancel.h): `run`, `record`, `render`, `forecast train`. Such a command calls
// installInterruptHandlers() first; the first signal then sets the flag and the work ends within
// about a second, keeping what is finished; a second signal ends the process at once (the default
// action). Commands that poll nothing keep the default action, so they stay interruptible.
//
// Exit status of an interrupted command: 128 + the signal (130 for SIGINT, 143 for SIGTERM), after
// one line on stderr saying what was kept and how to go on.
#pragma once

namespace ttlab::experiments {

void installInterruptHandlers();

// 128 + the signal that requested the stop (SIGINT's when none was given).
int interruptedExitCode();

}  // namespace ttlab::experiments
