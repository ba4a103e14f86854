// Ball forecasting experiments of thesis chapter 4.
//
//   forecast_error_vs_horizon (thesis fig. 4.3, configs/fig_4_3.yaml): error (distance of the
//            predicted mean to the true position, cm) vs prediction horizon given the first `observed_steps` observations, for each model, plus the
//            log-likelihood of the truth under each model's per-step Gaussian. Rows:
//            dataset, model, horizon_steps, mean_error_cm, std_error_cm, median_error_cm,
//            mean_error_no_net_cm (over the test flights that did not touch the net: the
//            physics model knows the net, the networks have seen few such flights, and the
//            few they get metres wrong dominate the plain mean), minus_physics_no_net_cm and
//            its 95% interval minus_physics_ci95_{lo,hi}_cm (the model's error minus the
//            physics model's on the same flights clear of the net), its sd, number of pairs
//            and the flights a run needs for the interval to decide (minus_physics_sd_cm,
//            minus_physics_n, minus_physics_flights_needed: addPairedDifference), loglik_truth, n.
//   forecast_error_vs_observations (thesis fig. 4.4, configs/fig_4_4.yaml): mean error over the
//            rest of the flight vs number of observed steps. Rows: dataset, model,
//            observed_steps, mean_error_cm, mean_error_no_net_cm (as forecast_error_vs_horizon).
// One trial = one test flight. prepare() simulates the training and test flights
// (experiments/lab/forecast_data.h; `dataset: nospin | spin` picks the launch spin and the vision
// error model), or, when the data set's section names a `ttlab record` folder in `recorded`,
// takes MuJoCo flights from it seen through geometric vision (experiments/lab/forecast_vision.h);
// then trains the TVAE and LSTM on the training flights (or loads them from `tvae_model` /
// `lstm_model`). Params (strict):
//   dataset, models, observed_steps, horizons (forecast_error_vs_horizon), test_flights, samples,
//   nospin: {flight keys, recorded, floor_z_m, vision: {...}}, spin: {same}, train_flights,
//   physics: {fit_points, poly_degree, refine_with_physics}, ekf: {accel_noise_m2_s3, init_points},
//   tvae: {...}, lstm: {...}, training: {...} (both networks), tvae_training: {...} (the TVAE's,
//   unset keys as in training), tvae_model, lstm_model
#include <algorithm>
#include <cmath>
#include <optional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>

#include "core/check.h"
#include "core/forecast/ekf_forecaster.h"
#include "core/forecast/physics_forecaster.h"
#include "core/random.h"
#include "experiments/harness/experiment.h"
#include "experiments/lab/forecast_data.h"
#include "experiments/lab/forecast_vision.h"
#include "experiments/lab/nn_models.h"
#include "experiments/harness/harness.h"
#include "experiments/harness/stats.h"

namespace ttlab::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDt = 1.0 / 180.0;

// Launch and vision error model of the two data sets. nospin: the thesis's simulation (physics
// as the physics model assumes, 1 cm white noise). spin: launches with up to 200 rad/s of spin
// about a random axis, seen with 1 cm noise, 5% missing frames and 2% gross outliers.
FlightDataConfig datasetDefaults(const std::string& name) {
  FlightDataConfig c;
  c.max_steps = 200;
  c.noise_m = 0.01;
  if (name == "spin") {
    c.spin_max_rad_s = 200.0;
    c.missing_prob = 0.05;
    c.outlier_prob = 0.02;
  }
  return c;
}

FlightDataConfig readDataset(const Params& p, const std::string& name) {
  const FlightDataConfig d = datasetDefaults(name);
  const Params s = p.section(name);
  FlightDataConfig c = readFlightDataConfig(s);
  // FlightDataConfig::read defaults are the generic ones; apply the data set's where unset.
  if (!s.has("max_steps")) c.max_steps = d.max_steps;
  if (!s.has("spin_max_rad_s")) c.spin_max_rad_s = d.spin_max_rad_s;
  if (!s.has("missing_prob")) c.missing_prob = d.missing_prob;
  if (!s.has("outlier_prob")) c.outlier_prob = d.outlier_prob;
  if (!s.has("noise_m")) c.noise_m = d.noise_m;
  return c;
}

// A data set from a `ttlab record` folder instead of simulation: MuJoCo flights (cut where the
// ball reaches the floor) seen through geometric vision (experiments/lab/forecast_vision.h). The
// first train_flights trajectories train, the last test_flights test.
struct RecordedSource {
  std::string dataset;  // empty: simulated flights
  double floor_z_m = 0.1;
  GeometricVisionConfig vision;
};

