// A `ttlab render` config (configs/render_demo.yaml, configs/render_coffee.yaml) read and checked:
// the episode to render (a gun ball served to the table tennis scene, or one episode of the whole
// coffee task), the scene's timestep and cameras, the frame clock, image options and the files to
// write. Keys: models_dir, timestep_s, seed, cameras, duration_s, frame_rate_hz, image{width_px,
// height_px, shadows, reflections, msaa_samples}, ball{position_m, velocity_mps, spin_radps},
// output{png_every, video, video_fps}; episode: coffee_task adds a `coffee_task` section (the
// params of configs/coffee_task.yaml) and refuses `ball` and `duration_s` and cameras != 0.
// Units: SI (s, m, m/s, rad/s, Hz); positions in the world frame W of models/README.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/ball/ball_physics.h"
#include "experiments/harness/config_tree.h"
#include "experiments/lab/coffee_task.h"
#include "sim/renderer.h"

namespace ttlab::experiments {

enum class RenderedEpisode { kTableTennis, kCoffeeTask };

struct RenderJob {
  RenderedEpisode episode = RenderedEpisode::kTableTennis;
  std::optional<CoffeeTaskConfig> coffee;  // episode coffee_task
  std::string models_dir;
  double timestep_s = 0.001;
  std::uint64_t seed = 1;  // draws the gun's launch
  int num_cameras = 4;  // 0: the scene's own cameras (models/cameras.xml)
  double duration_s = 1.0;
  double frame_rate_hz = 180.0;
  sim::RenderOptions render;
  std::optional<BallState> ball;  // if set, replaces the gun's launch state at t = 0
  int png_every = 18;
  bool video = true;
  double video_fps = 30.0;
};

// The job `root` describes. Throws ConfigError naming the file, line, column and key of any
// problem; unknown keys are errors.
RenderJob readRenderJob(const ConfigValue& root);

}  // namespace ttlab::experiments
