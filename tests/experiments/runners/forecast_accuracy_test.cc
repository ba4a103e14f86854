// Tests for experiments/runners/forecast_accuracy.cc: CI-sized runs of configs/fig_4_3.yaml and
// configs/fig_4_4.yaml checked against the orderings of thesis figs. 4.3 and 4.4, and determinism.
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

// CI size: 400 training flights, 30 test flights; the configured TVAE (residual output on the
// bounce-aware baseline) at 128 units and 100 epochs, the LSTM at 16 units and 10 epochs (far
// from trained: only orderings that do not depend on its quality are checked). README has the
// thesis-size results.
const std::vector<std::string> kCiOverrides = {
    "trials=30", "params.test_flights=30", "params.train_flights=400",
    "params.training.max_epochs=10", "params.training.patience=10",
    "params.lstm.hidden_units=16", "params.tvae.hidden_units=128", "params.tvae.latent_dim=16",
    "params.tvae_training.max_epochs=100", "params.tvae_training.patience=100",
    "params.tvae_training.lr_decay=0.98", "params.training.threads=1"};

RunSummary run(const std::string& config, std::vector<std::string> overrides,
               const std::string& out_dir) {
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/" + config;
  options.out_dir = out_dir;
  options.overrides = std::move(overrides);
  options.jobs = 2;
  options.progress = false;
  return runExperimentConfig(options);
}

class Fig43Test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    testing::TempDir dir;
    const RunSummary s = run("fig_4_3.yaml", kCiOverrides, dir.str());
    for (const ResultRow& row : s.rows) {
      const std::string key = testing::columnText(row, "dataset") + "/" + testing::columnText(row, "model") + "/" +
                              std::to_string(std::lround(testing::columnNumber(row, "horizon_steps")));
      for (const char* column : {"mean_error_cm", "mean_error_no_net_cm", "median_error_cm",
                                 "loglik_truth"}) {
        values_[std::string(column) + "/" + key] = testing::columnNumber(row, column);
      }
    }
  }
  static double value(const char* column, const std::string& dataset, const std::string& model,
                      int h) {
    return values_.at(std::string(column) + "/" + dataset + "/" + model + "/" + std::to_string(h));
  }
  static double error(const std::string& d, const std::string& m, int h) {
    return value("mean_error_cm", d, m, h);
  }
  // Mean over the test flights that did not touch the net.
  static double errorNoNet(const std::string& d, const std::string& m, int h) {
    return value("mean_error_no_net_cm", d, m, h);
  }
  static double medianError(const std::string& d, const std::string& m, int h) {
    return value("median_error_cm", d, m, h);
  }
  static double loglik(const std::string& d, const std::string& m, int h) {
    return value("loglik_truth", d, m, h);
  }
  static std::map<std::string, double> values_;  // "column/dataset/model/horizon"
};
std::map<std::string, double> Fig43Test::values_;

TEST_F(Fig43Test, PhysicsIsTheOptimumWithoutSpin) {
  // The simulator's own law: 1 cm noise on 30 observations; the mean over 30 flights at 150
  // frames was 3.8 cm (a few flights whose bounce the uncertain state mispredicts dominate it);
  // 5 cm allows for the sample.
  EXPECT_LT(error("nospin", "physics", 150), 5.0);
  for (const char* m : {"ekf", "tvae", "lstm"}) {
    EXPECT_LE(error("nospin", "physics", 150), error("nospin", m, 150)) << m;
  }
}