RecordedSource readRecordedSource(const Params& p) {
  RecordedSource r;
  r.dataset = p.has("recorded") ? p.path("recorded") : "";
  r.floor_z_m = p.number("floor_z_m", r.floor_z_m, -10.0, 10.0);
  r.vision = readGeometricVisionConfig(p.section("vision"));
  return r;
}

struct ForecastSetup {
  std::string dataset;
  std::vector<std::string> models;
  FlightDataConfig flights;
  RecordedSource recorded;
  int train_flights = 2000;
  int test_flights = 200;
  int samples = 30;
  PhysicsForecasterConfig physics;
  EkfConfig ekf;
  nn::TvaeConfig tvae;
  nn::LstmConfig lstm;
  nn::NnTrainOptions training, tvae_training;
  std::string tvae_model, lstm_model;
};

ForecastSetup readForecastSetup(const Params& p) {
  ForecastSetup s;
  s.dataset = p.choice("dataset", {"nospin", "spin"});
  // Both data set sections are always readable (the sweep picks one).
  const FlightDataConfig nospin = readDataset(p, "nospin");
  const FlightDataConfig spin = readDataset(p, "spin");
  s.flights = s.dataset == "spin" ? spin : nospin;
  const RecordedSource recorded_nospin = readRecordedSource(p.section("nospin"));
  const RecordedSource recorded_spin = readRecordedSource(p.section("spin"));
  s.recorded = s.dataset == "spin" ? recorded_spin : recorded_nospin;
  const ConfigValue* models = p.raw("models");
  if (models == nullptr) {
    s.models = {"physics", "ekf", "tvae", "lstm"};
  } else {
    if (!models->isSequence() || models->items().empty()) {
      p.fail("models", "expected a list of physics, ekf, tvae, lstm");
    }
    for (const ConfigValue& m : models->items()) {
      if (m.text() != "physics" && m.text() != "ekf" && m.text() != "tvae" &&
          m.text() != "lstm") {
        p.fail("models", "unknown model \"" + m.text() + "\", expected physics, ekf, tvae, lstm");
      }
      s.models.push_back(m.text());
    }
  }
  s.train_flights = static_cast<int>(p.integer("train_flights", 2000, 2, 1000000));
  s.test_flights = static_cast<int>(p.integer("test_flights", 200, 1, 1000000));
  s.samples = static_cast<int>(p.integer("samples", 30, 2, 10000));
  const Params ph = p.section("physics");
  s.physics.fit.fit_points = static_cast<int>(ph.integer("fit_points", 30, 4, 10000));
  s.physics.fit.poly_degree = static_cast<int>(ph.integer("poly_degree", 2, 1, 5));
  s.physics.fit.refine_with_physics = ph.boolean("refine_with_physics", true);
  s.physics.fit.noise_std_m = s.flights.noise_m > 0 ? s.flights.noise_m : 1e-3;
  const Params ek = p.section("ekf");
  s.ekf.accel_noise_m2_s3 = ek.number("accel_noise_m2_s3", 1.0, 0.0, 1e6);
  s.ekf.init_points = static_cast<int>(ek.integer("init_points", 12, 4, 10000));
  s.ekf.noise_std_m = s.physics.fit.noise_std_m;
  s.tvae = readTvaeConfig(p.section("tvae"));
  s.lstm = readLstmConfig(p.section("lstm"));
  s.training = readTrainOptions(p.section("training"));
  s.tvae_training = readTrainOptions(p.section("tvae_training"), s.training);
  s.tvae_model = p.has("tvae_model") ? p.path("tvae_model") : "";
  s.lstm_model = p.has("lstm_model") ? p.path("lstm_model") : "";
  return s;
}

// Data and trained models of one cell.
struct ForecastBench {
  FlightDataSet test;
  std::map<std::string, std::shared_ptr<const BallForecaster>> models;

