// promp_condition_number (configs/fig_2_4.yaml): thesis figure 2.4, the condition number of the
// learned Sigma_w vs the number of demonstrations, per learning method, on demonstrations sampled
// from a synthetic striking ProMP (experiments/lab/synthetic_promp.h).
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/promp/promp_learning.h"
#include "experiments/harness/experiment.h"
#include "experiments/lab/synthetic_promp.h"

namespace ttlab::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class ConditionNumberExperiment final : public Experiment {
 public:
  explicit ConditionNumberExperiment(const Params& params)
      : method_(parseLearningMethod(
            params.choice("method", {"map", "mle", "mle-blockdiag", "em-dirac", "lsm"}))),
        demos_(static_cast<int>(params.integer("demos", std::nullopt, 1))),
        k_(static_cast<int>(params.integer("k", 5, 3))),
        iterations_(static_cast<int>(params.integer("iterations", 100, 1))),
        lsm_ridge_(params.number("lsm_ridge", 1e-6, 0.0)),
        model_seed_(static_cast<std::uint64_t>(params.integer("model_seed", 2020, 0))),
        min_samples_(static_cast<int>(params.integer("min_samples", 200, 2))),
        max_samples_(static_cast<int>(params.integer("max_samples", 500, 2))) {
    if (max_samples_ < min_samples_) params.fail("max_samples", "expected >= min_samples");
  }

  std::vector<MetricSpec> metrics() const override {
    return {{"cond_number"}, {"log10_cond_number"}};
  }

  TrialRecord runTrial(std::int64_t, std::mt19937_64& rng) const override {
    const ProMP reference = syntheticStrikeProMP(k_, model_seed_);
    const auto demos = sampleDemonstrations(reference, demos_, min_samples_, max_samples_, rng);
    const ProMP learned = learnProMP(reference.basis(), demos,
                                     {.method = method_, .iterations = iterations_,
                                      .lsm_ridge = lsm_ridge_});
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(learned.weightCov(),
                                                             Eigen::EigenvaluesOnly);
    const double hi = eig.eigenvalues().maxCoeff();
    const double lo = eig.eigenvalues().minCoeff();
    // Rank-deficient (LSM with fewer demonstrations than weights): infinite, reported empty.
    if (!(lo > 1e-14 * hi)) return {kNaN, kNaN};
    return {hi / lo, std::log10(hi / lo)};
  }

 private:
  LearningMethod method_;
  int demos_, k_, iterations_;
  double lsm_ridge_;
  std::uint64_t model_seed_;
  int min_samples_, max_samples_;
};

TTLAB_REGISTER_EXPERIMENT(
    "promp_condition_number", "Figure 2.4: condition number of Sigma_w vs demonstrations",
    [](const Params& p) { return std::make_unique<ConditionNumberExperiment>(p); });

}  // namespace
}  // namespace ttlab::experiments
