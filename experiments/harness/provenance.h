// Provenance of a result folder: how, from what and where its numbers were made, so a number in
// the docs can be traced and made again. `ttlab run` writes it as provenance.json beside
// results.csv; it is kept out of results.csv and summary.json so that those stay byte-identical
// between runs of the same config and seed (the host, date and timings differ, the results do not).
//
// provenance.json:
//   {"command": "ttlab run configs/table_3_1.yaml --set trials=2000 --out DIR",
//    "config": "configs/table_3_1.yaml", "config_hash": "fnv1a64:<16 hex digits>",
//    "experiment": "vision_consensus", "seed": 31, "trials_per_cell": 2000,
//    "git_commit": "<40 hex>[+dirty]" or "unknown", "host": "...", "cpu_model": "...",
//    "date_utc": "YYYY-MM-DDTHH:MM:SSZ", "wall_s": 12.5, "cpu_s": 24.1}
// config_hash covers the config file's bytes; the --set overrides are in `command`. cpu_s is the
// process's user + system time over the run (all worker threads).
#pragma once

#include <cstdint>
#include <string>

#include "experiments/harness/harness.h"

namespace ttlab::experiments {

struct Provenance {
  std::string command;
  std::string config;
  std::string config_hash;
  std::string experiment;
  std::uint64_t seed = 0;
  std::int64_t trials_per_cell = 0;
  std::string git_commit;
  std::string host;
  std::string cpu_model;
  std::string date_utc;
  double wall_s = 0.0;
  double cpu_s = 0.0;
};

// The `ttlab run` command line that reproduces `options` (config, --set, --seed, --out; --jobs is
// left out because results do not depend on it). Arguments with shell metacharacters are quoted.
std::string runCommandLine(const RunOptions& options);

// "fnv1a64:" and the 64-bit FNV-1a hash of `bytes` in hex: a fingerprint, not a security hash.
std::string contentHash(const std::string& bytes);

// The source checkout's HEAD ("+dirty" if tracked files differ from it), or "unknown".
std::string sourceCommit();
// This machine's host name and CPU model ("unknown" when not available).
std::string hostName();
std::string cpuModel();

std::string provenanceJson(const Provenance& p);
// Reads provenance.json; throws std::runtime_error naming the path if it is missing or malformed.
Provenance readProvenance(const std::string& path);

// runExperimentConfig, timed, then provenance.json written atomically into the output folder
// (not for a cancelled run, whose folder is unfinished).
RunSummary runRecordingProvenance(const RunOptions& options);

}  // namespace ttlab::experiments
