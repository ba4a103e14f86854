// An experiment runner: what `experiment: NAME` in a config refers to.
//
// For each sweep cell the harness calls the registered factory with that cell's resolved
// `params:`; the factory reads and validates every parameter it uses (cheaply: no heavy work) and
// returns an Experiment. The harness then calls prepare() once per cell and runTrial() `trials`
// times, possibly concurrently from several threads, each with its own generator seeded from
// (seed, cell index, trial index). Trials must depend only on their arguments: that is what makes
// results identical for any --jobs and lets --resume reuse finished cells.
//
// A trial returns one value per metric (NaN = not defined for this trial, e.g. no position was
// reported). aggregate() turns the trials of a cell into one or more result rows; the default
// gives each metric its mean with a 95% confidence interval (Wilson for rates, Student t for
// means). Runners whose outputs are curves (log-likelihood per iteration, ...) return several rows.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "experiments/harness/params.h"

namespace ttlab::experiments {

struct MetricSpec {
  enum class Kind {
    kMean,  // a real value: mean, std, 95% t-interval
    kRate,  // 0 or 1 per trial: proportion with a 95% Wilson interval
  };
  std::string name;  // column name, with units: "error_cm", "hit_rate"
  Kind kind = Kind::kMean;
};

using TrialRecord = std::vector<double>;  // one entry per metrics(), NaN where undefined

// A cell in a results table: a number (NaN → empty) or text.
using CellValue = std::variant<double, std::string>;
// Named numbers prepare() computed that aggregate() reports (e.g. how many demonstrations were
// usable), in the order aggregate() writes them.
using PreparedValues = std::vector<std::pair<std::string, double>>;

struct ResultRow {
  std::vector<std::pair<std::string, CellValue>> columns;
  void add(std::string name, CellValue value) {
    columns.emplace_back(std::move(name), std::move(value));
  }
};

class Experiment {
 public:
  virtual ~Experiment() = default;

  virtual std::vector<MetricSpec> metrics() const = 0;

  // The run's output directory (--out), set before prepare(). Runners that write files beside the
  // results (e.g. a video of one episode) put them there; most ignore it.
  virtual void setOutputDirectory(const std::string& dir) {}

  // Expensive per-cell set-up (training, building rigs). Runs once before the cell's trials.
  virtual void prepare(std::mt19937_64& rng) {}

  // The values of prepare() that aggregate() needs, and their restoration: the harness saves them
  // with the cell's trials and restores them into a fresh, unprepared instance before it
  // aggregates a cell prepared by another process (--resume, a shard merge). Runners whose
  // aggregate() reads nothing from prepare() keep the defaults.
  virtual PreparedValues preparedValues() const { return {}; }
  virtual void restorePrepared(const PreparedValues& values) {}

  // One trial; thread-safe (const, no shared mutable state).
  virtual TrialRecord runTrial(std::int64_t trial_index, std::mt19937_64& rng) const = 0;

  // Result rows of a cell. The sweep values and `trials` are prepended by the harness.
  virtual std::vector<ResultRow> aggregate(const std::vector<TrialRecord>& trials) const;
};

// Default aggregation of one metric into columns name, name_std, name_ci95_lo, name_ci95_hi
// (rates: name, name_ci95_lo, name_ci95_hi), over the finite values only.
void aggregateMetric(const MetricSpec& metric, const std::vector<double>& values, ResultRow* row);

using ExperimentFactory = std::function<std::unique_ptr<Experiment>(const Params& params)>;

struct ExperimentInfo {
  std::string name;
  std::string description;
  ExperimentFactory factory;
  // Non-empty: `name` is an old name of this experiment. Its factory refuses every config with
  // an error naming the new one, and names() leaves it out.
  std::string renamed_to;
  // Non-empty for an old experiment whose results moved elsewhere: says where (the error shows it).
  std::string replaced_because;
};

// Registry of runners, filled by TTLAB_REGISTER_EXPERIMENT at static-initialisation time.
class ExperimentRegistry {
 public:
  static ExperimentRegistry& instance();
  bool add(ExperimentInfo info);
  bool addRenamed(const std::string& old_name, const std::string& new_name);
  // An old experiment replaced by `new_name` and what `because` says (e.g. "its times are
  // build/bin/promp_bench (...)").
  bool addReplaced(const std::string& old_name, const std::string& new_name,
                   const std::string& because);
  const ExperimentInfo* find(const std::string& name) const;
  std::vector<std::string> names() const;

 private:
  std::vector<ExperimentInfo> infos_;
};

}  // namespace ttlab::experiments

#define TTLAB_CONCAT_INNER(a, b) a##b
#define TTLAB_CONCAT(a, b) TTLAB_CONCAT_INNER(a, b)

// Registers a runner: TTLAB_REGISTER_EXPERIMENT("table_3_1", "Consensus ...", makeTable31);
#define TTLAB_REGISTER_EXPERIMENT(name, description, factory)                              \
  static const bool TTLAB_CONCAT(ttlab_registered_experiment_, __LINE__) =                 \
      ::ttlab::experiments::ExperimentRegistry::instance().add({name, description, factory, "", ""})

// Keeps an old experiment name as an error naming the new one:
// TTLAB_RENAMED_EXPERIMENT("fig_4_3", "forecast_error_vs_horizon");
#define TTLAB_RENAMED_EXPERIMENT(old_name, new_name)                                        \
  static const bool TTLAB_CONCAT(ttlab_renamed_experiment_, __LINE__) =                    \
      ::ttlab::experiments::ExperimentRegistry::instance().addRenamed(old_name, new_name)