  void prepare(const ForecastSetup& s, std::mt19937_64& rng) {
    const std::uint64_t seed = rng();
    FlightDataConfig train_cfg = s.flights, test_cfg = s.flights;
    train_cfg.count = s.train_flights;
    test_cfg.count = s.test_flights;
    auto needs = [&](const std::string& m) {
      return std::find(s.models.begin(), s.models.end(), m) != s.models.end();
    };
    const bool train_needed =
        (needs("tvae") && s.tvae_model.empty()) || (needs("lstm") && s.lstm_model.empty());
    FlightDataSet train;
    if (s.recorded.dataset.empty()) {
      test = simulateFlights(test_cfg, deriveSeed(seed, {2}));
      if (train_needed) train = simulateFlights(train_cfg, deriveSeed(seed, {1}));
    } else {
      std::vector<char> net_hit;
      const auto flights = readRecordedFlights(s.recorded.dataset, s.recorded.floor_z_m, &net_hit);
      const int n = static_cast<int>(flights.size());
      const int needed = s.test_flights + (train_needed ? s.train_flights : 0);
      TTLAB_CHECK(n >= needed, "forecast_accuracy", s.recorded.dataset, " has ", n,
                  " trajectories, test_flights (+ train_flights when training) need ", needed);
      const GeometricVision vision(s.recorded.vision);
      test = observeFlights(flights, n - s.test_flights, s.test_flights, s.flights.max_steps,
                            vision, deriveSeed(seed, {2}));
      test.hit_net.assign(net_hit.end() - s.test_flights, net_hit.end());
      if (train_needed) {
        train = observeFlights(flights, 0, s.train_flights, s.flights.max_steps, vision,
                               deriveSeed(seed, {1}));
      }
    }
    nn::NnTrainOptions options = s.training, tvae_options = s.tvae_training;
    options.seed = tvae_options.seed = deriveSeed(seed, {3});
    for (const std::string& m : s.models) {
      if (m == "physics") models[m] = std::make_shared<PhysicsForecaster>(s.physics);
      if (m == "ekf") models[m] = std::make_shared<EkfForecaster>(s.ekf);
      if (m == "tvae") {
        models[m] = !s.tvae_model.empty()
                        ? loadForecasterModel(s.tvae_model)
                        : nnModels().trainTvae(train.observed, s.tvae, tvae_options);
      }
      if (m == "lstm") {
        models[m] = !s.lstm_model.empty()
                        ? loadForecasterModel(s.lstm_model)
                        : nnModels().trainLstm(train.observed, s.lstm, options);
      }
    }
    // Inference runs in the trials, possibly on several harness threads: one torch thread each.
    // (LibTorch is loaded only when a network is among the models.)
    if (models.count("tvae") > 0 || models.count("lstm") > 0) nnModels().setTorchThreads(1);
  }

  // 1 if test flight i touched the net, 0 if not, NaN if unknown.
  double netHit(int i) const { return test.hit_net.empty() ? kNaN : test.hit_net[i]; }

  // Forecast of flight i from its first `observed` observations over the next `steps` frames
  // (capped at the flight's end); nullopt if the model cannot forecast from this input.
  std::optional<BallForecast> forecast(const std::string& model, int i, int observed, int steps,
                                       int samples, std::mt19937_64& rng) const {
    const SampledTrajectory& o = test.observed[i];
    if (observed >= o.size()) return std::nullopt;
    steps = std::min(steps, o.size() - observed);
    const ForecastGrid grid{o.time(observed), kDt, steps};
    try {
      return models.at(model)->forecast(o.observations(observed), grid, samples, rng);
    } catch (const std::invalid_argument&) {
      // Too few valid observations for this model (e.g. the EKF's initialisation), or a grid
      // beyond the TVAE's horizon: undefined for this trial, not a failure of the run.
      return std::nullopt;
    }
  }
};

// The paired difference's columns: mean, 95% t interval, sd, n, and the flights clear of the net
// a run needs for its 95% interval to exclude zero with 80% power if mean and sd are the true
// ones: ((z_0.975 + z_0.8) sd / mean)^2 (normal approximation; how the report run is sized).
void addPairedDifference(const std::vector<double>& diff, ResultRow* row) {
  const Interval ci = diff.size() >= 2 ? meanInterval(diff) : Interval{kNaN, kNaN};
  const double m = diff.empty() ? kNaN : mean(diff);
  const double sd = diff.size() >= 2 ? stddev(diff) : kNaN;
  constexpr double kZ = 1.959964 + 0.841621;
  row->add("minus_physics_no_net_cm", m);
  row->add("minus_physics_ci95_lo_cm", ci.lo);
  row->add("minus_physics_ci95_hi_cm", ci.hi);
  row->add("minus_physics_sd_cm", sd);
  row->add("minus_physics_n", static_cast<double>(diff.size()));
  row->add("minus_physics_flights_needed",
           m != 0 && std::isfinite(sd) ? std::ceil(std::pow(kZ * sd / m, 2)) : kNaN);
}

class ErrorVsHorizon final : public Experiment {
 public:
  ErrorVsHorizon(ForecastSetup setup, int observed, std::vector<int> horizons)
      : s_(std::move(setup)), observed_(observed), horizons_(std::move(horizons)) {}

