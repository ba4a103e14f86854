// Tracker reliability through the vision pipeline: with 4 cameras and <= 25% outliers the
// tracked stream must have no position > 10 cm off the true ball in 100k frames.
//
//   tracker_reliability  one trial = one ball flight. Every 180 Hz frame of the flight's true
//            positions is seen by a camera rig (vision/detection_sim.h: pinhole projection, 1.3 px
//            Gaussian noise, each report replaced by a uniformly random pixel with probability
//            `detection_outlier_prob`), each report is then lost with probability
//            `detection_miss_prob` (a detector that sees nothing), the rest go to consensus
//            (vision/consensus.h, `consensus`, robust by default with the play-volume gate) and its positions — the raw stream — into
//            core/ball/ball_tracker.h gated by the physics forecaster (or the EKF) — the tracked stream:
//            the positions the tracker accepts, including the bootstrap window's inliers.
// A position is gross if it is more than `gross_error_cm` from the true ball at that frame; a raw
// inlier is a non-gross raw position, and it is dropped if the tracker does not accept it.
// One result row per cell: frame and position counts summed over the cell's flights, gross-error
// counts with their rate's exact one-sided 95% upper bound (Clopper-Pearson; for zero events
// ~3/n, the rule of three), dropped-inlier rate, mean/max error.
//
// Flights, `flights.source`:
//   world:   a `ttlab record` dataset (experiments/cli/world_cli.cc; MuJoCo world, spin, table bounces):
//            `flights.dataset` is its folder; trial i uses trajectory i; frames from the first
//            with z < `flights.floor_z_m` on are cut (the ball is on the floor).
//   physics: core/ball_physics flights (drag, Magnus, table bounce) launched as in
//            experiments/lab/forecast_data.h with spin up to `flights.spin_max_rad_s` about a random
//            axis, until the floor or `flights.max_steps` frames.
// Vision and rig: experiments/lab/forecast_vision.h (empty `rig` = the world's 4-camera ceiling rig).
// Params (strict): detection_outlier_prob, detection_miss_prob, pixel_noise_px, epsilon_px,
// consensus, gate_m{min, max}, gross_error_cm, rig,
// flights{source, dataset, floor_z_m, spin_max_rad_s, max_steps},
// tracker{forecaster, fit_points, noise_std_m, gate_chi2, bootstrap_frames, bootstrap_max_dropped,
// bootstrap_max_rms_m, lost_after}.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "core/ball/ball_tracker.h"
#include "core/check.h"
#include "core/forecast/ekf_forecaster.h"
#include "core/forecast/physics_forecaster.h"
#include "core/random.h"
#include "experiments/harness/experiment.h"
#include "experiments/lab/forecast_data.h"
#include "experiments/lab/forecast_vision.h"

namespace ttlab::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kFrameDt = 1.0 / 180.0;

// log P(X <= k) for X ~ Binomial(n, p), 0 < p < 1.
double logBinomialCdf(std::int64_t k, std::int64_t n, double p) {
  const double lp = std::log(p), lq = std::log1p(-p);
  double m = -std::numeric_limits<double>::infinity(), sum = 0.0;
  std::vector<double> terms;
  terms.reserve(static_cast<std::size_t>(k + 1));
  for (std::int64_t j = 0; j <= k; ++j) {
    const double t = std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0) +
                     j * lp + (n - j) * lq;
    terms.push_back(t);
    m = std::max(m, t);
  }
  for (double t : terms) sum += std::exp(t - m);
  return m + std::log(sum);
}

