// Runners for the ProMP experiments of thesis chapter 2:
//   promp_latency            table 2.1: joint- and task-space conditioning time vs KD (D = 7)
//   promp_condition_number   figure 2.4: condition number of Sigma_w vs demonstrations
//   promp_ball_em            figure 2.5 / section 2.2.3: EM log-likelihood per iteration of
//                            Algorithm 1 vs 2 on ball flights with missing observations, and the
//                            error predicting the ball at t = 1.2 s from the first 160 ms
//   promp_parameter_convergence  figure 2.7: parameter error vs demonstrations on the adversarial
//                            4-DoF reference of section 2.4.1 (DoFs 3, 4 = DoF 1 +- DoF 2)
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/ball/ball_physics.h"
#include "core/check.h"
#include "core/promp/promp_learning.h"
#include "core/random.h"
#include "core/promp/promp_task_space.h"
#include "experiments/harness/experiment.h"
#include "experiments/harness/stats.h"
#include "experiments/lab/synthetic_promp.h"

namespace ttlab::experiments {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Demonstrations sampled from `p`: durations U(0.4, 0.6) s (figure 2.3), sample counts
// U(min_samples, max_samples) at a uniform rate.
std::vector<Demonstration> sampleDemonstrations(const ProMP& p, int count, int min_samples,
                                                int max_samples, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> length(min_samples, max_samples);
  std::uniform_real_distribution<double> duration(0.4, 0.6);
  std::vector<Demonstration> demos;
  for (int n = 0; n < count; ++n) {
    Demonstration d;
    const int t_count = length(rng);
    d.t_s = Eigen::VectorXd::LinSpaced(t_count, 0.0, duration(rng));
    d.y = p.sampleTrajectory(demonstrationPhase(d.t_s), rng, true);
    demos.push_back(std::move(d));
  }
  return demos;
}

// ---------------------------------------------------------------------------------------------
// Table 2.1: what the two operators compute, per KD. Their speed is build/bin/promp_bench's
// (BM_ConditionJointSpace, BM_ConditionTaskSpace): clock readings differ from run to run, so they
// stay out of the results, which are byte-identical for a config and seed.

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

// ---------------------------------------------------------------------------------------------
// Figure 2.4.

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

// ---------------------------------------------------------------------------------------------
// Figure 2.5 and section 2.2.3: a ball ProMP (D = 3) from simulated flights.

struct BallFlightData {
  Eigen::VectorXd z;        // phase t / phase_duration_s per observation time
  Eigen::MatrixXd observed;  // noisy, NaN rows where the vision missed
  Eigen::MatrixXd truth;     // noise-free ball centre (m, world)
};

class BallEmExperiment final : public Experiment {
 public:
  explicit BallEmExperiment(const Params& params)
      : method_(parseLearningMethod(params.choice("method", {"map", "em-dirac", "mle"}))),
        train_flights_(static_cast<int>(params.integer("train_flights", 80, 2))),
        test_flights_(static_cast<int>(params.integer("test_flights", 20, 1))),
        iterations_(static_cast<int>(params.integer("iterations", 20, 1, 200))),
        basis_({.num_rbf = static_cast<int>(params.integer("num_rbf", 6, 0)),
                .rbf_width = params.number("rbf_width", 0.12, 1e-6),
                .poly_degree = static_cast<int>(params.integer("poly_degree", 1, -1))}),
        rate_hz_(params.number("observation_rate_hz", 60.0, 1.0)),
        noise_m_(params.number("noise_m", 0.01, 0.0)),
        missing_prob_(params.number("missing_prob", 0.1, 0.0, 0.9)),
        observe_s_(params.number("observe_s", 0.16, 0.0)),
        predict_t_s_(params.number("predict_t_s", 1.2, 0.0)),
        phase_duration_s_(params.number("phase_duration_s", 1.3, 0.1)),
        data_seed_(static_cast<std::uint64_t>(params.integer("data_seed", 1, 0))) {
    if (predict_t_s_ > phase_duration_s_) params.fail("predict_t_s", "expected <= phase_duration_s");
  }

  std::vector<MetricSpec> metrics() const override {
    std::vector<MetricSpec> m;
    for (int i = 0; i <= iterations_; ++i) m.push_back({"log_likelihood_" + std::to_string(i)});
    for (int i = 0; i <= iterations_; ++i) m.push_back({"error_cm_" + std::to_string(i)});
    return m;
  }

  TrialRecord runTrial(std::int64_t trial_index, std::mt19937_64&) const override {
    // Flights come from (data_seed, trial) rather than the cell's stream: both algorithms must
    // see exactly the same data (section 2.2.3).
    auto rng = makeRng(data_seed_, {static_cast<std::uint64_t>(trial_index)});
    std::vector<PhasedDemonstration> train;
    for (int i = 0; i < train_flights_; ++i) {
      const BallFlightData f = flight(rng);
      train.push_back({f.z, f.observed});
    }
    std::vector<BallFlightData> test;
    for (int i = 0; i < test_flights_; ++i) test.push_back(flight(rng));

    TrialRecord record(2 * (iterations_ + 1), kNaN);
    LearningReport report;
    learnProMP(basis_, train, {.method = method_, .iterations = iterations_}, &report);
    for (int i = 0; i <= iterations_; ++i) record[i] = report.log_likelihood[i];
    // The model after i iterations: EM is deterministic, so rerunning i iterations reproduces it.
    for (int i = 0; i <= iterations_; ++i) {
      const ProMP model = i == 0 ? ProMP(basis_, 3)
                                 : learnProMP(basis_, train, {.method = method_, .iterations = i});
      record[iterations_ + 1 + i] = 100.0 * predictionError(model, test);
    }
    return record;
  }

