// `ttlab render CONFIG.yaml --out DIR`: renders one episode from every ceiling camera so that a
// person can look at what happened, and `ttlab rig --cameras N --out DIR`: writes a generated
// ceiling rig as an MJCF include file and a vision rig YAML.
//
// render writes to DIR:
//   png/<camera>_<frame>.png   every `output.png_every`-th frame of every camera (frame 0 first)
//   frames.csv                 frame, t_s (capture instant), shown_s (simulation time of the state
//                              drawn, < one step later), camera, png
//   episode.mp4                all frames of all cameras tiled into one picture (OpenCV
//                              VideoWriter, fourcc mp4v), played at output.video_fps
//   cameras.xml                the cameras that were rendered (MJCF include, sim/camera_rig.h)
//   rig.yaml                   their calibration: K, X_WC and the exact P (vision/rig_yaml.h)
// Config keys (all checked strictly; see configs/render_demo.yaml, configs/render_coffee.yaml):
//   episode, models_dir, timestep_s, seed, cameras, duration_s, frame_rate_hz, image{...},
//   ball{...}, coffee_task{...}, output{...}
// episode: table_tennis (default) is sim/episode.h's: the gun serves robot a with a launch drawn
// from `seed`, both arms hold their postures; an optional `ball` section replaces the launch state
// at t = 0. episode: coffee_task is one episode of the whole coffee task
// (experiments/lab/coffee_task.h, models/coffee_task.xml) with the `coffee_task` section as its
// params (the keys of configs/coffee_task.yaml's params), placements drawn from `seed`; it lasts
// the task's own duration and shows the scene's cameras (models/cameras.xml), so `cameras` must
// be 0 and `duration_s` and `ball` are refused.
#include <CLI/CLI.hpp>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "experiments/cli/interrupt.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/cancel.h"
#include "experiments/harness/config_tree.h"
#include "experiments/harness/csv.h"
#include "experiments/harness/params.h"
#include "experiments/cli/subcommand.h"
#include "sim/camera_rig.h"
#include "core/random.h"
#include "sim/coffee_world.h"
#include "sim/episode.h"
#include "experiments/lab/coffee_task.h"
#include "experiments/lab/media.h"
#include "experiments/lab/render_job.h"
#include "sim/renderer.h"
#include "sim/world.h"
#include "vision/camera.h"
#include "vision/rig_yaml.h"

namespace ttlab::experiments {
namespace {

namespace fs = std::filesystem;

// The vision library's camera for a MuJoCo camera: same intrinsics, pose in the vision frame.
vision::Camera toVisionCamera(const sim::CameraModel& camera) {
  const Eigen::Matrix3d K = sim::intrinsicMatrix(camera.fovy_deg, camera.width_px, camera.height_px);
  vision::Intrinsics intrinsics;
  intrinsics.fx_px = K(0, 0);
  intrinsics.fy_px = K(1, 1);
  intrinsics.cx_px = K(0, 2);
  intrinsics.cy_px = K(1, 2);
  intrinsics.width_px = camera.width_px;
  intrinsics.height_px = camera.height_px;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = camera.R_WC;
  X_WC.translation() = camera.p_WC;
  return vision::Camera(camera.name, intrinsics, vision::cameraFromOpenGlPose(X_WC));
}

// Writes DIR/cameras.xml and DIR/rig.yaml for `cameras`.
void writeRigFiles(const std::vector<sim::CameraModel>& cameras, const std::string& out_dir) {
  writeFileAtomically((fs::path(out_dir) / "cameras.xml").string(), sim::rigToMjcf(cameras));
  vision::CameraRig rig;
  for (const sim::CameraModel& camera : cameras) rig.cameras.push_back(toVisionCamera(camera));
  writeFileAtomically((fs::path(out_dir) / "rig.yaml").string(), vision::rigToYaml(rig));
}

cv::Mat toBgr(const sim::RgbImage& image) {
  const cv::Mat rgb(image.height_px, image.width_px, CV_8UC3,
                    const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

// Every camera's frame in a grid, scaled so the picture is at most 1280 px wide, labelled with
// the camera name and the simulation time.
class Mosaic {
 public:
  Mosaic(int num_cameras, int width_px, int height_px) {
    columns_ = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(num_cameras))));
    rows_ = (num_cameras + columns_ - 1) / columns_;
    scale_ = std::min(1.0, 1280.0 / (columns_ * width_px));
    // Even sizes: the MPEG-4 encoder rejects odd ones.
    tile_width_px_ = 2 * static_cast<int>(std::lround(0.5 * width_px * scale_));
    tile_height_px_ = 2 * static_cast<int>(std::lround(0.5 * height_px * scale_));
    picture_ = cv::Mat::zeros(rows_ * tile_height_px_, columns_ * tile_width_px_, CV_8UC3);
  }
  cv::Size size() const { return picture_.size(); }

