#include "experiments/harness/experiment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "experiments/harness/stats.h"

namespace ttlab::experiments {

void aggregateMetric(const MetricSpec& metric, const std::vector<double>& values, ResultRow* row) {
  std::vector<double> finite;
  finite.reserve(values.size());
  for (double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  const double nan = std::nan("");
  if (metric.kind == MetricSpec::Kind::kRate) {
    std::int64_t successes = 0;
    for (double v : finite) {
      if (v != 0.0 && v != 1.0) {
        throw std::runtime_error("metric '" + metric.name + "' is a rate but a trial gave " +
                                 std::to_string(v) + " (expected 0 or 1)");
      }
      successes += v == 1.0 ? 1 : 0;
    }
    const auto n = static_cast<std::int64_t>(finite.size());
    const Interval ci = n > 0 ? wilsonInterval(successes, n) : Interval{nan, nan};
    row->add(metric.name, n > 0 ? static_cast<double>(successes) / static_cast<double>(n) : nan);
    row->add(metric.name + "_ci95_lo", ci.lo);
    row->add(metric.name + "_ci95_hi", ci.hi);
    return;
  }
  const Interval ci = finite.empty() ? Interval{nan, nan} : meanInterval(finite);
  row->add(metric.name, finite.empty() ? nan : mean(finite));
  row->add(metric.name + "_std", finite.size() >= 2 ? stddev(finite) : nan);
  row->add(metric.name + "_ci95_lo", ci.lo);
  row->add(metric.name + "_ci95_hi", ci.hi);
}

std::vector<ResultRow> Experiment::aggregate(const std::vector<TrialRecord>& trials) const {
  const std::vector<MetricSpec> specs = metrics();
  ResultRow row;
  for (std::size_t m = 0; m < specs.size(); ++m) {
    std::vector<double> values;
    values.reserve(trials.size());
    for (const TrialRecord& t : trials) values.push_back(t.at(m));
    aggregateMetric(specs[m], values, &row);
  }
  return {row};
}

ExperimentRegistry& ExperimentRegistry::instance() {
  static ExperimentRegistry registry;
  return registry;
}

bool ExperimentRegistry::add(ExperimentInfo info) {
  if (find(info.name) != nullptr) {
    throw std::logic_error("experiment '" + info.name + "' registered twice");
  }
  infos_.push_back(std::move(info));
  return true;
}

bool ExperimentRegistry::addRenamed(const std::string& old_name, const std::string& new_name) {
  ExperimentInfo info;
  info.name = old_name;
  info.description = "renamed: " + new_name;
  info.renamed_to = new_name;
  info.factory = [old_name, new_name](const Params& p) -> std::unique_ptr<Experiment> {
    p.fail("", "experiment \"" + old_name + "\" was renamed: use experiment: " + new_name);
  };
  return add(std::move(info));
}

bool ExperimentRegistry::addReplaced(const std::string& old_name, const std::string& new_name,
                                     const std::string& because) {
  ExperimentInfo info;
  info.name = old_name;
  info.description = "replaced: " + new_name;
  info.renamed_to = new_name;
  info.replaced_because = because;
  info.factory = [old_name, new_name, because](const Params& p) -> std::unique_ptr<Experiment> {
    p.fail("", "experiment \"" + old_name + "\" was replaced: " + because +
                   "; use experiment: " + new_name);
  };
  return add(std::move(info));
}

const ExperimentInfo* ExperimentRegistry::find(const std::string& name) const {
  for (const ExperimentInfo& info : infos_) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

std::vector<std::string> ExperimentRegistry::names() const {
  std::vector<std::string> out;
  for (const ExperimentInfo& info : infos_) {
    if (info.renamed_to.empty()) out.push_back(info.name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace ttlab::experiments
