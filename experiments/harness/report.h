// REPORT.md and gnuplot figures of a finished run. Tables show our values with their 95%
// intervals and, where the config's `reference:` block has a matching row, the thesis's value
// beside them. Plots are drawn by gnuplot (package gnuplot-nox) into PNGs next to the report.
#pragma once

#include <string>
#include <vector>

#include "experiments/harness/config_tree.h"
#include "experiments/harness/experiment.h"

namespace ttlab::experiments {

struct ReportInput {
  std::string title;        // experiment name
  std::string description;
  std::string config_source;
  std::string git_commit;
  std::uint64_t seed = 0;
  std::int64_t trials = 0;
  std::vector<std::string> key_columns;  // sweep keys: what identifies a row
  std::vector<std::string> columns;      // all columns of results.csv, in order
  std::vector<std::vector<std::string>> rows;  // results.csv fields
  const ConfigValue* reference = nullptr;      // the config's reference: block, or nullptr
  const ConfigValue* plots = nullptr;          // the config's plots: block, or nullptr
};

// Writes REPORT.md and the plots into `out_dir`. Returns the messages of plots that could not be
// drawn (they are also listed in the report); never throws for a plot problem.
std::vector<std::string> writeReport(const ReportInput& input, const std::string& out_dir);

// Reference rows matching a result row: every key the reference row shares with `key_columns`
// has the same value (numerically when both parse as numbers).
std::vector<const ConfigValue*> matchingReferenceRows(const ConfigValue& reference,
                                                      const std::vector<std::string>& columns,
                                                      const std::vector<std::string>& fields,
                                                      const std::vector<std::string>& key_columns);

}  // namespace ttlab::experiments