  const cv::Mat& compose(const std::vector<sim::CameraImage>& frames) {
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const cv::Rect tile((i % columns_) * tile_width_px_, (i / columns_) * tile_height_px_,
                          tile_width_px_, tile_height_px_);
      cv::resize(toBgr(frames[i].image), picture_(tile), tile.size(), 0, 0, cv::INTER_AREA);
      char label[128];
      std::snprintf(label, sizeof(label), "%s  t = %.4f s", frames[i].camera_name.c_str(),
                    frames[i].time_s);
      cv::putText(picture_, label, cv::Point(tile.x + 8, tile.y + 20), cv::FONT_HERSHEY_SIMPLEX,
                  0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
    return picture_;
  }

 private:
  int columns_ = 1;
  int rows_ = 1;
  double scale_ = 1.0;
  int tile_width_px_ = 0;
  int tile_height_px_ = 0;
  cv::Mat picture_;
};

// The job's episode: its rig (if generated), timestep, frame rate and duration, reset from its
// seed, with the job's ball placed.
std::unique_ptr<sim::Episode> makeEpisode(const RenderJob& job) {
  sim::EpisodeConfig episode_config;
  if (job.num_cameras > 0) {
    sim::CeilingRigOptions rig;
    rig.num_cameras = job.num_cameras;
    rig.width_px = job.render.width_px;
    rig.height_px = job.render.height_px;
    episode_config.world.cameras_mjcf = sim::rigToMjcf(sim::makeCeilingRig(rig));
  }
  episode_config.world.models_dir = job.models_dir;
  episode_config.world.timestep_s = job.timestep_s;
  episode_config.cameras.rate_hz = job.frame_rate_hz;
  episode_config.max_duration_s = job.duration_s;
  episode_config.run_full_duration = true;
  auto episode = std::make_unique<sim::Episode>(episode_config);
  std::mt19937_64 rng = makeRng(job.seed, {});
  episode->reset(rng);
  if (job.ball) {
    episode->world().setBall(*job.ball);
    episode->world().forward();
  }
  return episode;
}

// Everything a rendered episode writes: the renderer of `model`'s cameras, the rig files, the
// PNGs, the video and frames.csv (finish()).
class FrameSink {
 public:
  FrameSink(const RenderJob& job, const mjModel* model, const mjData* data, std::string out_dir)
      : job_(job), out_dir_(std::move(out_dir)) {
    fs::create_directories(fs::path(out_dir_) / "png");
    renderer_ = media().makeRenderer(model, job.render);
    std::vector<sim::CameraModel> cameras =
        sim::camerasFromModel(*model, *data, job.render.width_px, job.render.height_px);
    std::vector<sim::CameraModel> rendered;
    for (int id : renderer_->cameraIds()) rendered.push_back(cameras[id]);
    writeRigFiles(rendered, out_dir_);
    mosaic_ = std::make_unique<Mosaic>(renderer_->numCameras(), job.render.width_px,
                                       job.render.height_px);
    if (job.video) {
      try {
        video_ = media().openVideo((fs::path(out_dir_) / "episode.mp4").string(), job.video_fps,
                                   mosaic_->size());
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(std::string("ttlab render: ") + e.what());
      }
    }
    csv_ << "frame,t_s,shown_s,camera,png\n";
  }

  // Frame `index`, captured at t_s, showing the state in `data`.
  void capture(long index, double t_s, mjData* data) {
    // PNGs already written are whole; frames.csv, written at the end, is not written.
    if (stopRequested()) {
      throw Interrupted("render: " + std::to_string(num_frames_) +
                        " frames rendered, their PNGs kept in " + out_dir_ +
                        "/png, frames.csv not written; rerun the command to render");
    }
    renderer_->render(data, frames_);
    ++num_frames_;
    const bool png = job_.png_every > 0 && index % job_.png_every == 0;
    for (const sim::CameraImage& camera_frame : frames_) {
      std::string png_name;
      if (png) {
        char name[160];
        std::snprintf(name, sizeof(name), "png/%s_%05ld.png", camera_frame.camera_name.c_str(),
                      index);
        png_name = name;
        media().writePng((fs::path(out_dir_) / png_name).string(), toBgr(camera_frame.image));
      }
      csv_ << index << ',' << formatNumber(t_s) << ',' << formatNumber(camera_frame.time_s) << ','
           << csvEscape(camera_frame.camera_name) << ',' << png_name << '\n';
    }
    if (video_) video_->write(mosaic_->compose(frames_));
  }