  std::vector<ResultRow> aggregate(const std::vector<TrialRecord>& trials) const override {
    std::vector<ResultRow> rows;
    for (int i = 0; i <= iterations_; ++i) {
      ResultRow row;
      row.add("method", learningMethodName(method_));
      row.add("iteration", static_cast<double>(i));
      std::vector<double> ll, err;
      for (const auto& t : trials) {
        ll.push_back(t[i]);
        err.push_back(t[iterations_ + 1 + i]);
      }
      aggregateMetric({"log_likelihood"}, ll, &row);
      aggregateMetric({"prediction_error_cm"}, err, &row);
      rows.push_back(std::move(row));
    }
    return rows;
  }

 private:
  // A ball-gun flight towards the robot, observed at rate_hz_ until predict_t_s_.
  BallFlightData flight(std::mt19937_64& rng) const {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double dt = 1.0 / rate_hz_;
    const int samples = static_cast<int>(std::floor(predict_t_s_ / dt + 1e-9)) + 1;
    FlightOptions options;
    options.duration_s = (samples - 1) * dt + 1e-9;
    options.sample_dt_s = dt;
    options.max_integration_dt_s = std::min(1e-3, dt);
    for (int attempt = 0; attempt < 100; ++attempt) {
      BallState s;
      // A gun 1.7 m behind the net, 0.5 m above the table, shooting at the robot's side with
      // random aim, speed and top/back spin; flights into the net or the floor are re-drawn.
      s.p_W << -0.3 + 0.6 * u(rng), 1.7, 1.25 + 0.1 * u(rng);
      s.v_W << -0.5 + u(rng), -4.0 - 1.0 * u(rng), 1.0 + 0.5 * u(rng);
      s.w_W << -30.0 + 60.0 * u(rng), 0.0, 0.0;
      const Flight f = simulateBallFlight(BallParams{}, TableGeometry{}, tableSurface(), s, options);
      if (f.hit_net || static_cast<int>(f.samples.size()) < samples) continue;
      BallFlightData data;
      data.z.resize(samples);
      data.observed.resize(samples, 3);
      data.truth.resize(samples, 3);
      std::normal_distribution<double> noise(0.0, noise_m_);
      for (int k = 0; k < samples; ++k) {
        data.z[k] = f.samples[k].t_s / phase_duration_s_;
        data.truth.row(k) = f.samples[k].state.p_W.transpose();
        if (u(rng) < missing_prob_) {
          data.observed.row(k).setConstant(kNaN);
        } else {
          for (int d = 0; d < 3; ++d) data.observed(k, d) = data.truth(k, d) + noise(rng);
        }
      }
      return data;
    }
    throw std::runtime_error("promp_ball_em: no launch kept the ball in the air until predict_t_s");
  }

  // Mean distance (m) between the predicted mean at predict_t_s_ and the true ball position,
  // after conditioning on the observations of the first observe_s_ seconds.
  double predictionError(const ProMP& model, const std::vector<BallFlightData>& test) const {
    ConditionWorkspace ws(3, model.basisSize());
    double sum = 0.0;
    for (const auto& f : test) {
      ProMP post = model;
      for (Eigen::Index k = 0; k < f.z.size(); ++k) {
        if (f.z[k] * phase_duration_s_ > observe_s_ + 1e-9) break;
        if (std::isnan(f.observed(k, 0))) continue;
        post.conditionJoint(f.z[k], Derivative::kPosition, 1.0, f.observed.row(k).transpose(), ws,
                            post);
      }
      const Eigen::VectorXd predicted = post.marginal(predict_t_s_ / phase_duration_s_).mean;
      sum += (predicted - f.truth.row(f.truth.rows() - 1).transpose()).norm();
    }
    return sum / static_cast<double>(test.size());
  }

  LearningMethod method_;
  int train_flights_, test_flights_, iterations_;
  BasisFunctions basis_;
  double rate_hz_, noise_m_, missing_prob_, observe_s_, predict_t_s_, phase_duration_s_;
  std::uint64_t data_seed_;
};

// ---------------------------------------------------------------------------------------------
// Figure 2.7.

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
    "promp_conditioning_accuracy",
    "Table 2.1's operators: joint/task-space ProMP conditioning residuals vs KD (D = 7)",
    [](const Params& p) { return std::make_unique<ConditioningAccuracyExperiment>(p); });
// The timing runner's times are build/bin/promp_bench's now; its config runs the accuracy runner.
static const bool kLatencyReplaced = ExperimentRegistry::instance().add(
    {"promp_latency", "replaced: promp_conditioning_accuracy and build/bin/promp_bench",
     [](const Params& p) -> std::unique_ptr<Experiment> {
       p.fail("", "experiment \"promp_latency\" was replaced: its times are build/bin/promp_bench "
                  "(BM_ConditionJointSpace, BM_ConditionTaskSpace); use experiment: "
                  "promp_conditioning_accuracy for its results");
     },
     "promp_conditioning_accuracy"});
TTLAB_REGISTER_EXPERIMENT(
    "promp_condition_number", "Figure 2.4: condition number of Sigma_w vs demonstrations",
    [](const Params& p) { return std::make_unique<ConditionNumberExperiment>(p); });
TTLAB_REGISTER_EXPERIMENT(
    "promp_ball_em",
    "Figure 2.5: EM log-likelihood per iteration and ball prediction error, Algorithm 1 vs 2",
    [](const Params& p) { return std::make_unique<BallEmExperiment>(p); });
TTLAB_REGISTER_EXPERIMENT(
    "promp_parameter_convergence",
    "Figure 2.7: ProMP parameter error vs demonstrations, adversarial 4-DoF reference",
    [](const Params& p) { return std::make_unique<ParameterConvergenceExperiment>(p); });

}  // namespace
}  // namespace ttlab::experiments
