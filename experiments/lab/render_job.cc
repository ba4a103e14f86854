#include "experiments/lab/render_job.h"

#include <vector>

#include "experiments/harness/params.h"
#include "sim/world.h"

namespace ttlab::experiments {
namespace {

Eigen::Vector3d vector3(const Params& params, std::string_view key, const Eigen::Vector3d& fallback) {
  const std::vector<double> values =
      params.numbers(key, std::vector<double>{fallback.x(), fallback.y(), fallback.z()});
  if (values.size() != 3) params.fail(key, "expected a list of 3 numbers");
  return Eigen::Vector3d(values[0], values[1], values[2]);
}

}  // namespace

RenderJob readRenderJob(const ConfigValue& root) {
  const Params params(root, "");
  RenderJob job;
  const bool coffee =
      params.choice("episode", {"table_tennis", "coffee_task"}, "table_tennis") == "coffee_task";
  job.models_dir = params.path("models_dir", sim::defaultModelsDir());
  job.timestep_s = params.number("timestep_s", 0.001, 1e-5, 0.01);
  job.seed = static_cast<std::uint64_t>(params.integer("seed", 1, 0));
  job.num_cameras = static_cast<int>(params.integer("cameras", coffee ? 0 : 4, 0, 100));
  if (coffee) {
    job.episode = RenderedEpisode::kCoffeeTask;
    if (job.num_cameras != 0) {
      params.fail("cameras", "the coffee task shows the scene's own cameras: set 0");
    }
    if (params.has("duration_s")) {
      params.fail("duration_s", "the coffee task lasts its own duration");
    }
    if (params.has("ball")) params.fail("ball", "only for episode: table_tennis");
    job.coffee = readCoffeeTaskConfig(params.section("coffee_task"));
  } else if (params.has("coffee_task")) {
    params.fail("coffee_task", "only for episode: coffee_task");
  }
  job.duration_s = coffee ? 0.0 : params.number("duration_s", 1.0, 0.0, 60.0);
  job.frame_rate_hz = params.number("frame_rate_hz", 180.0, 1.0, 10000.0);
  const Params image = params.section("image");
  job.render.width_px = static_cast<int>(image.integer("width_px", 640, 16, 4096));
  job.render.height_px = static_cast<int>(image.integer("height_px", 480, 16, 4096));
  job.render.shadows = image.boolean("shadows", false);
  job.render.reflections = image.boolean("reflections", false);
  job.render.msaa_samples = static_cast<int>(image.integer("msaa_samples", 0, 0, 16));
  if (params.has("ball")) {
    const Params ball = params.section("ball");
    BallState state;
    state.p_W = vector3(ball, "position_m", Eigen::Vector3d(0.0, 1.6, 1.0));
    state.v_W = vector3(ball, "velocity_mps", Eigen::Vector3d(0.0, -5.5, 1.0));
    state.w_W = vector3(ball, "spin_radps", Eigen::Vector3d::Zero());
    job.ball = state;
  }
  const Params output = params.section("output");
  job.png_every = static_cast<int>(output.integer("png_every", 18, 0, 1000000));
  job.video = output.boolean("video", true);
  job.video_fps = output.number("video_fps", 30.0, 1.0, 1000.0);
  rejectUnreadKeys(root, "");
  return job;
}

}  // namespace ttlab::experiments