  void finish(int warnings, double simulated_s) {
    video_.reset();  // finishes the file
    writeFileAtomically((fs::path(out_dir_) / "frames.csv").string(), csv_.str());
    if (warnings > 0) std::fprintf(stderr, "ttlab render: MuJoCo raised %d warnings\n", warnings);
    std::printf("ttlab render: %d frames x %d cameras (%.3f s simulated) -> %s\n", num_frames_,
                renderer_->numCameras(), simulated_s, out_dir_.c_str());
  }

 private:
  const RenderJob& job_;
  std::string out_dir_;
  std::unique_ptr<FrameRenderer> renderer_;
  std::unique_ptr<Mosaic> mosaic_;
  std::unique_ptr<VideoFile> video_;
  std::ostringstream csv_;
  std::vector<sim::CameraImage> frames_;
  int num_frames_ = 0;
};

void renderTableTennis(const RenderJob& job, const std::string& out_dir) {
  const std::unique_ptr<sim::Episode> episode_owner = makeEpisode(job);
  sim::Episode& episode = *episode_owner;
  sim::World& world = episode.world();
  FrameSink sink(job, world.model(), world.data(), out_dir);
  // The episode's camera clock picks the steps that show a frame (sim/camera_clock.h): frame k
  // is captured at t_k = k / rate and shows the state at the end of the step covering t_k.
  episode.setFrameCallback([&](const sim::CameraFrame& clock_frame, const sim::World&) {
    sink.capture(clock_frame.index, clock_frame.t_s, world.data());
  });
  episode.run();
  sink.finish(world.warningCount(), world.time());
}

// Frame k at t_k = k / rate, showing the state at the end of the first physics step whose end
// reaches t_k (as the table tennis episode's camera clock does).
void renderCoffeeTask(const RenderJob& job, const std::string& out_dir) {
  const CoffeeTask task(*job.coffee);
  sim::CoffeeWorldConfig world_config = task.worldConfig();
  world_config.models_dir = job.models_dir;
  world_config.timestep_s = job.timestep_s;
  sim::CoffeeWorld world(world_config);
  mj_forward(world.model(), world.data());  // the cameras' poses for the rig files
  std::mt19937_64 rng = makeRng(job.seed, {});
  FrameSink sink(job, world.model(), world.data(), out_dir);
  long next = 0;
  const auto due = [&] { return next / job.frame_rate_hz; };
  const auto after_step = [&](const sim::CoffeeWorld&) {
    while (world.time() + 1e-9 >= due()) {
      sink.capture(next, due(), world.data());
      ++next;
    }
  };
  task.run(world, rng, after_step);
  sink.finish(world.warningCount(), world.time());
}

int renderEpisode(const std::string& config_path, const std::string& out_dir) {
  const RenderJob job = readRenderJob(loadYamlFile(config_path));
  if (job.episode == RenderedEpisode::kCoffeeTask) {
    renderCoffeeTask(job, out_dir);
  } else {
    renderTableTennis(job, out_dir);
  }
  return 0;
}

struct RenderArgs {
  std::string config;
  std::string out;
};

TTLAB_REGISTER_SUBCOMMAND(
    "render", "Render an episode from every camera: PNGs, frames.csv, an MP4 and the rig",
    [](CLI::App& app) {
      auto args = std::make_shared<RenderArgs>();
      app.add_option("config", args->config, "Render config (YAML), e.g. configs/render_demo.yaml")
          ->required();
      app.add_option("--out", args->out, "Output folder")->required();
      return [args] {
        installInterruptHandlers();
        return renderEpisode(args->config, args->out);
      };
    });

struct RigArgs {
  int cameras = 4;
  std::string out;
};

TTLAB_REGISTER_SUBCOMMAND(
    "rig",
    "Write a generated ceiling rig of N cameras: DIR/cameras.xml (MJCF include) and DIR/rig.yaml",
    [](CLI::App& app) {
      auto args = std::make_shared<RigArgs>();
      app.add_option("--cameras", args->cameras, "Number of cameras")->check(CLI::Range(1, 1000));
      app.add_option("--out", args->out, "Output folder")->required();
      return [args] {
        sim::CeilingRigOptions options;
        options.num_cameras = args->cameras;
        fs::create_directories(args->out);
        writeRigFiles(sim::makeCeilingRig(options), args->out);
        std::printf("ttlab rig: %d cameras -> %s/cameras.xml, rig.yaml\n", args->cameras,
                    args->out.c_str());
        return 0;
      };
    });

}  // namespace
}  // namespace ttlab::experiments
