// promp_parameter_convergence (configs/fig_2_7.yaml): thesis figure 2.7, the parameter error vs
// the number of demonstrations on the adversarial 4-DoF reference of section 2.4.1 (DoFs 3, 4 =
// DoF 1 +- DoF 2).
#include <memory>
#include <random>
#include <vector>

#include "core/promp/promp_learning.h"
#include "core/random.h"
#include "experiments/harness/experiment.h"
#include "experiments/lab/synthetic_promp.h"

namespace ttlab::experiments {
namespace {

class ParameterConvergenceExperiment final : public Experiment {
 public:
  explicit ParameterConvergenceExperiment(const Params& params)
      : demos_(static_cast<int>(params.integer("demos", std::nullopt, 1))),
        method_(parseLearningMethod(
            params.choice("method", {"map", "mle", "mle-blockdiag", "em-dirac", "lsm"}, "map"))),
        samples_(static_cast<int>(params.integer("samples_per_demo", 100, 2))),
        noise_(params.number("noise_sd", 0.01, 1e-6)),
        iterations_(static_cast<int>(params.integer("iterations", 100, 1))),
        model_seed_(static_cast<std::uint64_t>(params.integer("model_seed", 7, 0))) {}

  std::vector<MetricSpec> metrics() const override {
    return {{"mean_error"}, {"variability_error"}, {"correlation_error"}};
  }

  void prepare(std::mt19937_64&) override {
    // Two independent base DoFs b1, b2 (K = 5 each); DoF 3 = b1 + b2, DoF 4 = b1 - b2, plus a
    // little independent variance so Sigma_w stays positive definite.
    auto rng = makeRng(model_seed_, {});
    std::normal_distribution<double> normal(0.0, 1.0);
    const int k = 5;
    Eigen::VectorXd mu_b(2 * k);
    for (int i = 0; i < 2 * k; ++i) mu_b[i] = normal(rng);
    const Eigen::MatrixXd sigma_b = 0.1 * randomSpd(2 * k, rng);
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4 * k, 2 * k);
    const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(k, k);
    a.block(0, 0, k, k) = id;
    a.block(k, k, k, k) = id;
    a.block(2 * k, 0, k, k) = id;
    a.block(2 * k, k, k, k) = id;
    a.block(3 * k, 0, k, k) = id;
    a.block(3 * k, k, k, k) = -id;
    Eigen::MatrixXd sigma = a * sigma_b * a.transpose();
    sigma.diagonal().array() += 1e-3;
    reference_ = std::make_unique<ProMP>(BasisFunctions(), 4, a * mu_b, sigma,
                                         noise_ * noise_ * Eigen::MatrixXd::Identity(4, 4));
  }

  TrialRecord runTrial(std::int64_t, std::mt19937_64& rng) const override {
    const auto demos = sampleDemonstrations(*reference_, demos_, samples_, samples_, rng);
    const ProMP learned = learnProMP(reference_->basis(), demos,
                                     {.method = method_, .iterations = iterations_});
    const Eigen::MatrixXd& s = reference_->weightCov();
    const Eigen::MatrixXd diff = learned.weightCov() - s;
    const Eigen::MatrixXd diff_block = blockDiagonal(diff, 5);
    const Eigen::MatrixXd s_block = blockDiagonal(s, 5);
    // Errors relative to the reference's own size (the thesis normalises each curve to [0, 1]).
    return {(learned.meanWeights() - reference_->meanWeights()).norm() /
                reference_->meanWeights().norm(),
            diff_block.norm() / s_block.norm(), (diff - diff_block).norm() / (s - s_block).norm()};
  }

 private:
  int demos_;
  LearningMethod method_;
  int samples_;
  double noise_;
  int iterations_;
  std::uint64_t model_seed_;
  std::unique_ptr<ProMP> reference_;
};

TTLAB_REGISTER_EXPERIMENT(
    "promp_parameter_convergence",
    "Figure 2.7: ProMP parameter error vs demonstrations, adversarial 4-DoF reference",
    [](const Params& p) { return std::make_unique<ParameterConvergenceExperiment>(p); });

}  // namespace
}  // namespace ttlab::experiments
