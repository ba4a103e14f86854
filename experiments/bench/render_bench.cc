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
// The scene is models/scene.xml with the default cameras.xml (another one via TTLAB_SCENE=path).
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <cstdlib>
#include <ctime>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/renderer.h"
#include "sim/world.h"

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
  state.counters["images_per_s"] =
      benchmark::Counter(cameras * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["realtime_x_180Hz"] =
      benchmark::Counter(state.iterations() / 180.0, benchmark::Counter::kIsRate);
  state.counters["images_per_cpu_s"] = cameras * state.iterations() / cpu_s;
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