  std::vector<MetricSpec> metrics() const override {
    std::vector<MetricSpec> m;
    for (const auto& model : s_.models) {
      for (int h : horizons_) m.push_back({"err_" + model + "_" + std::to_string(h)});
      for (int h : horizons_) m.push_back({"ll_" + model + "_" + std::to_string(h)});
    }
    m.push_back({"net_hit"});  // 1 if the test flight touched the net, NaN if unknown
    return m;
  }

  void prepare(std::mt19937_64& rng) override { bench_.prepare(s_, rng); }

  TrialRecord runTrial(std::int64_t trial, std::mt19937_64& rng) const override {
    TTLAB_CHECK(trial < s_.test_flights, "forecast_error_vs_horizon", "trial ", trial, " but only ",
                s_.test_flights, " test flights (set params.test_flights >= trials)");
    TrialRecord r;
    const int i = static_cast<int>(trial);
    const SampledTrajectory& truth = bench_.test.truth[i];
    for (const auto& model : s_.models) {
      const auto f = bench_.forecast(model, i, observed_, horizons_.back(), s_.samples, rng);
      std::vector<double> ll;
      for (int h : horizons_) {
        // Horizon h = h frames after the last observation, i.e. grid step h - 1.
        const int k = h - 1;
        if (!f || k >= f->numSteps()) {
          r.push_back(kNaN);
          ll.push_back(kNaN);
          continue;
        }
        const Eigen::Vector3d& p = truth.p_WBall_m[observed_ + k];
        r.push_back(100.0 * (f->mean_WBall_m[k] - p).norm());
        ll.push_back(f->logLikelihood(k, p));
      }
      r.insert(r.end(), ll.begin(), ll.end());
    }
    r.push_back(bench_.netHit(i));
    return r;
  }

  std::vector<ResultRow> aggregate(const std::vector<TrialRecord>& trials) const override {
    std::vector<ResultRow> rows;
    const std::size_t net_col = 2 * horizons_.size() * s_.models.size();
    const auto physics_it = std::find(s_.models.begin(), s_.models.end(), "physics");
    const std::size_t physics_col = 2 * horizons_.size() * (physics_it - s_.models.begin());
    std::size_t col = 0;
    for (const auto& model : s_.models) {
      const std::size_t err_col = col, ll_col = col + horizons_.size();
      for (std::size_t j = 0; j < horizons_.size(); ++j) {
        std::vector<double> err, ll, err_no_net;
        for (const auto& t : trials) {
          if (std::isfinite(t[err_col + j])) {
            err.push_back(t[err_col + j]);
            if (t[net_col] == 0.0) err_no_net.push_back(t[err_col + j]);
          }
          if (std::isfinite(t[ll_col + j])) ll.push_back(t[ll_col + j]);
        }
        ResultRow row;
        row.add("model", model);
        row.add("horizon_steps", static_cast<double>(horizons_[j]));
        row.add("mean_error_cm", err.empty() ? kNaN : mean(err));
        row.add("std_error_cm", err.size() < 2 ? kNaN : stddev(err));
        row.add("median_error_cm", err.empty() ? kNaN : median(err));
        row.add("mean_error_no_net_cm", err_no_net.empty() ? kNaN : mean(err_no_net));
        // Paired with physics on the same flights (the flights' spread cancels): model error
        // minus physics error, mean and 95% t interval, over the flights clear of the net.
        std::vector<double> diff;
        if (physics_it != s_.models.end()) {
          for (const auto& t : trials) {
            const double a = t[err_col + j], b = t[physics_col + j];
            if (std::isfinite(a) && std::isfinite(b) && t[net_col] == 0.0) diff.push_back(a - b);
          }
        }
        addPairedDifference(diff, &row);
        row.add("loglik_truth", ll.empty() ? kNaN : mean(ll));
        row.add("n", static_cast<double>(err.size()));
        rows.push_back(row);
      }
      col += 2 * horizons_.size();
    }
    return rows;
  }

 private:
  ForecastSetup s_;
  int observed_;
  std::vector<int> horizons_;
  ForecastBench bench_;
};

class ErrorVsObservations final : public Experiment {
 public:
  ErrorVsObservations(ForecastSetup setup, std::vector<int> observed, int future)
      : s_(std::move(setup)), observed_(std::move(observed)), future_(future) {}

  std::vector<MetricSpec> metrics() const override {
    std::vector<MetricSpec> m;
    for (const auto& model : s_.models) {
      for (int n : observed_) m.push_back({"err_" + model + "_" + std::to_string(n)});
    }
    m.push_back({"net_hit"});  // as forecast_error_vs_horizon
    return m;
  }

  void prepare(std::mt19937_64& rng) override { bench_.prepare(s_, rng); }

