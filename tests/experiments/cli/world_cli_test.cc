// Tests for experiments/cli/world_cli.cc (`ttlab record`), through the ttlab binary: the dataset
// round-trips through a plain CSV/JSON reader and agrees with itself and with the physics.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/harness/csv.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

using testing::slurp;
using testing::TempDir;
using testing::writeText;

TEST(RecordCli, DatasetRoundTripsAndIsConsistent) {
  TempDir dir;
  writeText(dir / "record.yaml",
            "seed: 7\ntrajectories: 4\nduration_s: 1.5\n"
            "gun: {topspin_radps: {mean: 0, uniform: 50}, speed_mps: {mean: 6.0, normal: 0.1}}\n"
            "vision: {enabled: true, detection_outlier_prob: 0.05}\n");
  const testing::CommandResult r =
      testing::runTtlab("record " + (dir / "record.yaml") + " --out " + (dir / "ds"));
  ASSERT_EQ(r.code, 0) << r.output;
  const CsvTable frames = readCsvFile(dir / "ds/trajectories.csv");
  const CsvTable launches = readCsvFile(dir / "ds/launches.csv");
  const nlohmann::json meta = nlohmann::json::parse(slurp(dir / "ds/metadata.json"));
  EXPECT_EQ(meta["format_version"], 1);
  EXPECT_EQ(meta["trajectories"], 4);
  EXPECT_EQ(meta["frames"].get<size_t>(), frames.rows.size());
  EXPECT_DOUBLE_EQ(meta["frame_rate_hz"].get<double>(), 180.0);
  // Every column is documented in the metadata.
  for (const std::string& c : frames.header) EXPECT_TRUE(meta["columns"].contains(c)) << c;
  ASSERT_EQ(launches.rows.size(), 4u);

  const int traj = frames.column("trajectory"), frame = frames.column("frame"),
            t = frames.column("t_s");
  const int x = frames.column("x_m"), vx = frames.column("vx_mps"),
            bounce = frames.column("table_bounce");
  const int found = frames.column("obs_found"), ox = frames.column("obs_x_m");
  ASSERT_GE(found, 0);
  std::map<int, int> rows_per_traj, bounces_per_traj;
  std::vector<double> obs_errors;
  for (size_t i = 0; i < frames.rows.size(); ++i) {
    const int id = static_cast<int>(csvNumber(frames, i, traj));
    const int k = static_cast<int>(csvNumber(frames, i, frame));
    EXPECT_EQ(k, rows_per_traj[id]++);
    EXPECT_NEAR(csvNumber(frames, i, t), k / 180.0, 1e-12);
    bounces_per_traj[id] += static_cast<int>(csvNumber(frames, i, bounce));
    if (k == 0) {
      // The first frame is the launch.
      for (int c = 0; c < 9; ++c) {
        EXPECT_DOUBLE_EQ(csvNumber(frames, i, x + c),
                         csvNumber(launches, id, launches.column("x_m") + c));
      }
    }
    // Velocity is the derivative of position: central differences over frames without a bounce
    // agree to the O(dt^2 |a'|) of the difference (0.02 m/s).
    if (k > 0 && i + 1 < frames.rows.size() && csvNumber(frames, i + 1, traj) == id &&
        csvNumber(frames, i, bounce) == 0 && csvNumber(frames, i + 1, bounce) == 0) {
      for (int c = 0; c < 3; ++c) {
        const double fd =
            (csvNumber(frames, i + 1, x + c) - csvNumber(frames, i - 1, x + c)) * 90.0;
        EXPECT_NEAR(fd, csvNumber(frames, i, vx + c), 0.02) << "row " << i;
      }
    }
    if (frames.rows[i][found] == "1") {
      const double dx = csvNumber(frames, i, ox) - csvNumber(frames, i, x);
      const double dy = csvNumber(frames, i, ox + 1) - csvNumber(frames, i, x + 1);
      const double dz = csvNumber(frames, i, ox + 2) - csvNumber(frames, i, x + 2);
      obs_errors.push_back(std::sqrt(dx * dx + dy * dy + dz * dz));
    } else {
      EXPECT_EQ(frames.rows[i][ox], "");
    }
  }
  for (int id = 0; id < 4; ++id) {
    EXPECT_EQ(rows_per_traj[id],
              static_cast<int>(csvNumber(launches, id, launches.column("frames"))));
    EXPECT_EQ(bounces_per_traj[id],
              static_cast<int>(csvNumber(launches, id, launches.column("table_bounces"))));
    EXPECT_GE(bounces_per_traj[id], 1);  // each launch lands on the table
  }
  // 4 cameras with 1.3 px noise triangulate to about a centimetre (thesis table 3.1: 0.7-0.9 cm).
  ASSERT_GT(obs_errors.size(), frames.rows.size() / 2);
  std::nth_element(obs_errors.begin(), obs_errors.begin() + obs_errors.size() / 2,
                   obs_errors.end());
  EXPECT_LT(obs_errors[obs_errors.size() / 2], 0.02);

  // Same config, same bytes.
  const testing::CommandResult again =
      testing::runTtlab("record " + (dir / "record.yaml") + " --out " + (dir / "ds2"));
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(slurp(dir / "ds/trajectories.csv"), slurp(dir / "ds2/trajectories.csv"));
}

TEST(RecordCli, UnknownKeysAndBadDistributionsAreConfigErrors) {
  TempDir dir;
  writeText(dir / "bad.yaml", "trajectories: 2\ngun: {speed_mps: {mean: 6.0}}\n");
  testing::CommandResult r =
      testing::runTtlab("record " + (dir / "bad.yaml") + " --out " + (dir / "ds"));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, ::testing::HasSubstr("gun.speed_mps"));
  writeText(dir / "bad2.yaml", "trajectories: 2\nwrold: {}\n");
  r = testing::runTtlab("record " + (dir / "bad2.yaml") + " --out " + (dir / "ds"));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, ::testing::HasSubstr("wrold"));
}

}  // namespace
}  // namespace ttlab::experiments