TEST_F(Fig43Test, TvaeIsAboutEqualToPhysicsAtShortHorizonsWithoutSpin) {
  // Thesis fig. 4.3a: TVAE and physics almost identical in simulation. At CI size the TVAE was
  // 0.99-1.18x the physics model's error up to 20 frames ahead and 1.5x at 60 (thesis size,
  // README: 1.02-1.08x and 1.19x on the flights clear of the net); 1.5x and 2.5x leave room for
  // the training draw.
  for (int h : {1, 5, 10, 20}) {
    EXPECT_LT(error("nospin", "tvae", h), 1.5 * error("nospin", "physics", h)) << h;
  }
  EXPECT_LT(error("nospin", "tvae", 60), 2.5 * error("nospin", "physics", 60));
  // No LSTM-vs-TVAE ratio here: the CI-sized LSTM (16 units, 10 epochs) is barely trained, so a
  // comparison with it would say nothing about the thesis's "LSTM ~3x worse"; README has that
  // ratio at thesis size.
}

TEST_F(Fig43Test, TvaeMedianStaysNearPhysicsAtEveryHorizon) {
  // At this size the TVAE is far from trained at long horizons (README: at thesis size its
  // median is 1.15x physics at 150 frames without spin and below physics with spin); this checks
  // that no horizon breaks down, as the 150-frame one once did on recorded data (90 cm). The
  // median, because a single mispredicted bounce among 30 flights moves the mean by centimetres.
  // Measured here: at most 1.86x without spin and 1.85x with it; 2.5x leaves room for the draw.
  for (int h : {1, 5, 10, 20, 40, 60, 80, 100, 120, 150}) {
    for (const char* d : {"nospin", "spin"}) {
      EXPECT_LT(medianError(d, "tvae", h), 2.5 * medianError(d, "physics", h)) << d << " " << h;
    }
  }
  // The mean over the flights clear of the net is reported.
  for (const char* d : {"nospin", "spin"}) {
    EXPECT_TRUE(std::isfinite(errorNoNet(d, "tvae", 150))) << d;
  }
}

TEST_F(Fig43Test, SpinBreaksTheSpinFreePhysicsModel) {
  // Up to 200 rad/s of unmodelled Magnus lift: the physics model's long-horizon error grows by
  // far more than 5x (the gap the thesis's TVAE closes on real data).
  EXPECT_GT(error("spin", "physics", 150), 5.0 * error("nospin", "physics", 150));
}

TEST_F(Fig43Test, LstmErrorGrowsWithTheHorizon) {
  // Thesis: the recursive LSTM is accurate for the first steps and about 3x worse than the
  // others at long horizons; its own error grows far more than 3x from 5 to 150 frames.
  for (const char* d : {"nospin", "spin"}) {
    EXPECT_GT(error(d, "lstm", 150), 3.0 * error(d, "lstm", 5)) << d;
  }
}

TEST_F(Fig43Test, LogLikelihoodIsReported) {
  for (const char* d : {"nospin", "spin"}) {
    for (const char* m : {"physics", "ekf", "tvae", "lstm"}) {
      EXPECT_TRUE(std::isfinite(loglik(d, m, 20))) << d << " " << m;
    }
  }
  // Without spin the physics model's covariance is calibrated (tests/core), so the truth is
  // more likely under it than under the learned models' wider distributions.
  EXPECT_GT(loglik("nospin", "physics", 60), loglik("nospin", "lstm", 60));
  EXPECT_GT(loglik("nospin", "physics", 60), loglik("nospin", "tvae", 60));
}

TEST(Fig44Test, ErrorFallsWithMoreObservationsAndRunsAreDeterministic) {
  std::vector<std::string> o = kCiOverrides;
  o.push_back("params.models=[physics, ekf]");
  o.push_back("params.observed_steps=[15, 30]");
  testing::TempDir a, b;
  const RunSummary s1 = run("fig_4_4.yaml", o, a.str());
  const RunSummary s2 = run("fig_4_4.yaml", o, b.str());
  ASSERT_EQ(s1.rows.size(), 4u);
  std::map<std::string, double> e;
  for (std::size_t i = 0; i < s1.rows.size(); ++i) {
    EXPECT_EQ(testing::columnNumber(s1.rows[i], "mean_error_cm"), testing::columnNumber(s2.rows[i], "mean_error_cm"));
    e[testing::columnText(s1.rows[i], "model") + std::to_string(std::lround(testing::columnNumber(s1.rows[i], "observed_steps")))] =
        testing::columnNumber(s1.rows[i], "mean_error_cm");
  }
  EXPECT_GT(e["physics15"], e["physics30"]);
  // (The EKF, tuned with 1 m^2/s^3 of process noise for spin, did not improve from 15 to 30
  // observations here: 11.0 vs 12.9 cm; not asserted.)
}

