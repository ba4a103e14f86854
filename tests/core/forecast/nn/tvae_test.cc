// Tests for core/forecast/nn/tvae.h.
#include "core/forecast/nn/tvae.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "tests/core/forecast/nn/flight_data.h"

namespace ttlab::nn {
namespace {

using ::testing::HasSubstr;

constexpr int kSteps = 90;
constexpr double kDt = 1.0 / 180.0;

TvaeConfig smallConfig() {
  TvaeConfig c;
  c.horizon_steps = kSteps;
  c.hidden_units = 64;
  c.latent_dim = 8;
  return c;
}

NnTrainOptions quickOptions(std::uint64_t seed = 1) {
  NnTrainOptions o;
  o.max_epochs = 400;
  o.batch_size = 32;
  o.learning_rate = 1e-3;
  o.patience = 40;
  o.seed = seed;
  return o;
}

struct Trained {
  testing::FlightData data;
  TvaeForecaster model;
  TrainReport report;
};

// One model shared by the tests (training is the slow part).
const Trained& trained() {
  static const Trained* t = [] {
    auto data = testing::makeFlights(260, kSteps, 0.01, 5);
    std::vector<SampledTrajectory> train(data.noisy.begin(), data.noisy.begin() + 220);
    TrainReport report;
    TvaeForecaster model = TvaeForecaster::train(train, smallConfig(), quickOptions(), &report);
    return new Trained{std::move(data), std::move(model), report};
  }();
  return *t;
}

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "/" + name;
}

// Mean distance (m) of the forecast mean to the true positions after `observed` frames.
double holdError(const testing::FlightData& d, int first, int last, int observed) {
  double sum = 0;
  int n = 0;
  for (int i = first; i < last; ++i) {
    for (int k = observed; k < kSteps; ++k) {
      sum += (d.noisy[i].p_WBall_m[observed - 1] - d.truth[i].p_WBall_m[k]).norm();
      ++n;
    }
  }
  return sum / n;
}

double meanError(const BallForecaster& f, const testing::FlightData& d, int first, int last,
                 int observed) {
  auto rng = makeRng(9, {});
  double sum = 0;
  int n = 0;
  for (int i = first; i < last; ++i) {
    const auto obs = d.noisy[i].observations(observed);
    const ForecastGrid grid{d.noisy[i].time(observed), kDt, kSteps - observed};
    const BallForecast fc = f.forecast(obs, grid, 30, rng);
    for (int k = 0; k < grid.num_steps; ++k) {
      sum += (fc.mean_WBall_m[k] - d.truth[i].p_WBall_m[observed + k]).norm();
      ++n;
    }
  }
  return sum / n;
}

TEST(TvaeTest, TrainingReducesTheValidationLoss) {
  const TrainReport& r = trained().report;
  ASSERT_GE(r.epochs.size(), 2u);
  // The negative ELBO starts at hundreds of nats per trajectory (random weights); a model that
  // has learned anything is far below: half the first epoch's value is a loose bar.
  EXPECT_LT(r.best_validation_loss, r.epochs.front().validation_loss - 0.5 * std::abs(r.epochs.front().validation_loss));
  EXPECT_EQ(r.epochs[r.best_epoch - 1].validation_loss, r.best_validation_loss);
}

TEST(TvaeTest, BeatsHoldingTheLastObservation) {
  // Trivial baseline: the ball stays where it was last seen. The trained TVAE must be at least
  // 3x better on held-out flights (measured: 0.10 m vs 0.59 m).
  const Trained& t = trained();
  const double tvae = meanError(t.model, t.data, 220, 260, 30);
  const double hold = holdError(t.data, 220, 260, 30);
  EXPECT_LT(tvae, hold / 3) << "tvae " << tvae << " m, hold " << hold << " m";
  RecordProperty("tvae_error_m", std::to_string(tvae));
}

TEST(TvaeTest, ForecastShapesAndCovariances) {
  const Trained& t = trained();
  auto rng = makeRng(3, {});
  const auto obs = t.data.noisy[230].observations(30);
  const BallForecast fc = t.model.forecast(obs, {obs.back().t_s + kDt, kDt, 20}, 30, rng);
  ASSERT_EQ(fc.numSteps(), 20);
  ASSERT_EQ(fc.samples_WBall_m.size(), 30u);
  const Eigen::Vector3d sigma_y = t.model.observationStd_m();
  for (int k = 0; k < 20; ++k) {
    // Covariance = sample covariance + Sigma_y: its eigenvalues are at least Sigma_y's.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(fc.cov_WBall_m2[k]);
    EXPECT_GE(eig.eigenvalues().minCoeff(), 0.999 * sigma_y.cwiseAbs2().minCoeff());
  }
  // The learned observation noise is of the order of the data's 1 cm (0.2 to 5 cm).
  EXPECT_GT(sigma_y.minCoeff(), 0.002);
  EXPECT_LT(sigma_y.maxCoeff(), 0.05);
}

TEST(TvaeTest, HandlesMissingObservations) {
  // Masked inputs: dropping a third of the observed frames must not break the forecast (error
  // within 1.5x of the complete input).
  const Trained& t = trained();
  auto rng = makeRng(4, {});
  double full = 0, gappy = 0;
  for (int i = 220; i < 260; ++i) {
    auto obs = t.data.noisy[i].observations(30);
    const ForecastGrid grid{t.data.noisy[i].time(30), kDt, kSteps - 30};
    const BallForecast a = t.model.forecast(obs, grid, 30, rng);
    for (int k = 1; k < 30; k += 3) obs[k].p_WBall_m.setConstant(NAN);
    const BallForecast b = t.model.forecast(obs, grid, 30, rng);
    for (int k = 0; k < grid.num_steps; ++k) {
      full += (a.mean_WBall_m[k] - t.data.truth[i].p_WBall_m[30 + k]).norm();
      gappy += (b.mean_WBall_m[k] - t.data.truth[i].p_WBall_m[30 + k]).norm();
    }
  }
  EXPECT_LT(gappy, 1.5 * full);
}

TEST(TvaeTest, SaveLoadRoundTripGivesIdenticalForecasts) {
  const Trained& t = trained();
  const std::string path = tempPath("tvae_roundtrip.model");
  testing::saveModel(t.model, path);
  const TvaeForecaster loaded = testing::loadModel<TvaeForecaster>(path);
  const auto obs = t.data.noisy[240].observations(30);
  const ForecastGrid grid{obs.back().t_s + kDt, kDt, 40};
  auto rng_a = makeRng(5, {});
  auto rng_b = makeRng(5, {});
  const BallForecast a = t.model.forecast(obs, grid, 30, rng_a);
  const BallForecast b = loaded.forecast(obs, grid, 30, rng_b);
  for (int k = 0; k < 40; ++k) {
    EXPECT_EQ(a.mean_WBall_m[k], b.mean_WBall_m[k]);  // same float weights, same noise: bitwise
    EXPECT_EQ(a.cov_WBall_m2[k], b.cov_WBall_m2[k]);
  }
  EXPECT_EQ(loaded.config().latent_dim, 8);
  std::remove(path.c_str());
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
void writeAll(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

TEST(TvaeTest, CorruptOrMismatchedFilesAreClearErrors) {
  const Trained& t = trained();
  const std::string path = tempPath("tvae_corrupt.model");
  testing::saveModel(t.model, path);
  const std::string good = readAll(path);
  auto expectLoadError = [&](const std::string& bytes, const std::string& message) {
    writeAll(path, bytes);
    try {
      testing::loadModel<TvaeForecaster>(path);
      ADD_FAILURE() << "expected a throw for " << message;
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr("model file " + path + ": "));
      EXPECT_THAT(e.what(), HasSubstr(message));
    }
  };
  std::string flipped = good;
  flipped[flipped.size() - 100] ^= 0x5a;
  expectLoadError(flipped, "payload checksum mismatch (corrupt file)");
  expectLoadError(good.substr(0, good.size() - 10), "truncated or corrupt");
  expectLoadError("hello\n", "not a ttlab model file");
  std::string lstm = good;
  lstm.replace(lstm.find("kind tvae"), 9, "kind lstm");
  expectLoadError(lstm, "holds a 'lstm' model, expected 'tvae'");
  // A header whose config does not match the stored parameters.
  std::string wrong = good;
  wrong.replace(wrong.find("latent_dim 8"), 12, "latent_dim 9");
  expectLoadError(wrong, "parameter 'enc_out.weight' has shape [16, 64], the header's config needs [18, 64]");
  expectLoadError("", "not a ttlab model file");
  std::string huge = good;
  huge.replace(huge.find("hidden_units 64"), 15, "hidden_units 1e9");
  expectLoadError(huge, "header field 'hidden_units' is 1000000000, expected an integer in [1, 4096]");
  std::remove(path.c_str());
}

TEST(TvaeTest, TrainingIsDeterministicUnderASeed) {
  auto data = testing::makeFlights(40, 40, 0.01, 6);
  TvaeConfig c = smallConfig();
  c.horizon_steps = 40;
  NnTrainOptions o = quickOptions(11);
  o.max_epochs = 3;
  TrainReport r1, r2, r3;
  const TvaeForecaster a = TvaeForecaster::train(data.noisy, c, o, &r1);
  const TvaeForecaster b = TvaeForecaster::train(data.noisy, c, o, &r2);
  o.seed = 12;
  TvaeForecaster::train(data.noisy, c, o, &r3);
  ASSERT_EQ(r1.epochs.size(), r2.epochs.size());
  for (std::size_t e = 0; e < r1.epochs.size(); ++e) {
    EXPECT_EQ(r1.epochs[e].train_loss, r2.epochs[e].train_loss);
    EXPECT_EQ(r1.epochs[e].validation_loss, r2.epochs[e].validation_loss);
  }
  EXPECT_NE(r1.epochs.back().train_loss, r3.epochs.back().train_loss);
  auto rng_a = makeRng(1, {}), rng_b = makeRng(1, {});
  const auto obs = data.noisy[0].observations(10);
  const ForecastGrid grid{data.noisy[0].time(10), kDt, 30};
  EXPECT_EQ(a.forecast(obs, grid, 30, rng_a).mean_WBall_m,
            b.forecast(obs, grid, 30, rng_b).mean_WBall_m);
}

TEST(TvaeTest, ZOnlyDecoderVariantTrainsAndPredicts) {
  auto data = testing::makeFlights(120, kSteps, 0.01, 7);
  std::vector<SampledTrajectory> train(data.noisy.begin(), data.noisy.begin() + 100);
  TvaeConfig c = smallConfig();
  c.decoder_uses_observations = false;
  NnTrainOptions o = quickOptions();
  o.max_epochs = 40;
  TrainReport r;
  const TvaeForecaster m = TvaeForecaster::train(train, c, o, &r);
  EXPECT_LT(r.best_validation_loss, r.epochs.front().validation_loss);
  // Everything about the flight has to pass through z, which is harder to learn from 100
  // flights in 40 epochs: half the hold-the-last-observation error is the bar (measured ~0.35x).
  EXPECT_LT(meanError(m, data, 100, 120, 30), 0.5 * holdError(data, 100, 120, 30));
}

TEST(TvaeTest, PriorPathWeightTrainsOnPredictionTimeLatents) {
  auto data = testing::makeFlights(120, kSteps, 0.01, 9);
  std::vector<SampledTrajectory> train(data.noisy.begin(), data.noisy.begin() + 100);
  TvaeConfig c = smallConfig();
  NnTrainOptions o = quickOptions();
  o.max_epochs = 30;
  c.prior_path_weight = 1.5;
  EXPECT_THROW(TvaeForecaster::train(train, c, o), std::invalid_argument);
  c.prior_path_weight = 1.0;
  TrainReport r;
  const TvaeForecaster m = TvaeForecaster::train(train, c, o, &r);
  // The objective is then the decoder's likelihood under z ~ q(z | observed part) only: it must
  // still train, and its forecasts must beat holding the last observation (as the ELBO's do).
  EXPECT_LT(r.best_validation_loss, r.epochs.front().validation_loss);
  EXPECT_LT(meanError(m, data, 100, 120, 30), holdError(data, 100, 120, 30));
}

// A residual model whose weights have (practically) not moved from their initialisation, where
// the correction layer is zero: its forecasts are the baseline itself.
TvaeForecaster untrainedResidualModel() {
  auto data = testing::makeFlights(40, 40, 0.01, 13);
  TvaeConfig c = smallConfig();
  c.horizon_steps = 40;
  c.output = TvaeOutput::kResidual;
  c.baseline_fit_steps = 30;
  NnTrainOptions o = quickOptions(3);
  o.max_epochs = 1;
  o.learning_rate = 1e-12;
  return TvaeForecaster::train(data.noisy, c, o);
}

TEST(TvaeTest, ResidualOutputStartsAtItsBaseline) {
  const TvaeForecaster m = untrainedResidualModel();
  // The training flights' median acceleration: gravity plus the drag of a 4-5.5 m/s ball
  // (~0.1 g here); 1.5 m/s^2 of margin on z for drag and the fits' noise.
  const Eigen::Vector3d a = m.baselineAcceleration_mps2();
  EXPECT_NEAR(a.z(), -9.81, 1.5);
  // 20 frames of an exact constant-acceleration flight with that acceleration, one frame missing
  // and one a gross outlier 1 m off.
  const Eigen::Vector3d p0(0.1, 1.2, 1.0), v_mps(0.3, -4.5, 0.8);
  auto at = [&](double t) -> Eigen::Vector3d { return p0 + v_mps * t + 0.5 * a * t * t; };
  std::vector<BallObservation> obs;
  for (int k = 0; k < 20; ++k) obs.push_back({k * kDt, at(k * kDt)});
  obs[7].p_WBall_m.setConstant(NAN);
  obs[12].p_WBall_m.z() += 1.0;
  auto rng = makeRng(2, {});
  const BallForecast fc = m.forecast(obs, {20 * kDt, kDt, 15}, 30, rng);
  for (int k = 0; k < 15; ++k) {
    // The fit is exact once the outlier is rejected (kept, it would move the line by ~5 cm);
    // 0.1 mm allows for float32 network units and the 1e-12 learning-rate step.
    EXPECT_LT((fc.mean_WBall_m[k] - at((20 + k) * kDt)).norm(), 1e-4) << "step " << k;
  }
  // Fewer than 5 observations: no velocity, p_0 = the mean of p_i - a/2 (t_i - t_n)^2.
  const std::vector<BallObservation> few(obs.begin(), obs.begin() + 3);
  Eigen::Vector3d p_0 = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) p_0 += (at(k * kDt) - 0.5 * a * std::pow((k - 2) * kDt, 2)) / 3;
  const BallForecast fc3 = m.forecast(few, {3 * kDt, kDt, 2}, 30, rng);
  EXPECT_LT((fc3.mean_WBall_m[0] - p_0 - 0.5 * a * (kDt * kDt)).norm(), 1e-4);
}

// 60 spin-free gun launches over the net onto the far half of the table (a bounce at frame ~80),
// 150 frames with 1 cm noise. (testing::makeFlights' launches bounce near the net.)
testing::FlightData tableBounces() {
  auto rng = makeRng(21, {});
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  testing::FlightData d;
  for (int i = 0; i < 60; ++i) {
    BallState s;
    s.p_W = {0.3 * u(rng), 1.6, 1.0 + 0.05 * u(rng)};
    s.v_W = {0.3 * u(rng), -5.0 + 0.3 * u(rng), 1.8 + 0.2 * u(rng)};
    testing::appendFlight(s, 150, noise, rng, &d);
  }
  return d;
}

// An untrained residual model with the baseline bounce estimated from `data`.
TvaeForecaster untrainedBounceModel(const testing::FlightData& data) {
  TvaeConfig c = smallConfig();
  c.horizon_steps = 150;
  c.output = TvaeOutput::kResidual;
  c.baseline_bounce = true;
  NnTrainOptions o = quickOptions(3);
  o.max_epochs = 1;
  o.learning_rate = 1e-12;
  return TvaeForecaster::train(data.noisy, c, o);
}

TEST(TvaeTest, BaselineBounceIsEstimatedFromTheTrainingFlights) {
  const testing::FlightData data = tableBounces();
  const TvaeForecaster m = untrainedBounceModel(data);
  // The simulator's contact plane is the table top plus the ball radius, 0.78 m; 1 cm allows for
  // the 1 cm noise on the parabolas fitted either side.
  EXPECT_NEAR(m.baselineBouncePlane_m(), 0.76 + BallParams{}.radius_m, 0.01);
  // The simulator's normal restitution is 0.876 (tableSurface), but the estimate is the ratio
  // under the baseline's constant acceleration, which misses the drag's change of sign at the
  // contact (~2 m/s^2 on z): 0.81 measured without noise, so [0.7, 0.9]. Friction slows the
  // ball along the flight (y).
  const Eigen::Vector3d e = m.baselineBounceRestitution();
  EXPECT_GT(-e.z(), 0.7);
  EXPECT_LT(-e.z(), 0.9);
  EXPECT_GT(e.y(), 0.5);
  EXPECT_LT(e.y(), 1.0);
  // Forecast from 30 frames (before the bounce): the untrained model's forecast is its baseline,
  // which must come back up from the plane instead of falling through it.
  const auto obs = data.noisy[5].observations(30);
  auto rng = makeRng(4, {});
  const BallForecast fc = m.forecast(obs, {30 * kDt, kDt, 120}, 30, rng);
  double min_z = 1e9;
  for (const auto& p : fc.mean_WBall_m) min_z = std::min(min_z, p.z());
  EXPECT_GT(min_z, m.baselineBouncePlane_m() - 0.02);
  EXPECT_GT(fc.mean_WBall_m.back().z(), min_z + 0.05);
  // ... and ends near the true flight: 13 cm measured 120 frames ahead (a constant-acceleration
  // extrapolation of a dragged ball, with the data's median e), so 20 cm; without the bounce
  // the parabola ends ~1 m below the ball.
  EXPECT_LT((fc.mean_WBall_m.back() - data.truth[5].p_WBall_m[149]).norm(), 0.20);
  // The estimate and the option survive a save and load.
  const std::string path = tempPath("tvae_bounce.model");
  testing::saveModel(m, path);
  const TvaeForecaster loaded = testing::loadModel<TvaeForecaster>(path);
  EXPECT_TRUE(loaded.config().baseline_bounce);
  EXPECT_EQ(loaded.baselineBouncePlane_m(), m.baselineBouncePlane_m());
  EXPECT_EQ(loaded.baselineBounceRestitution(), m.baselineBounceRestitution());
  std::remove(path.c_str());
}

TEST(TvaeTest, BaselineDragIsFittedFromTheTrainingFlights) {
  const testing::FlightData data = tableBounces();
  const TvaeForecaster parabola = untrainedBounceModel(data);
  TvaeConfig c = parabola.config();
  c.baseline_drag = true;
  NnTrainOptions o = quickOptions(3);
  o.max_epochs = 1;
  o.learning_rate = 1e-12;
  const TvaeForecaster m = TvaeForecaster::train(data.noisy, c, o);
  // The simulator's g and k = rho C_d A / (2 m) (0.132 / m). The fit sees 1 cm noise and, after
  // the bounce, the Magnus lift of the spin the contact gives the ball, which it does not model:
  // measured 1.1% off on g and 2.4% on k, so 3% and 5%.
  const BallParams ball;
  const double k = ball.air_density_kg_m3 * ball.drag_coefficient * ball.areaM2() /
                   (2 * ball.mass_kg);
  EXPECT_NEAR(m.baselineGravity_mps2(), ball.gravity_W.z(), 0.03 * 9.81);
  EXPECT_NEAR(m.baselineDrag_per_m(), k, 0.05 * k);
  // From 30 noise-free frames the untrained models forecast their baselines. Before the bounce
  // (frame ~80) the drag flight follows the true one (5 mm measured 40 frames ahead, from the
  // fit's g and k; so 1 cm), and the parabola under the median acceleration does not (2.9 cm).
  auto rng = makeRng(4, {});
  double drag_m = 0, parabola_m = 0;
  for (int i = 0; i < 10; ++i) {
    const auto obs = data.truth[i].observations(30);
    const ForecastGrid grid{30 * kDt, kDt, 40};
    const Eigen::Vector3d truth = data.truth[i].p_WBall_m[69];
    drag_m += (m.forecast(obs, grid, 30, rng).mean_WBall_m.back() - truth).norm() / 10;
    parabola_m += (parabola.forecast(obs, grid, 30, rng).mean_WBall_m.back() - truth).norm() / 10;
  }
  EXPECT_LT(drag_m, 0.01);
  EXPECT_LT(3 * drag_m, parabola_m);
  // The fit and the option survive a save and load.
  const std::string path = tempPath("tvae_drag.model");
  testing::saveModel(m, path);
  const TvaeForecaster loaded = testing::loadModel<TvaeForecaster>(path);
  EXPECT_TRUE(loaded.config().baseline_drag);
  EXPECT_EQ(loaded.baselineGravity_mps2(), m.baselineGravity_mps2());
  EXPECT_EQ(loaded.baselineDrag_per_m(), m.baselineDrag_per_m());
  std::remove(path.c_str());
  // Without the option there is no flight model.
  EXPECT_TRUE(std::isnan(parabola.baselineDrag_per_m()));
}

TEST(TvaeTest, BaselineDragNeedsTheResidualOutput) {
  TvaeConfig c = smallConfig();
  c.baseline_drag = true;
  const auto data = testing::makeFlights(10, 40, 0.01, 22);
  try {
    TvaeForecaster::train(data.noisy, c, quickOptions());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("baseline_drag needs output residual, got output absolute"));
  }
}