// Exact (Clopper-Pearson) one-sided upper confidence bound on a rate with k events in n trials:
// the p at which P(X <= k) = 1 - level. k = 0 gives 1 - (1 - level)^(1/n) (~3/n at 95%).
double clopperPearsonUpper(std::int64_t k, std::int64_t n, double level = 0.95) {
  if (n <= 0) return kNaN;
  if (k >= n) return 1.0;
  const double target = std::log(1.0 - level);
  double lo = static_cast<double>(k) / n, hi = 1.0;
  for (int it = 0; it < 200 && hi - lo > 1e-12 * std::max(hi, 1e-300); ++it) {
    const double mid = 0.5 * (lo + hi);
    // The CDF falls as p grows: above the target means the bound is larger.
    if (mid <= 0.0 || logBinomialCdf(k, n, mid) > target) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return hi;
}

// Per-trial metrics, in this order.
enum Metric {
  kFrames,
  kRawPositions,
  kRawGross,
  kRawErrorSum,
  kRawInliers,
  kRawInlierErrorSum,
  kTracked,
  kTrackedGross,
  kTrackedErrorSum,
  kTrackedMaxError,
  kInliersAccepted,
  kMetricCount
};

class TrackerReliability final : public Experiment {
 public:
  explicit TrackerReliability(const Params& p) {
    vision_ = readGeometricVisionConfig(p);
    gross_m_ = 0.01 * p.number("gross_error_cm", 10.0, 0.0);

    const Params f = p.section("flights");
    source_ = f.choice("source", {"world", "physics"}, "physics");
    dataset_ = f.has("dataset") ? f.path("dataset") : "";
    if (source_ == "world" && dataset_.empty()) {
      p.fail("flights", "source: world needs flights.dataset (a `ttlab record` folder)");
    }
    floor_z_m_ = f.number("floor_z_m", 0.1, -10.0, 10.0);
    physics_flights_.spin_max_rad_s = f.number("spin_max_rad_s", 200.0, 0.0, 10000.0);
    physics_flights_.max_steps = static_cast<int>(f.integer("max_steps", 300, 10, 100000));
    physics_flights_.noise_m = 0.0;
    physics_flights_.count = 1;

    const Params t = p.section("tracker");
    forecaster_kind_ = t.choice("forecaster", {"physics", "ekf"}, "physics");
    fit_points_ = static_cast<int>(t.integer("fit_points", 20, 4, 10000));
    tracker_.noise_std_m = t.number("noise_std_m", 0.01, 1e-6, 1.0);
    tracker_.gate_chi2 = t.number("gate_chi2", 16.27, 1e-6);
    tracker_.bootstrap_frames = static_cast<int>(t.integer("bootstrap_frames", 10, 5, 1000));
    tracker_.bootstrap_max_dropped =
        static_cast<int>(t.integer("bootstrap_max_dropped", 2, 0, tracker_.bootstrap_frames - 4));
    tracker_.bootstrap_max_rms_m = t.number("bootstrap_max_rms_m", 0.02, 1e-6, 1.0);
    tracker_.lost_after = static_cast<int>(t.integer("lost_after", 20, 1, 100000));
  }

  std::vector<MetricSpec> metrics() const override {
    return {{"frames"},          {"raw_positions"},    {"raw_gross"},       {"raw_error_sum_m"},
            {"raw_inliers"},     {"raw_inlier_error_sum_m"}, {"tracked"},   {"tracked_gross"},
            {"tracked_error_sum_m"}, {"tracked_max_error_m"}, {"inliers_accepted"}};
  }

  void prepare(std::mt19937_64&) override {
    camera_ = std::make_unique<GeometricVision>(vision_);
    if (forecaster_kind_ == "physics") {
      PhysicsForecasterConfig pc;
      pc.fit.fit_points = fit_points_;
      pc.fit.noise_std_m = tracker_.noise_std_m;
      forecaster_ = std::make_shared<PhysicsForecaster>(pc);
    } else {
      EkfConfig ec;
      ec.noise_std_m = tracker_.noise_std_m;
      forecaster_ = std::make_shared<EkfForecaster>(ec);
    }
    if (source_ == "world") recorded_ = readRecordedFlights(dataset_, floor_z_m_);
  }

  TrialRecord runTrial(std::int64_t trial, std::mt19937_64& rng) const override {
    std::vector<Eigen::Vector3d> truth;
    if (source_ == "world") {
      TTLAB_CHECK(trial < static_cast<std::int64_t>(recorded_.size()), "tracker_reliability",
                  "trial ", trial, " but the dataset ", dataset_, " has only ", recorded_.size(),
                  " trajectories (set trials <= that)");
      truth = recorded_[static_cast<std::size_t>(trial)];
    } else {
      const FlightDataSet one = simulateFlights(physics_flights_, rng());
      truth = one.truth[0].p_WBall_m;
    }
    const int n = static_cast<int>(truth.size());

    BallTracker tracker(forecaster_, tracker_);
    std::vector<Eigen::Vector3d> raw(n, Eigen::Vector3d::Constant(kNaN));
    std::vector<char> accepted(n, 0);
    auto frameOf = [](double t_s) { return static_cast<int>(std::lround(t_s / kFrameDt)); };

    for (int k = 0; k < n; ++k) {
      raw[k] = camera_->observe(truth[k], rng);
      BallObservation z;
      z.t_s = k * kFrameDt;
      z.p_WBall_m = raw[k];
      const BallTracker::Decision d = tracker.update(z, rng);
      if (d == BallTracker::Decision::kAccepted) accepted[k] = 1;
      if (d == BallTracker::Decision::kStarted) {
        for (const BallObservation& o : tracker.trajectory()) accepted[frameOf(o.t_s)] = 1;
      }
    }

    TrialRecord r(kMetricCount, 0.0);
    r[kFrames] = n;
    for (int k = 0; k < n; ++k) {
      if (!raw[k].allFinite()) continue;
      const double e = (raw[k] - truth[k]).norm();
      const bool gross = e > gross_m_;
      r[kRawPositions] += 1;
      r[kRawGross] += gross;
      r[kRawErrorSum] += e;
      if (!gross) {
        r[kRawInliers] += 1;
        r[kRawInlierErrorSum] += e;
        r[kInliersAccepted] += accepted[k];
      }
      if (accepted[k]) {
        r[kTracked] += 1;
        r[kTrackedGross] += gross;
        r[kTrackedErrorSum] += e;
        r[kTrackedMaxError] = std::max(r[kTrackedMaxError], e);
      }
    }
    return r;
  }

  std::vector<ResultRow> aggregate(const std::vector<TrialRecord>& trials) const override {
    std::vector<double> sum(kMetricCount, 0.0);
    double max_error = 0.0;
    for (const TrialRecord& t : trials) {
      for (int m = 0; m < kMetricCount; ++m) sum[m] += t[m];
      max_error = std::max(max_error, t[kTrackedMaxError]);
    }
    auto count = [&](Metric m) { return static_cast<std::int64_t>(std::llround(sum[m])); };
    auto ratio = [](double a, double b) { return b > 0 ? a / b : kNaN; };
    ResultRow row;
    row.add("flights", static_cast<double>(trials.size()));
    row.add("frames", sum[kFrames]);
    row.add("raw_positions", sum[kRawPositions]);
    row.add("raw_gross", sum[kRawGross]);
    row.add("raw_gross_rate", ratio(sum[kRawGross], sum[kRawPositions]));
    row.add("raw_gross_rate_ub95", clopperPearsonUpper(count(kRawGross), count(kRawPositions)));
    row.add("tracked_positions", sum[kTracked]);
    row.add("tracked_gross", sum[kTrackedGross]);
    row.add("tracked_gross_rate", ratio(sum[kTrackedGross], sum[kTracked]));
    row.add("tracked_gross_rate_ub95", clopperPearsonUpper(count(kTrackedGross), count(kTracked)));
    row.add("dropped_inlier_rate", 1.0 - ratio(sum[kInliersAccepted], sum[kRawInliers]));
    row.add("tracked_frame_rate", ratio(sum[kTracked], sum[kFrames]));
    row.add("raw_mean_error_cm", 100.0 * ratio(sum[kRawErrorSum], sum[kRawPositions]));
    row.add("raw_inlier_mean_error_cm", 100.0 * ratio(sum[kRawInlierErrorSum], sum[kRawInliers]));
    row.add("tracked_mean_error_cm", 100.0 * ratio(sum[kTrackedErrorSum], sum[kTracked]));
    row.add("tracked_max_error_cm", 100.0 * max_error);
    return {row};
  }

 private:
  GeometricVisionConfig vision_;
  double gross_m_ = 0.1;
  std::string source_, dataset_;
  double floor_z_m_ = 0.1;
  FlightDataConfig physics_flights_;
  std::string forecaster_kind_;
  int fit_points_ = 20;
  BallTrackerConfig tracker_;

  std::unique_ptr<GeometricVision> camera_;
  std::shared_ptr<const BallForecaster> forecaster_;
  std::vector<std::vector<Eigen::Vector3d>> recorded_;
};

std::unique_ptr<Experiment> makeTrackerReliability(const Params& p) {
  return std::make_unique<TrackerReliability>(p);
}

TTLAB_REGISTER_EXPERIMENT("tracker_reliability",
                          "Gross errors of the raw consensus stream and the tracked stream through "
                          "the vision pipeline",
                          makeTrackerReliability);

}  // namespace
}  // namespace ttlab::experiments
