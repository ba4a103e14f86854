// Rendering speed of the ceiling cameras (sim/renderer.h) with OSMesa/llvmpipe.
//
// BM_RenderCameras renders all cameras of the lab scene once per iteration at the state of an
// episode in flight and reports images/s and the real-time factor of a 180 Hz stream of all
// cameras (images/s / (180 x cameras)); the target is 0.3x at VGA on 2 cores. Variants: image
// size, shadows, 4x MSAA, all cameras tiled into one buffer, MuJoCo's own curve detail and plane
// grids. Also reported: images per CPU second (all threads), which stays meaningful when other
// jobs share the cores. LP_NUM_THREADS (llvmpipe's rasterizer threads) is read from the environment when the
// first context is made, so compare it by running the binary twice.
//
// Tracked regions (Renderer::renderRegions): BM_RenderCamerasRegion/<side> renders every camera's
// side x side pixels around the ball's projection (ball in flight over the table), against
// BM_RenderCamerasFull at the same state; the /Detect variants add the ball detector (5x5 unit +
// Algorithm 6, vision/ball_detector.h) on each image, the path of experiments/lab/policy_vision.h.
// The tracker's gate regions are ~30-60 px in flight (policy_bench's BM_PolicyVisionEpisode
// reports their mean). The detector's unit is trained on synthetic images (as vision_bench): its
// cost per pixel does not depend on its weights.
//
// The scene is models/scene.xml with the default cameras.xml (another one via TTLAB_SCENE=path).
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <cstdlib>
#include <ctime>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/random.h"
#include "sim/camera_rig.h"
#include "sim/renderer.h"
#include "sim/world.h"
#include "vision/ball_classifier.h"
#include "vision/ball_detector.h"
#include "vision/synthetic_images.h"