TEST(TvaeTest, BaselineBounceNeedsTheResidualOutputAndABounce) {
  TvaeConfig c = smallConfig();
  c.baseline_bounce = true;
  const auto data = testing::makeFlights(10, 40, 0.01, 22);  // 40 frames: no bounce yet
  try {
    TvaeForecaster::train(data.noisy, c, quickOptions());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("baseline_bounce needs output residual, got output absolute"));
  }
  c.horizon_steps = 40;
  c.output = TvaeOutput::kResidual;
  try {
    TvaeForecaster::train(data.noisy, c, quickOptions());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("no bounce found in the training flights"));
  }
}

TEST(TvaeTest, ModelFilesRecordTheOutputParameterisation) {
  const TvaeForecaster residual = untrainedResidualModel();
  const std::string path = tempPath("tvae_residual.model");
  testing::saveModel(residual, path);
  const std::string text = readAll(path);
  EXPECT_THAT(text, HasSubstr("\noutput residual\n"));
  EXPECT_THAT(text, HasSubstr("\nbaseline_fit_steps 30\n"));
  EXPECT_THAT(text, HasSubstr("\nbaseline_accel_mps2 "));
  const TvaeForecaster loaded = testing::loadModel<TvaeForecaster>(path);
  EXPECT_EQ(loaded.config().output, TvaeOutput::kResidual);
  EXPECT_EQ(loaded.config().baseline_fit_steps, 30);
  EXPECT_EQ(loaded.baselineAcceleration_mps2(), residual.baselineAcceleration_mps2());
  std::string bogus = text;
  bogus.replace(bogus.find("output residual"), 15, "output resid");
  writeAll(path, bogus);
  try {
    testing::loadModel<TvaeForecaster>(path);
    ADD_FAILURE() << "expected a throw for an unknown output";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("TVAE output \"resid\", expected absolute or residual"));
  }
  // A file from before the option (no output fields) is an absolute-output model.
  testing::saveModel(trained().model, path);
  std::string old = readAll(path);
  for (const char* key : {"output ", "baseline_fit_steps "}) {
    const std::size_t at = old.find(std::string("\n") + key);
    ASSERT_NE(at, std::string::npos) << key;
    old.erase(at + 1, old.find('\n', at + 1) - at);
  }
  writeAll(path, old);
  const TvaeForecaster old_model = testing::loadModel<TvaeForecaster>(path);
  EXPECT_EQ(old_model.config().output, TvaeOutput::kAbsolute);
  const auto obs = trained().data.noisy[240].observations(30);
  auto rng_a = makeRng(5, {}), rng_b = makeRng(5, {});
  EXPECT_EQ(trained().model.forecast(obs, {obs.back().t_s + kDt, kDt, 10}, 30, rng_a).mean_WBall_m,
            old_model.forecast(obs, {obs.back().t_s + kDt, kDt, 10}, 30, rng_b).mean_WBall_m);
  std::remove(path.c_str());
}

TEST(TvaeTest, RejectsGridsItCannotRepresent) {
  const Trained& t = trained();
  auto rng = makeRng(8, {});
  const auto obs = t.data.noisy[230].observations(30);
  try {
    t.model.forecast(obs, {obs.back().t_s, kDt, kSteps}, 30, rng);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("outside the model's horizon [0, 90)"));
  }
  try {
    t.model.forecast(obs, {obs.back().t_s, 0.01, 3}, 30, rng);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("TvaeForecaster::forecast: grid dt 0.01 s"));
  }
  EXPECT_THROW(t.model.forecast(obs, {obs.back().t_s, kDt, 3}, 1, rng), std::invalid_argument);
}

}  // namespace
}  // namespace ttlab::nn
