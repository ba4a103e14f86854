// Tests for experiments/cli/forecast_cli.cc and experiments/lab/forecast_data.h: the flight CSV round
// trip, `ttlab forecast simulate`, `ttlab train forecaster` and loading the model it saves.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/random.h"
#include "experiments/lab/forecast_data.h"
#include "experiments/lab/forecast_vision.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

using ::testing::HasSubstr;

TEST(ForecastDataTest, CsvRoundTripKeepsGapsAndTruth) {
  FlightDataConfig c;
  c.count = 3;
  c.max_steps = 20;
  c.missing_prob = 0.2;
  c.outlier_prob = 0.1;
  c.spin_max_rad_s = 100;
  const FlightDataSet d = simulateFlights(c, 5);
  testing::TempDir dir;
  writeFlightCsv(dir / "f.csv", d);
  const FlightDataSet back = readFlightCsv(dir / "f.csv");
  ASSERT_EQ(back.observed.size(), 3u);
  int missing = 0;
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(back.observed[i].size(), d.observed[i].size());
    for (int k = 0; k < d.observed[i].size(); ++k) {
      const Eigen::Vector3d& a = d.observed[i].p_WBall_m[k];
      const Eigen::Vector3d& b = back.observed[i].p_WBall_m[k];
      if (!a.allFinite()) {
        EXPECT_FALSE(b.allFinite());
        ++missing;
      } else {
        EXPECT_EQ(a, b);  // %.17g round-trips doubles exactly
      }
      EXPECT_EQ(d.truth[i].p_WBall_m[k], back.truth[i].p_WBall_m[k]);
    }
  }
  EXPECT_GT(missing, 0);
  // Same seed, same flights.
  EXPECT_EQ(simulateFlights(c, 5).observed[2].p_WBall_m[10].x(), d.observed[2].p_WBall_m[10].x());
}

TEST(ForecastDataTest, DataSetsSayWhichFlightsHitTheNet) {
  // Flat launches (vz 0.5-1.5 m/s, the data sets' ranges before the fix) mostly bounce on the
  // gun's half and hit the net; the others cross it and reach the robot's half (y < -0.5 m).
  FlightDataConfig c;
  c.count = 40;
  c.vz_range_mps[0] = 0.5;
  c.vz_range_mps[1] = 1.5;
  const FlightDataSet d = simulateFlights(c, 6);
  ASSERT_EQ(d.hit_net.size(), 40u);
  int hits = 0;
  for (int i = 0; i < 40; ++i) {
    double min_y = 1e9;
    for (const auto& p : d.truth[i].p_WBall_m) min_y = std::min(min_y, p.y());
    hits += d.hit_net[i];
    if (d.hit_net[i]) {
      EXPECT_GT(min_y, -0.3) << i;  // stopped by the net
    } else {
      EXPECT_LT(min_y, -0.5) << i;
    }
  }
  EXPECT_GT(hits, 10);
  EXPECT_LT(hits, 40);
  // Recorded data: the net_hit column of `ttlab record`, over the frames kept above the floor.
  testing::TempDir dir;
  std::filesystem::create_directories(dir / "rec");
  {
    std::ofstream f(dir / "rec/trajectories.csv");
    f << "trajectory,frame,x_m,y_m,z_m,net_hit\n"
      << "0,0,0,0.1,1.0,0\n0,1,0,0.05,0.9,1\n"
      << "1,0,0,-1,1.0,0\n1,1,0,-1.1,0.05,0\n1,2,0,-1.2,0.0,1\n";
  }
  std::vector<char> net_hit;
  const auto flights = readRecordedFlights(dir / "rec", 0.1, &net_hit);
  ASSERT_EQ(flights.size(), 2u);
  EXPECT_EQ(net_hit, (std::vector<char>{1, 0}));  // flight 1's contact is after the floor cut
  EXPECT_EQ(flights[1].size(), 1u);
}

TEST(ForecastCliTest, SimulateTrainAndLoad) {
  testing::TempDir dir;
  testing::writeText(dir / "data.yaml", "seed: 3\nflights: {count: 30, max_steps: 60}\n");
  const testing::CommandResult sim =
      testing::runTtlab("forecast simulate " + dir / "data.yaml" + " --out " + dir / "d.csv");
  ASSERT_EQ(sim.code, 0) << sim.output;
  testing::writeText(dir / "train.yaml",
                     "model: tvae\nseed: 2\ntvae: {horizon_steps: 60, hidden_units: 32, "
                     "latent_dim: 4}\ntraining: {max_epochs: 3, batch_size: 8}\n");
  const testing::CommandResult train =
      testing::runTtlab("train forecaster " + dir / "train.yaml" + " --data " + dir / "d.csv" +
                        " --out " + dir / "m.model");
  ASSERT_EQ(train.code, 0) << train.output;
  EXPECT_THAT(train.output, HasSubstr("epoch    3: train loss"));
  EXPECT_THAT(train.output, HasSubstr("validation loss"));
  EXPECT_THAT(train.output, HasSubstr("openblas"));
  const auto model = loadForecasterModel(dir / "m.model");
  EXPECT_EQ(model->name(), "tvae");
  // Same config and seed: the same model file, byte for byte.
  const testing::CommandResult again =
      testing::runTtlab("train forecaster " + dir / "train.yaml" + " --data " + dir / "d.csv" +
                        " --out " + dir / "m2.model");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(testing::slurp(dir / "m.model"), testing::slurp(dir / "m2.model"));
}

TEST(ForecastCliTest, BadConfigsAndCorruptModelsAreClearErrors) {
  testing::TempDir dir;
  testing::writeText(dir / "train.yaml", "model: tvae\ntvae: {hiden_units: 3}\n");
  testing::writeText(dir / "d.csv", "flight,frame\n");
  const testing::CommandResult bad =
      testing::runTtlab("train forecaster " + dir / "train.yaml" + " --data " + dir / "d.csv" +
                        " --out " + dir / "m.model");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("tvae.hiden_units"));
  testing::writeText(dir / "broken.model", "ttlab-nn-model 1\nkind tvae\npayload 10 abc\nxx");
  try {
    loadForecasterModel(dir / "broken.model");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("payload has 2 bytes, header says 10"));
  }
}

}  // namespace
}  // namespace ttlab::experiments