TEST(ForecastAccuracyTest, PairedDifferenceToPhysicsAtEveryHorizon) {
  // The spin set's 30 test flights with the two models that need no training: seconds.
  testing::TempDir dir;
  const RunSummary s = run("fig_4_3.yaml",
                           {"trials=30", "params.test_flights=30", "sweep.dataset=[spin]",
                            "params.models=[physics, ekf]"},
                           dir.str());
  std::map<std::string, const ResultRow*> rows;  // "model/horizon"
  for (const ResultRow& row : s.rows) {
    rows[testing::columnText(row, "model") + "/" +
         std::to_string(std::lround(testing::columnNumber(row, "horizon_steps")))] = &row;
  }
  for (int h : {1, 5, 10, 20, 40, 60, 80, 100, 120, 150}) {
    const ResultRow& physics = *rows.at("physics/" + std::to_string(h));
    const ResultRow& ekf = *rows.at("ekf/" + std::to_string(h));
    auto col = [](const ResultRow& r, const char* c) { return testing::columnNumber(r, c); };
    // Physics minus itself: zero on every flight.
    EXPECT_EQ(col(physics, "minus_physics_no_net_cm"), 0.0) << h;
    EXPECT_EQ(col(physics, "minus_physics_sd_cm"), 0.0) << h;
    const double n = col(ekf, "minus_physics_n"), m = col(ekf, "minus_physics_no_net_cm");
    const double sd = col(ekf, "minus_physics_sd_cm");
    const double lo = col(ekf, "minus_physics_ci95_lo_cm"), hi = col(ekf, "minus_physics_ci95_hi_cm");
    ASSERT_GE(n, 10) << h;  // most of the 30 flights are clear of the net
    // Paired on the same flights: both models forecast every flight clear of the net, so the
    // mean difference is the difference of their means there (to round-off, 1e-9 cm).
    EXPECT_NEAR(m, col(ekf, "mean_error_no_net_cm") - col(physics, "mean_error_no_net_cm"), 1e-9)
        << h;
    // A t interval centred on the mean: half-width t sd / sqrt(n) with t between the normal's
    // 1.96 and t_{9,0.975} = 2.262.
    EXPECT_NEAR(0.5 * (lo + hi), m, 1e-9) << h;
    const double t = 0.5 * (hi - lo) / (sd / std::sqrt(n));
    EXPECT_GT(t, 1.959) << h;
    EXPECT_LT(t, 2.263) << h;
    // The sizing rule ((1.96 + 0.84) sd / mean)^2, rounded up (1 flight: round-off at the ceiling).
    EXPECT_NEAR(col(ekf, "minus_physics_flights_needed"), std::ceil(std::pow(2.801585 * sd / m, 2)),
                1.0) << h;
  }
}

TEST(ForecastAccuracyTest, ThesisIdNamesAreRefusedWithTheDescriptiveNames) {
  for (const auto& [config, old_name, new_name] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"fig_4_3.yaml", "fig_4_3", "forecast_error_vs_horizon"},
           {"fig_4_4.yaml", "fig_4_4", "forecast_error_vs_observations"}}) {
    RunOptions options;
    options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/" + config;
    options.overrides = {"experiment=" + old_name};
    EXPECT_THAT([&] { resolveConfig(options); },
                ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr(
                    "experiment \"" + old_name + "\" was renamed: use experiment: " + new_name)));
  }
}

}  // namespace
}  // namespace ttlab::experiments
