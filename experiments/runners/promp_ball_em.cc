// promp_ball_em (configs/fig_2_5.yaml): thesis figure 2.5 and section 2.2.3, the EM
// log-likelihood per iteration of Algorithm 1 vs 2 on ball flights (D = 3) with missing
// observations, and the error predicting the ball at t = 1.2 s from the first 160 ms.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/ball/ball_physics.h"
#include "core/promp/promp_learning.h"
#include "core/random.h"
#include "experiments/harness/experiment.h"

namespace ttlab::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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

TTLAB_REGISTER_EXPERIMENT(
    "promp_ball_em",
    "Figure 2.5: EM log-likelihood per iteration and ball prediction error, Algorithm 1 vs 2",
    [](const Params& p) { return std::make_unique<BallEmExperiment>(p); });

}  // namespace
}  // namespace ttlab::experiments