  TrialRecord runTrial(std::int64_t trial, std::mt19937_64& rng) const override {
    TTLAB_CHECK(trial < s_.test_flights, "forecast_error_vs_observations", "trial ", trial,
                " but only ", s_.test_flights, " test flights (set params.test_flights >= trials)");
    TrialRecord r;
    const int i = static_cast<int>(trial);
    const SampledTrajectory& truth = bench_.test.truth[i];
    for (const auto& model : s_.models) {
      for (int n : observed_) {
        // The rest of the flight, but never past the TVAE's horizon, so all models are scored
        // on the same frames.
        const int steps = std::min(future_, s_.tvae.horizon_steps - n);
        const auto f = steps > 0 ? bench_.forecast(model, i, n, steps, s_.samples, rng)
                                 : std::nullopt;
        if (!f || f->numSteps() == 0) {
          r.push_back(kNaN);
          continue;
        }
        double sum = 0;
        for (int k = 0; k < f->numSteps(); ++k) {
          sum += (f->mean_WBall_m[k] - truth.p_WBall_m[n + k]).norm();
        }
        r.push_back(100.0 * sum / f->numSteps());
      }
    }
    r.push_back(bench_.netHit(i));
    return r;
  }

  std::vector<ResultRow> aggregate(const std::vector<TrialRecord>& trials) const override {
    std::vector<ResultRow> rows;
    const std::size_t net_col = observed_.size() * s_.models.size();
    std::size_t col = 0;
    for (const auto& model : s_.models) {
      for (int n : observed_) {
        std::vector<double> err, err_no_net;
        for (const auto& t : trials) {
          if (!std::isfinite(t[col])) continue;
          err.push_back(t[col]);
          if (t[net_col] == 0.0) err_no_net.push_back(t[col]);
        }
        ResultRow row;
        row.add("model", model);
        row.add("observed_steps", static_cast<double>(n));
        row.add("mean_error_cm", err.empty() ? kNaN : mean(err));
        row.add("mean_error_no_net_cm", err_no_net.empty() ? kNaN : mean(err_no_net));
        row.add("n", static_cast<double>(err.size()));
        rows.push_back(row);
        ++col;
      }
    }
    return rows;
  }

 private:
  ForecastSetup s_;
  std::vector<int> observed_;
  int future_;
  ForecastBench bench_;
};

std::vector<int> readSteps(const Params& p, const char* key, std::vector<double> fallback) {
  std::vector<int> out;
  for (double v : p.numbers(key, fallback, 1, 100000)) {
    if (v != std::floor(v)) p.fail(key, "expected whole numbers of frames");
    if (!out.empty() && v <= out.back()) p.fail(key, "expected increasing values");
    out.push_back(static_cast<int>(v));
  }
  if (out.empty()) p.fail(key, "expected at least one value");
  return out;
}

std::unique_ptr<Experiment> makeErrorVsHorizon(const Params& p) {
  ForecastSetup s = readForecastSetup(p);
  const int observed = static_cast<int>(p.integer("observed_steps", 30, 1, 100000));
  std::vector<int> horizons =
      readSteps(p, "horizons", {1, 5, 10, 20, 40, 60, 80, 100, 120, 150});
  if (observed + horizons.back() > s.tvae.horizon_steps) {
    p.fail("horizons", "observed_steps + the longest horizon exceed tvae.horizon_steps");
  }
  return std::make_unique<ErrorVsHorizon>(std::move(s), observed, std::move(horizons));
}

std::unique_ptr<Experiment> makeErrorVsObservations(const Params& p) {
  ForecastSetup s = readForecastSetup(p);
  std::vector<int> observed =
      readSteps(p, "observed_steps", {10, 20, 30, 40, 50, 75, 100, 125, 150});
  const int future = static_cast<int>(p.integer("future_steps", 200, 1, 100000));
  return std::make_unique<ErrorVsObservations>(std::move(s), std::move(observed), future);
}

TTLAB_REGISTER_EXPERIMENT("forecast_error_vs_horizon",
                          "Ball forecasting error vs horizon: physics, EKF, TVAE, LSTM",
                          makeErrorVsHorizon);
TTLAB_REGISTER_EXPERIMENT("forecast_error_vs_observations",
                          "Ball forecasting error vs number of observations",
                          makeErrorVsObservations);
TTLAB_RENAMED_EXPERIMENT("fig_4_3", "forecast_error_vs_horizon");
TTLAB_RENAMED_EXPERIMENT("fig_4_4", "forecast_error_vs_observations");

}  // namespace
}  // namespace ttlab::experiments
