// Experiment `interval_coverage`: a self-check of the statistics every report relies on. Each
// trial draws `samples` values from a known distribution, forms the 95% interval the harness
// reports (Student t for means, Wilson for proportions) and records whether it covers the true
// mean. Over many trials the coverage should be close to the nominal 95%; a wrong quantile or
// formula shows up at once, especially for small samples and skewed distributions.
#include <cmath>
#include <random>

#include "experiments/harness/experiment.h"
#include "experiments/harness/stats.h"

namespace ttlab::experiments {
namespace {

class IntervalCoverage final : public Experiment {
 public:
  explicit IntervalCoverage(const Params& p)
      : distribution_(p.choice("distribution", {"normal", "exponential", "bernoulli"}, "normal")),
        samples_(p.integer("samples", 20, 2, 1000000)),
        mean_(p.number("mean", 1.0)),
        sd_(p.number("sd", 1.0, 0.0)),
        probability_(p.number("probability", 0.3, 0.0, 1.0)) {
    if (distribution_ == "exponential" && !(mean_ > 0.0)) {
      p.fail("mean", "an exponential distribution needs mean > 0");
    }
  }

  std::vector<MetricSpec> metrics() const override {
    return {{"covered", MetricSpec::Kind::kRate},
            {"interval_width", MetricSpec::Kind::kMean},
            {"abs_error", MetricSpec::Kind::kMean}};
  }

  TrialRecord runTrial(std::int64_t, std::mt19937_64& rng) const override {
    std::vector<double> x(static_cast<std::size_t>(samples_));
    double truth = mean_;
    Interval ci;
    if (distribution_ == "bernoulli") {
      std::bernoulli_distribution draw(probability_);
      std::int64_t successes = 0;
      for (double& v : x) successes += (v = draw(rng) ? 1.0 : 0.0) > 0.0;
      truth = probability_;
      ci = wilsonInterval(successes, samples_);
    } else {
      if (distribution_ == "normal") {
        std::normal_distribution<double> draw(mean_, sd_);
        for (double& v : x) v = draw(rng);
      } else {
        std::exponential_distribution<double> draw(1.0 / mean_);
        for (double& v : x) v = draw(rng);
      }
      ci = meanInterval(x);
    }
    const double estimate = mean(x);
    return {ci.lo <= truth && truth <= ci.hi ? 1.0 : 0.0, ci.hi - ci.lo,
            std::fabs(estimate - truth)};
  }

 private:
  std::string distribution_;
  std::int64_t samples_;
  double mean_;
  double sd_;
  double probability_;
};

TTLAB_REGISTER_EXPERIMENT(
    "interval_coverage",
    "Coverage of the harness's 95% confidence intervals on distributions with known means",
    [](const Params& p) { return std::make_unique<IntervalCoverage>(p); });

}  // namespace
}  // namespace ttlab::experiments
