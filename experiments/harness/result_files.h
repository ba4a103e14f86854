// The result files of a finished run, from every cell's trials: results.csv, trials.csv,
// summary.json, config.yaml, REPORT.md and the plots (see harness.h for their content). They
// depend only on the resolved config, the trials and the git commit of the binary, never on
// where, when or in how many pieces the trials ran, which is what makes a merged sharded run
// byte-identical to a single-machine one.
#pragma once

#include <string>
#include <vector>

#include "experiments/harness/experiment.h"
#include "experiments/harness/harness.h"

namespace ttlab::experiments {

// One cell's runner (prepared, or restored with restorePrepared) and all its trials.
struct FinishedCell {
  const Experiment* experiment = nullptr;
  const std::vector<TrialRecord>* trials = nullptr;
};

// Writes the files into `out_dir` (atomically, each) and returns the rows of results.csv.
// Plot problems are printed as warnings. Throws std::runtime_error naming a file it cannot write.
std::vector<ResultRow> writeResultFiles(const ResolvedConfig& config,
                                        const std::vector<FinishedCell>& cells,
                                        const std::string& out_dir);

// `git rev-parse HEAD` of the source tree the binary was built from, or "unknown".
std::string gitCommit();

}  // namespace ttlab::experiments
