// promp_conditioning_accuracy (configs/table_2_1.yaml): what thesis table 2.1's operators
// compute for D = 7 and KD = 35..350 (K = KD / 7): joint-space conditioning on the arm's joint
// state (eqs. 2.9-2.10) and task-space conditioning by Laplace approximation (Algorithm 3)
// through the Barrett WAM kinematics. Their speed is build/bin/promp_bench's
// (BM_ConditionJointSpace, BM_ConditionTaskSpace): clock readings differ from run to run, so they
// stay out of the results, which are byte-identical for a config and seed.
#include <memory>
#include <random>
#include <vector>

#include "core/promp/promp_task_space.h"
#include "experiments/harness/experiment.h"
#include "experiments/lab/synthetic_promp.h"

namespace ttlab::experiments {
namespace {

class ConditioningAccuracyExperiment final : public Experiment {
 public:
  explicit ConditioningAccuracyExperiment(const Params& params)
      : kd_(static_cast<int>(params.integer("kd", std::nullopt, 21))),
        model_seed_(static_cast<std::uint64_t>(params.integer("model_seed", 2020, 0))),
        offset_m_(params.number("target_offset_m", 0.08, 0.0, 0.5)) {
    if (kd_ % 7 != 0) params.fail("kd", "expected a multiple of D = 7");
  }

  std::vector<MetricSpec> metrics() const override {
    return {{"joint_residual_rad"},
            {"task_residual_m"},
            {"gauss_newton_iterations"},
            {"gauss_newton_converged", MetricSpec::Kind::kRate}};
  }

  void prepare(std::mt19937_64&) override {
    prior_ = std::make_unique<ProMP>(syntheticStrikeProMP(kd_ / 7, model_seed_));
  }

  // A random start posture and a target offset_m_ from the mean racket position in a random
  // direction. joint_residual_rad: the largest deviation of the conditioned mean at z = 0 from the
  // joint state it was conditioned on (the sensor noise Sigma_y's share only); task_residual_m:
  // the distance of the conditioned mean racket position at z = 0.5 from the target (known to
  // 1 cm).
  TrialRecord runTrial(std::int64_t, std::mt19937_64& rng) const override {
    std::normal_distribution<double> normal(0.0, 1.0);
    const WamKinematics wam = strikeKinematics();
    ConditionWorkspace joint_ws(7, prior_->basisSize());
    TaskSpaceWorkspace task_ws(7, prior_->basisSize());
    ProMP out = *prior_;
    Eigen::VectorXd q = prior_->marginal(0.0).mean;
    for (int d = 0; d < 7; ++d) q[d] += 0.05 * normal(rng);
    Eigen::Vector3d offset(normal(rng), normal(rng), normal(rng));
    offset *= offset_m_ / offset.norm();
    const double z = 0.5;
    const Eigen::Vector3d mu_x = taskSpaceDistribution(*prior_, wam, z).mean + offset;
    const Eigen::Matrix3d sigma_x = 1e-4 * Eigen::Matrix3d::Identity();
    prior_->conditionJoint(0.0, Derivative::kPosition, 1.0, q, joint_ws, out);
    const double joint_residual = (out.marginal(0.0).mean - q).cwiseAbs().maxCoeff();
    const LaplaceInfo info = conditionTaskSpace(*prior_, wam, z, mu_x, sigma_x, task_ws, out);
    const double task_residual = (taskSpaceDistribution(out, wam, z).mean - mu_x).norm();
    return {joint_residual, task_residual, static_cast<double>(info.iterations),
            info.converged ? 1.0 : 0.0};
  }

 private:
  int kd_;
  std::uint64_t model_seed_;
  double offset_m_;
  std::unique_ptr<ProMP> prior_;
};

TTLAB_REGISTER_EXPERIMENT(
    "promp_conditioning_accuracy",
    "Table 2.1's operators: joint/task-space ProMP conditioning residuals vs KD (D = 7)",
    [](const Params& p) { return std::make_unique<ConditioningAccuracyExperiment>(p); });

// The timing runner of table 2.1 is refused with what replaced it.
static const bool kPrompLatencyReplaced = ExperimentRegistry::instance().addReplaced(
    "promp_latency", "promp_conditioning_accuracy",
    "its times are build/bin/promp_bench (BM_ConditionJointSpace, BM_ConditionTaskSpace)");

}  // namespace
}  // namespace ttlab::experiments
