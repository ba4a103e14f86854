// Tests for core/forecast/ekf_forecaster.h.
#include "core/forecast/ekf_forecaster.h"

#include <gtest/gtest.h>

#include "core/random.h"

namespace ttlab {
namespace {

constexpr double kDt = 1.0 / 180.0;

BallState launch(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BallState s;
  s.p_W = {0.3 * u(rng), -1.6, 1.0 + 0.1 * u(rng)};
  s.v_W = {0.4 * u(rng), 4.5 + 0.7 * u(rng), 1.0 + 0.5 * u(rng)};
  return s;
}

Flight simulate(const BallState& s) {
  FlightOptions o;
  o.duration_s = 1.0;
  o.stop_at_floor = false;
  return simulateBallFlight(BallParams{}, TableGeometry{}, tableSurface(), s, o);
}

TEST(EkfForecasterTest, ExactOnNoiseFreeDataWithoutProcessNoise) {
  auto rng = makeRng(1, {});
  const Flight f = simulate(launch(rng));
  std::vector<BallObservation> obs;
  for (int k = 0; k < 40; ++k) obs.push_back({f.samples[k].t_s, f.samples[k].state.p_W});
  EkfConfig config;
  config.accel_noise_m2_s3 = 0.0;
  const int n = static_cast<int>(f.samples.size());
  const ForecastGrid grid{f.samples[39].t_s, kDt, n - 39};
  const BallForecast fc = EkfForecaster(config).forecast(obs, grid, 0, rng);
  double worst = 0;
  for (int k = 0; k < grid.num_steps; ++k) {
    worst = std::max(worst, (fc.mean_WBall_m[k] - f.samples[39 + k].state.p_W).norm());
  }
  // Initialised by the exact physics fit and updated with zero innovations: only round-off
  // (and the finite-difference Jacobian, which multiplies zero innovations) remains.
  EXPECT_LT(worst, 1e-6);
}

// Gaps (20% of frames) and gross outliers (5%, 0.2-0.5 m off): every outlier after the
// initialisation is rejected by the gate, and the forecast error stays close to the clean case.
TEST(EkfForecasterTest, HandlesGapsAndRejectsOutliers) {
  auto rng = makeRng(2, {});
  std::normal_distribution<double> noise(0.0, 0.01);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double err_clean = 0, err_dirty = 0;
  int outliers = 0, outliers_accepted = 0, inliers = 0, inliers_rejected = 0;
  const int flights = 40;
  for (int t = 0; t < flights; ++t) {
    const Flight f = simulate(launch(rng));
    // Spin-free data needs little process noise; 0.01 m^2/s^3 keeps the filter from trusting
    // its model blindly.
    EkfConfig config;
    config.accel_noise_m2_s3 = 0.01;
    BallEkf clean(config), dirty(config);
    // 40 frames end before the first bounce (frame >= 44 for these launches).
    for (int k = 0; k < 40; ++k) {
      const Eigen::Vector3d p =
          f.samples[k].state.p_W + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      clean.update({f.samples[k].t_s, p});
      const double r = unit(rng);
      BallObservation o{f.samples[k].t_s, p};
      bool outlier = false;
      if (r < 0.2) {
        o.p_WBall_m.setConstant(std::numeric_limits<double>::quiet_NaN());
      } else if (r < 0.25) {
        const Eigen::Vector3d dir =
            Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5).normalized();
        o.p_WBall_m += (0.2 + 0.3 * unit(rng)) * dir;
        outlier = true;
      }
      const bool was_initialised = dirty.initialised();
      const BallEkf::Update u = dirty.update(o);
      if (was_initialised && outlier) {
        ++outliers;
        outliers_accepted += u == BallEkf::Update::kAccepted;
      } else if (was_initialised && o.valid()) {
        ++inliers;
        inliers_rejected += u == BallEkf::Update::kRejected;
      }
    }
    ASSERT_TRUE(clean.initialised() && dirty.initialised());
    auto at = [&](const BallEkf& ekf, int k) {
      return propagateStateForecast(ekf.config().model, ekf.time_s(), ekf.state(),
                                    ekf.covariance(), {f.samples[k].t_s, kDt, 1}, 0, rng)
          .mean_WBall_m[0];
    };
    err_clean += (at(clean, 140) - f.samples[140].state.p_W).norm() / flights;
    err_dirty += (at(dirty, 140) - f.samples[140].state.p_W).norm() / flights;
  }
  EXPECT_GT(outliers, 25);
  EXPECT_EQ(outliers_accepted, 0);
  // The 99.9% gate drops ~0.1% of inliers; 2% allows for the filter's linearisation.
  EXPECT_LT(inliers_rejected, 0.02 * inliers);
  // Fewer observations (75%) cost accuracy; outliers must not: 1.5x plus 5 mm.
  EXPECT_LT(err_dirty, 1.5 * err_clean + 0.005) << "clean " << err_clean;
  EXPECT_LT(err_clean, 0.03);
}

TEST(EkfForecasterTest, InnovationsAreChiSquare) {
  // Mean squared Mahalanobis distance of the innovations ~ 3 (3 dof) when the filter's noise
  // model is right (noise 1 cm, spin-free), counted before the first bounce (whose uncertain
  // time the linearisation does not capture). Range [2.2, 3.8]: process noise the data lacks
  // lowers it, and ~1000 innovations give a standard error of ~0.08.
  auto rng = makeRng(3, {});
  std::normal_distribution<double> noise(0.0, 0.01);
  double sum = 0;
  int n = 0;
  for (int t = 0; t < 30; ++t) {
    const Flight f = simulate(launch(rng));
    BallEkf ekf;
    for (int k = 0; k < 72; ++k) {
      const Eigen::Vector3d p =
          f.samples[k].state.p_W + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      const bool ready = ekf.initialised();
      ekf.update({f.samples[k].t_s, p});
      if (ready && std::isfinite(ekf.lastMahalanobis2()) &&
          f.samples[k].t_s < f.table_bounce_times_s.front() - 0.02) {
        sum += ekf.lastMahalanobis2();
        ++n;
      }
    }
  }
  ASSERT_GT(n, 600);
  EXPECT_GT(sum / n, 2.2);
  EXPECT_LT(sum / n, 3.8);
}

TEST(EkfForecasterTest, NeedsInitialisationPoints) {
  auto rng = makeRng(4, {});
  std::vector<BallObservation> obs = {{0.0, {0, 0, 1}}, {kDt, {0, 0.02, 1}}};
  try {
    EkfForecaster().forecast(obs, {kDt, kDt, 1}, 0, rng);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "EkfForecaster::forecast: the filter needs 12 valid observations to start");
  }
}

}  // namespace
}  // namespace ttlab
