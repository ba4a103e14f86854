// Tests for experiments/cli/vision_cli.cc: `ttlab vision triangulate` and `ttlab train detector`,
// run as the user runs them (the binary at TTLAB_BIN).
#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "experiments/harness/atomic_file.h"
#include "experiments/harness/csv.h"
#include "tests/experiments/test_util.h"
#include "vision/ball_classifier.h"
#include "vision/camera.h"
#include "vision/rig_yaml.h"

namespace ttlab::experiments {
namespace {

struct CliRun {
  int code;
  std::string output;
};

CliRun ttlab(const std::string& args, const testing::TempDir& dir) {
  const std::string log = dir / "log.txt";
  const int status = std::system((std::string(TTLAB_BIN) + " " + args + " > " + log + " 2>&1").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, testing::slurp(log)};
}

vision::CameraRig rig() {
  return vision::makeCeilingRing(4, Eigen::Vector3d::Zero(), 2.5, 3.0, {0, -1.3, 1.1},
                                 vision::Intrinsics::fromFovy(0.9, 640, 480));
}

class VisionTriangulateCliTest : public ::testing::Test {
 protected:
  void SetUp() override { writeFileAtomically(dir_ / "rig.yaml", vision::rigToYaml(rig())); }
  CliRun triangulate(const std::string& obs, const std::string& extra = "") {
    testing::writeText(dir_ / "obs.csv", obs);
    return ttlab("vision triangulate --rig " + dir_ / "rig.yaml" + " --obs " + dir_ / "obs.csv" +
                     " --out " + dir_ / "out.csv " + extra,
                 dir_);
  }
  testing::TempDir dir_;
};

TEST_F(VisionTriangulateCliTest, TriangulatesFramesAndReportsFailures) {
  const vision::CameraRig r = rig();
  const Eigen::Vector3d p(0.1, -1.2, 1.0);
  std::string obs = "frame,camera,u,v\n";
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d uv = *r.cameras[i].project(p);
    // Frame 7: all four cameras, cam2 an outlier. Frame 3: one camera only.
    const Eigen::Vector2d reported = i == 2 ? Eigen::Vector2d(20, 30) : uv;
    obs += "7,cam" + std::to_string(i) + "," + formatNumber(reported.x()) + "," +
           formatNumber(reported.y()) + "\n";
  }
  obs += "3,cam1,100,200\n";
  const CliRun run = triangulate(obs, "--consensus robust --epsilon 3");
  ASSERT_EQ(run.code, 0) << run.output;
  const CsvTable out = readCsvFile(dir_ / "out.csv");
  EXPECT_EQ(out.header, (std::vector<std::string>{"frame", "x", "y", "z", "support", "reproj_px"}));
  ASSERT_EQ(out.rows.size(), 2u);
  EXPECT_EQ(out.rows[0], (std::vector<std::string>{"3", "", "", "", "0", ""}));
  EXPECT_EQ(out.rows[1][0], "7");
  // Exact pixels from three inliers: rounding only (17 significant digits in the CSV).
  EXPECT_NEAR(csvNumber(out, 1, 1), p.x(), 1e-9);
  EXPECT_NEAR(csvNumber(out, 1, 2), p.y(), 1e-9);
  EXPECT_NEAR(csvNumber(out, 1, 3), p.z(), 1e-9);
  EXPECT_EQ(out.rows[1][4], "3");
}

TEST_F(VisionTriangulateCliTest, TheOldMethodOptionIsRefusedNamingConsensus) {
  const CliRun run = triangulate("frame,camera,u,v\n0,cam0,1,2\n", "--method robust");
  EXPECT_EQ(run.code, 2);  // a usage error, like every ConfigError
  EXPECT_THAT(run.output, ::testing::HasSubstr("--method was renamed: use --consensus"));
}

TEST_F(VisionTriangulateCliTest, BadRowsAreErrorsWithLineNumbers) {
  CliRun run = triangulate("frame,camera,u,v\n0,cam0,1,2\n0,cam9,1,2\n");
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.output, ::testing::HasSubstr(
                              "obs.csv:3: column 'camera': unknown camera \"cam9\" (the rig has "
                              "cam0, cam1, cam2, cam3)"));
  run = triangulate("frame,camera,u,v\n0,cam0,1,2\n1,cam1,nan,2\n");
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.output, ::testing::HasSubstr("obs.csv:3:3: column 'u': expected a number, got \"nan\""));
  run = triangulate("frame,camera,u,v\n-1,cam0,1,2\n");
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.output, ::testing::HasSubstr("obs.csv:2: column 'frame': expected an integer >= 0, got \"-1\""));
  run = triangulate("frame,camera,u,v\n0,cam0,1,2\n0,cam0,3,4\n");
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.output, ::testing::HasSubstr("obs.csv:3: camera \"cam0\" appears twice in frame 0"));
  run = triangulate("frame,cam,u,v\n0,cam0,1,2\n");
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.output, ::testing::HasSubstr("missing column 'camera'"));
}

TEST(VisionTrainCliTest, TrainsAndSavesALoadableClassifier) {
  testing::TempDir dir;
  const CliRun run = ttlab("train detector --train 8 --test 4 --seed 3 --out " + dir / "c.txt", dir);
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_THAT(run.output, ::testing::HasSubstr("iteration 0: cross-entropy"));
  EXPECT_THAT(run.output, ::testing::HasSubstr("pixel precision"));
  const vision::BallClassifier c = vision::BallClassifier::loadText(dir / "c.txt");
  EXPECT_NE(c.bias(), 0.0);
}

}  // namespace
}  // namespace ttlab::experiments
