// Tests for core/forecast/nn/lstm_forecaster.h.
#include "core/forecast/nn/lstm_forecaster.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>

#include "core/forecast/nn/tvae.h"
#include "tests/core/forecast/nn/flight_data.h"

namespace ttlab::nn {
namespace {

using ::testing::HasSubstr;

constexpr double kDt = 1.0 / 180.0;

struct Trained {
  testing::FlightData data;
  LstmForecaster model;
  TrainReport report;
};

const Trained& trained() {
  static const Trained* t = [] {
    auto data = testing::makeFlights(140, 80, 0.01, 21);
    std::vector<SampledTrajectory> train(data.noisy.begin(), data.noisy.begin() + 120);
    LstmConfig c;
    c.hidden_units = 32;
    NnTrainOptions o;
    o.max_epochs = 40;
    o.batch_size = 16;
    o.learning_rate = 3e-3;
    o.patience = 40;
    TrainReport report;
    LstmForecaster model = LstmForecaster::train(train, c, o, &report);
    return new Trained{std::move(data), std::move(model), report};
  }();
  return *t;
}

TEST(LstmForecasterTest, TrainingReducesTheValidationLoss) {
  const TrainReport& r = trained().report;
  ASSERT_GE(r.epochs.size(), 2u);
  EXPECT_LT(r.best_validation_loss, r.epochs.front().validation_loss);
}

TEST(LstmForecasterTest, RecursiveErrorGrowsWithTheHorizon) {
  // Fed its own predictions, the LSTM's error 40 steps ahead is larger than 2 steps ahead;
  // one step ahead it must already be better than 5 cm (the data's noise is 1 cm).
  const Trained& t = trained();
  auto rng = makeRng(2, {});
  double e2 = 0, e40 = 0;
  for (int i = 120; i < 140; ++i) {
    const auto obs = t.data.noisy[i].observations(30);
    const BallForecast f = t.model.forecast(obs, {t.data.noisy[i].time(30), kDt, 41}, 30, rng);
    e2 += (f.mean_WBall_m[1] - t.data.truth[i].p_WBall_m[31]).norm() / 20;
    e40 += (f.mean_WBall_m[40] - t.data.truth[i].p_WBall_m[70]).norm() / 20;
  }
  EXPECT_LT(e2, 0.05);
  EXPECT_GT(e40, e2);
}

TEST(LstmForecasterTest, SaveLoadRoundTripGivesIdenticalForecasts) {
  const Trained& t = trained();
  const std::string path = ::testing::TempDir() + "/lstm_roundtrip.model";
  testing::saveModel(t.model, path);
  const LstmForecaster loaded = testing::loadModel<LstmForecaster>(path);
  const auto obs = t.data.noisy[125].observations(20);
  const ForecastGrid grid{t.data.noisy[125].time(20), kDt, 30};
  auto rng_a = makeRng(3, {}), rng_b = makeRng(3, {});
  EXPECT_EQ(t.model.forecast(obs, grid, 10, rng_a).mean_WBall_m,
            loaded.forecast(obs, grid, 10, rng_b).mean_WBall_m);
  // An LSTM file is not a TVAE.
  try {
    testing::loadModel<TvaeForecaster>(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("holds a 'lstm' model, expected 'tvae'"));
  }
  std::remove(path.c_str());
}

TEST(LstmForecasterTest, HandlesGapsInTheObservations) {
  const Trained& t = trained();
  auto rng = makeRng(4, {});
  auto obs = t.data.noisy[130].observations(30);
  for (int k = 3; k < 30; k += 4) obs[k].p_WBall_m.setConstant(NAN);
  obs[0].p_WBall_m.setConstant(NAN);  // the first valid observation starts the sequence
  const BallForecast f = t.model.forecast(obs, {t.data.noisy[130].time(30), kDt, 5}, 10, rng);
  EXPECT_LT((f.mean_WBall_m[0] - t.data.truth[130].p_WBall_m[30]).norm(), 0.10);
}

TEST(LstmForecasterTest, TrainingIsDeterministicUnderASeed) {
  auto data = testing::makeFlights(20, 30, 0.01, 22);
  LstmConfig c;
  c.hidden_units = 16;
  NnTrainOptions o;
  o.max_epochs = 2;
  o.batch_size = 8;
  TrainReport r1, r2;
  LstmForecaster::train(data.noisy, c, o, &r1);
  LstmForecaster::train(data.noisy, c, o, &r2);
  ASSERT_EQ(r1.epochs.size(), 2u);
  EXPECT_EQ(r1.epochs[1].train_loss, r2.epochs[1].train_loss);
  EXPECT_EQ(r1.epochs[1].validation_loss, r2.epochs[1].validation_loss);
}

}  // namespace
}  // namespace ttlab::nn
