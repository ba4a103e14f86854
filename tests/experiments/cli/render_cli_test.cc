// Tests for experiments/cli/render_cli.cc (`ttlab render`, `ttlab rig`), through the ttlab binary,
// on the lab of models/scene.xml.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/Core>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sim/camera_rig.h"
#include "tests/experiments/test_util.h"
#include "vision/rig_yaml.h"

namespace ttlab::experiments {
namespace {

using testing::slurp;
using testing::TempDir;
using testing::writeText;

TEST(RenderCliTest, RendersAnEpisodeFromEveryCamera) {
  TempDir dir;
  writeText(dir / "render.yaml", R"(timestep_s: 0.002
seed: 3
cameras: 4
duration_s: 0.05
frame_rate_hz: 180
image: {width_px: 320, height_px: 240}
output: {png_every: 3, video: true, video_fps: 30}
)");
  const testing::CommandResult result =
      testing::runTtlab("render " + (dir / "render.yaml") + " --out " + (dir / "out"));
  ASSERT_EQ(result.code, 0) << result.output;
  EXPECT_THAT(result.output, ::testing::Not(::testing::HasSubstr("warning")));

  // 0.05 s at 180 Hz: frames 0..9 (t = 0 .. 0.05 s), each from 4 cameras; PNGs of frames 0, 3,
  // 6, 9.
  std::istringstream csv(slurp(dir / "out/frames.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "frame,t_s,shown_s,camera,png");
  int rows = 0;
  int pngs = 0;
  double last_time_s = -1.0;
  while (std::getline(csv, line)) {
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
    if (fields.size() == 4) fields.push_back("");
    ASSERT_EQ(fields.size(), 5u) << line;
    const int frame = std::stoi(fields[0]);
    const double t_s = std::stod(fields[1]);
    const double shown_s = std::stod(fields[2]);
    EXPECT_EQ(fields[3], "cam" + std::to_string(rows % 4));
    // Frame k is captured at k / 180 s and shows the state at the end of the 2 ms step covering
    // that instant (sim/camera_clock.h); the renderer stamps the state's own time.
    EXPECT_NEAR(t_s, frame / 180.0, 1e-12) << line;
    EXPECT_GE(shown_s, t_s - 1e-12) << line;
    EXPECT_LT(shown_s, t_s + 0.002 + 1e-12) << line;
    EXPECT_GE(shown_s, last_time_s);
    last_time_s = shown_s;
    if (!fields[4].empty()) {
      ++pngs;
      EXPECT_EQ(frame % 3, 0);
      const cv::Mat image = cv::imread(dir / ("out/" + fields[4]));
      ASSERT_FALSE(image.empty()) << fields[4];
      EXPECT_EQ(image.cols, 320);
      EXPECT_EQ(image.rows, 240);
    }
    ++rows;
  }
  EXPECT_EQ(rows, 40);
  EXPECT_EQ(pngs, 16);

  cv::VideoCapture video(dir / "out/episode.mp4");
  ASSERT_TRUE(video.isOpened());
  int video_frames = 0;
  cv::Mat picture;
  while (video.read(picture)) {
    ++video_frames;
    EXPECT_EQ(picture.cols, 640);  // 2 x 2 tiles of 320 x 240
    EXPECT_EQ(picture.rows, 480);
  }
  EXPECT_EQ(video_frames, 10);
}

// The whole coffee task (the teacher's own plans, so nothing is learned) at 5 frames per second:
// frames 0 .. 60 over its 12 s (3 + 5 + 3 s of primitives and 1 s of settling), one video frame
// each, from the scene's 4 cameras.
TEST(RenderCliTest, RendersTheCoffeeTaskEpisode) {
  TempDir dir;
  writeText(dir / "render.yaml", R"(episode: coffee_task
seed: 2
cameras: 0
frame_rate_hz: 5
image: {width_px: 96, height_px: 64}
output: {png_every: 20, video: true, video_fps: 5}
coffee_task: {policy: teacher}
)");
  const testing::CommandResult result =
      testing::runTtlab("render " + (dir / "render.yaml") + " --out " + (dir / "out"));
  ASSERT_EQ(result.code, 0) << result.output;
  EXPECT_THAT(result.output, ::testing::Not(::testing::HasSubstr("warning")));
  std::istringstream csv(slurp(dir / "out/frames.csv"));
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 61 * 4);
  EXPECT_FALSE(cv::imread(dir / "out/png/cam0_00060.png").empty());
  cv::VideoCapture video(dir / "out/episode.mp4");
  ASSERT_TRUE(video.isOpened());
  int video_frames = 0;
  cv::Mat picture;
  while (video.read(picture)) ++video_frames;
  EXPECT_EQ(video_frames, 61);
}

TEST(RenderCliTest, CoffeeTaskRefusesTableTennisKeys) {
  TempDir dir;
  writeText(dir / "render.yaml", "episode: coffee_task\nduration_s: 2\n");
  testing::CommandResult result =
      testing::runTtlab("render " + (dir / "render.yaml") + " --out " + (dir / "out"));
  EXPECT_EQ(result.code, 2) << result.output;
  EXPECT_THAT(result.output, ::testing::HasSubstr("duration_s"));
  writeText(dir / "render.yaml", "episode: coffee_task\ncoffee_task: {policy: teacher, demo: 3}\n");
  result = testing::runTtlab("render " + (dir / "render.yaml") + " --out " + (dir / "out"));
  EXPECT_EQ(result.code, 2) << result.output;
  EXPECT_THAT(result.output, ::testing::HasSubstr("coffee_task.demo"));
}

TEST(RenderCliTest, RigYamlCarriesTheExactProjectionMatrices) {
  TempDir dir;
  const testing::CommandResult result = testing::runTtlab("rig --cameras 8 --out " + dir.str());
  ASSERT_EQ(result.code, 0) << result.output;
  const vision::CameraRig rig = vision::readRigYaml(dir / "rig.yaml");
  sim::CeilingRigOptions options;
  options.num_cameras = 8;
  const std::vector<sim::CameraModel> cameras = sim::makeCeilingRig(options);
  ASSERT_EQ(rig.cameras.size(), 8u);
  EXPECT_EQ(slurp(dir / "cameras.xml"), sim::rigToMjcf(cameras));
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    EXPECT_EQ(rig.cameras[i].name(), cameras[i].name);
    // Both are K [R | t] of the same camera: equal to rounding of the YAML's printed digits.
    const sim::ProjectionMatrix P = sim::projectionMatrix(cameras[i]);
    EXPECT_LT((rig.cameras[i].P() - P).norm() / P.norm(), 1e-9) << cameras[i].name;
    // A point above the table projects to the same pixel in both libraries.
    const Eigen::Vector3d p_W(0.2, -0.5, 1.1);
    const auto uv = rig.cameras[i].project(p_W);
    ASSERT_TRUE(uv.has_value());
    EXPECT_LT((*uv - sim::projectPoint(cameras[i], p_W)).norm(), 1e-6);
  }
}

TEST(RenderCliTest, RejectsUnknownConfigKeysWithExitCode2) {
  TempDir dir;
  writeText(dir / "render.yaml", "image: {width_px: 320, shadow: true}\n");
  const testing::CommandResult result =
      testing::runTtlab("render " + (dir / "render.yaml") + " --out " + (dir / "out"));
  EXPECT_EQ(result.code, 2) << result.output;
  EXPECT_THAT(result.output, ::testing::HasSubstr("image.shadow"));
}

}  // namespace
}  // namespace ttlab::experiments