namespace {

struct Scene {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  Scene() {
    char error[1000] = "";
    const char* override_path = std::getenv("TTLAB_SCENE");
    const std::string path =
        override_path ? override_path : ttlab::sim::defaultModelsDir() + "/scene.xml";
    model = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
    if (!model) throw std::runtime_error("render_bench: " + path + ": " + error);
    data = mj_makeData(model);
    if (model->nkey > 0) mj_resetDataKeyframe(model, data, 0);
    mj_forward(model, data);
  }
  ~Scene() {
    mj_deleteData(data);
    mj_deleteModel(model);
  }
};

Scene& scene() {
  static Scene instance;
  return instance;
}

// CPU time of the whole process, including llvmpipe's rasterizer threads.
double processCpuSeconds() {
  timespec now;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return now.tv_sec + 1e-9 * now.tv_nsec;
}

// Images per wall second and per CPU second of `cameras` images per iteration, and the real-time
// factor against the 180 Hz cameras.
void setImageCounters(benchmark::State& state, double cameras, double cpu_s) {
  state.counters["images_per_s"] =
      benchmark::Counter(cameras * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["realtime_x_180Hz"] =
      benchmark::Counter(state.iterations() / 180.0, benchmark::Counter::kIsRate);
  state.counters["images_per_cpu_s"] = cameras * state.iterations() / cpu_s;
}

void renderCameras(benchmark::State& state, ttlab::sim::RenderOptions options) {
  Scene& lab = scene();
  ttlab::sim::Renderer renderer(lab.model, options);
  std::vector<ttlab::sim::CameraImage> frames;
  renderer.render(lab.data, frames);  // warm-up: first-use compilation of llvmpipe's shaders
  const double cpu_start_s = processCpuSeconds();
  for (auto _ : state) {
    renderer.render(lab.data, frames);
    benchmark::DoNotOptimize(frames.front().image.rgb.data());
  }
  const double cpu_s = processCpuSeconds() - cpu_start_s;
  const double cameras = renderer.numCameras();
  setImageCounters(state, cameras, cpu_s);
  state.SetLabel(std::to_string(renderer.numCameras()) + " cameras " +
                 std::to_string(options.width_px) + "x" + std::to_string(options.height_px));
}

ttlab::sim::RenderOptions vga() { return ttlab::sim::RenderOptions{}; }

void BM_RenderCameras(benchmark::State& state) { renderCameras(state, vga()); }

void BM_RenderCameras_320x240(benchmark::State& state) {
  ttlab::sim::RenderOptions options = vga();
  options.width_px = 320;
  options.height_px = 240;
  renderCameras(state, options);
}

void BM_RenderCameras_Shadows(benchmark::State& state) {
  ttlab::sim::RenderOptions options = vga();
  options.shadows = true;
  renderCameras(state, options);
}

void BM_RenderCameras_Msaa4(benchmark::State& state) {
  ttlab::sim::RenderOptions options = vga();
  options.msaa_samples = 4;
  renderCameras(state, options);
}

void BM_RenderCameras_ShadowsMsaa4(benchmark::State& state) {
  ttlab::sim::RenderOptions options = vga();
  options.shadows = true;
  options.msaa_samples = 4;
  renderCameras(state, options);
}

void BM_RenderCameras_Tiled(benchmark::State& state) {
  ttlab::sim::RenderOptions options = vga();
  options.tile_cameras = true;
  renderCameras(state, options);
}

// MuJoCo's own curve detail (28 x 16) and the model's plane grids: the renderer before tuning.
void BM_RenderCameras_ModelDetail(benchmark::State& state) {
  ttlab::sim::RenderOptions options = vga();
  options.curve_slices = 0;
  options.curve_stacks = 0;
  options.plane_grid_m = 0.0;
  renderCameras(state, options);
}

// The untuned renderer with shadows and 4x MSAA: the ~11 images/s starting point of issue 3.
void BM_RenderCameras_ModelDetailShadowsMsaa4(benchmark::State& state) {
  ttlab::sim::RenderOptions options = vga();
  options.curve_slices = 0;
  options.curve_stacks = 0;
  options.plane_grid_m = 0.0;
  options.shadows = true;
  options.msaa_samples = 4;
  renderCameras(state, options);
}

// The scene with the ball in flight over the table, and each camera's rectangle of `side_px`
// around the ball's projection (side_px 0: the whole image).
struct InFlight {
  mjData* data = nullptr;
  std::vector<ttlab::sim::PixelRect> regions;
  InFlight(const mjModel* model, int side_px) {
    data = mj_makeData(model);
    if (model->nkey > 0) mj_resetDataKeyframe(model, data, 0);
    const int joint = mj_name2id(model, mjOBJ_JOINT, "ball_free");
    if (joint < 0) throw std::runtime_error("render_bench: the scene has no joint ball_free");
    const Eigen::Vector3d p_WBall(0.2, 0.4, 1.1);
    for (int k = 0; k < 3; ++k) data->qpos[model->jnt_qposadr[joint] + k] = p_WBall[k];
    mj_forward(model, data);
    for (const ttlab::sim::CameraModel& camera :
         ttlab::sim::camerasFromModel(*model, *data, 640, 480)) {
      const Eigen::Vector2d uv = ttlab::sim::projectPoint(camera, p_WBall);
      regions.push_back(side_px > 0 ? ttlab::sim::PixelRect{static_cast<int>(uv.x()) - side_px / 2,
                                                            static_cast<int>(uv.y()) - side_px / 2,
                                                            side_px, side_px}
                                    : ttlab::sim::PixelRect{0, 0, 640, 480});
    }
  }
  ~InFlight() { mj_deleteData(data); }
};

const ttlab::vision::BallClassifier& syntheticClassifier() {
  static const ttlab::vision::BallClassifier classifier = [] {
    std::mt19937_64 rng = ttlab::makeRng(4, {1});
    std::vector<ttlab::vision::LabelledImage> train;
    for (int i = 0; i < 30; ++i) train.push_back(ttlab::vision::synthesizeBallImage({}, rng));
    return ttlab::vision::trainBallClassifier(train, {}, rng, nullptr);
  }();
  return classifier;
}

// Region (side_px > 0) or full-frame rendering of every camera, optionally with detection.
void renderInFlight(benchmark::State& state, int side_px, bool detect) {
  Scene& lab = scene();
  InFlight flight(lab.model, side_px);
  ttlab::sim::Renderer renderer(lab.model, vga());
  ttlab::vision::BallDetector detector(syntheticClassifier());
  std::vector<ttlab::sim::CameraImage> frames;
  int found = 0;
  auto once = [&] {
    if (side_px > 0) {
      renderer.renderRegions(flight.data, flight.regions, frames);
    } else {
      renderer.render(flight.data, frames);
    }
    if (!detect) return;
    for (const ttlab::sim::CameraImage& frame : frames) {
      const ttlab::sim::RgbImage& im = frame.image;
      if (im.rgb.empty()) continue;
      const cv::Mat view(im.height_px, im.width_px, CV_8UC3, const_cast<std::uint8_t*>(im.rgb.data()));
      found += detector.detect(view).has_value();
    }
  };
  once();  // warm-up: first-use compilation of llvmpipe's shaders
  found = 0;
  const double cpu_start_s = processCpuSeconds();
  for (auto _ : state) {
    once();
    benchmark::DoNotOptimize(frames.front().image.rgb.data());
  }
  const double cpu_s = processCpuSeconds() - cpu_start_s;
  const double cameras = renderer.numCameras();
  setImageCounters(state, cameras, cpu_s);
  if (detect) state.counters["detected_per_image"] = found / (cameras * state.iterations());
  state.SetLabel(std::to_string(renderer.numCameras()) + " cameras " +
                 (side_px > 0 ? std::to_string(side_px) + "x" + std::to_string(side_px) + " regions"
                              : std::string("640x480")));
}

void BM_RenderCamerasFull(benchmark::State& state) { renderInFlight(state, 0, false); }
void BM_RenderCamerasFullDetect(benchmark::State& state) { renderInFlight(state, 0, true); }
void BM_RenderCamerasRegion(benchmark::State& state) {
  renderInFlight(state, static_cast<int>(state.range(0)), false);
}
void BM_RenderCamerasRegionDetect(benchmark::State& state) {
  renderInFlight(state, static_cast<int>(state.range(0)), true);
}

BENCHMARK(BM_RenderCamerasFull)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderCamerasFullDetect)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderCamerasRegion)->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderCamerasRegionDetect)
    ->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderCameras)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderCameras_320x240)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderCameras_Shadows)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderCameras_Msaa4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderCameras_ShadowsMsaa4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderCameras_Tiled)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderCameras_ModelDetail)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderCameras_ModelDetailShadowsMsaa4)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
