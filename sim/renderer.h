// Headless rendering of a MuJoCo model's fixed cameras with OSMesa (Mesa's llvmpipe software
// rasterizer; no display, no libGL), or, built with -DTTLAB_RENDER_EGL=ON, through an EGL context
// without a surface (the GPU's driver where one is present; MuJoCo's sample/record.cc under
// MJ_EGL). Everything below the context is the same code.
//
// Each Renderer owns one OpenGL context (OSMesa or EGL), one mjrContext and one mjvScene; its
// context is current only during each of its calls, so it may be used from any thread, and be
// handed from one thread to another, but used by one thread at a time. All
// OSMesa contexts of a process share one llvmpipe rasterizer behind a lock, so more threads do not
// give more images per second (two processes gave 1.5x when measured).
// llvmpipe's own rasterizer threads (LP_NUM_THREADS, default: one per core) do help.
//
// Images: 8-bit RGB, row-major, row 0 is the TOP row (OpenGL returns rows bottom-up; they are
// flipped here), column 0 the left; the pixel convention of sim/camera_rig.h, so that
// projectionMatrix() maps a point to the pixel where it is drawn.
//
// Speed (llvmpipe, measured on this machine; README "Cameras and rendering"): the cost of an image
// is mostly vertices, not pixels. The builtin sphere/capsule/cylinder meshes (curve_slices x
// curve_stacks) and the lighting grid MuJoCo lays over every plane (one quad per plane_grid_m,
// 3844 quads for a 12 m floor at MJCF's 0.1 m) are drawn once per camera, so coarser values here
// make rendering ~2.5x faster; with directional lights a coarse grid only moves the specular
// highlight a little (it is interpolated between grid vertices).
// One read-back per camera into an exactly image-sized buffer is faster than tiling all cameras
// into one big buffer (`tile_cameras`): llvmpipe clears a whole buffer fast but a scissored tile
// with a slow quad.
//
// Regions (renderRegions): a camera may render only a rectangle of its image. The viewport is the
// rectangle's size and the camera's frustum is narrowed off-axis (mjvGLCamera's frustum_center,
// bottom and top, set after the scene is built) to exactly the rectangle's part of the full
// frustum, so each pixel is sampled at the same point as in the full image; geoms whose bounding
// sphere lies wholly outside that narrowed frustum are left out of the camera's draw (they cannot
// reach its pixels unless shadows or reflections are on, in which case nothing is culled). The
// pixels equal the full image's up to rasterization rounding at edges (tests/sim/renderer_test.cc).
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace ttlab::sim {

struct GlContext;  // OSMesa or EGL, by build (renderer.cc)

struct RenderOptions {
  int width_px = 640;
  int height_px = 480;
  // Shadow maps from shadow-casting lights: ~8x slower with two spot lights.
  bool shadows = false;
  bool reflections = false;  // reflective materials (a mirror pass per reflective plane)
  // Multisampling of the offscreen buffer (0: off); 4 was 5-8x slower here (render_bench).
  int msaa_samples = 0;
  bool tile_cameras = false;  // all cameras in one buffer and one read-back (slower, see above)
  // Builtin sphere/capsule/cylinder tessellation; 0 keeps the model's <visual><quality>
  // (MuJoCo's defaults: 28 slices, 16 stacks). 12 x 6 keeps a 5 px ball round to the eye and
  // its centroid within the 0.35 px of tests/sim/renderer_test.cc.
  int curve_slices = 12;
  int curve_stacks = 6;
  // Lighting grid of plane geoms (their third size, rendering only) [m]; 0 keeps the model's.
  double plane_grid_m = 1.0;
  int max_geoms = 2000;  // capacity of the abstract scene

  bool operator==(const RenderOptions&) const = default;
};

struct RgbImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> rgb;  // 3 * width_px * height_px bytes, row 0 on top

  const std::uint8_t* pixel(int row, int col) const { return rgb.data() + 3 * (row * width_px + col); }
};

// A rectangle of a camera's image: columns [left_px, left_px + width_px) and rows [top_px,
// top_px + height_px), row 0 on top (the image's own pixel convention).
struct PixelRect {
  int left_px = 0;
  int top_px = 0;
  int width_px = 0;
  int height_px = 0;

  bool empty() const { return width_px <= 0 || height_px <= 0; }
};

// One camera's image and the simulation time of the state it shows.
struct CameraImage {
  int camera_id = -1;  // MuJoCo camera id
  std::string camera_name;
  double time_s = 0.0;  // mjData::time when rendered
  // The part of the camera's full image that `image` holds: the whole image for render(), the
  // requested rectangle for renderRegions() (empty: not rendered, `image` is 0 x 0). Pixel (row,
  // col) of `image` is pixel (top_px + row, left_px + col) of the full image.
  PixelRect region;
  RgbImage image;
};

class Renderer {
 public:
  // Renders the cameras `camera_names` of `model` (all of its cameras if empty), in that order.
  // `model` must outlive the Renderer. Throws std::invalid_argument on unknown names, a model
  // without cameras, or an OSMesa/OpenGL failure.
  Renderer(const mjModel* model, const RenderOptions& options,
           const std::vector<std::string>& camera_names = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders every camera at the state in `data` (positions and camera poses must be current:
  // call mj_forward or mj_step first). `frames` is resized to numCameras() on the first call and
  // reused afterwards without allocation. mjv_updateScene needs a non-const mjData; for fixed
  // cameras it does not change it.
  void render(mjData* data, std::vector<CameraImage>& frames);

  // As render(), but camera i renders only `regions[i]` of its image (clipped to the image; an
  // empty rectangle skips the camera). `regions` has numCameras() entries. Not with tile_cameras.
  // Reuses `frames` without allocation once every image has been as large.
  void renderRegions(mjData* data, const std::vector<PixelRect>& regions,
                     std::vector<CameraImage>& frames);
  // Geoms drawn for each camera by the last renderRegions() call, and the scene's total.
  const std::vector<int>& drawnGeoms() const { return drawn_geoms_; }
  int sceneGeoms() const { return static_cast<int>(all_geoms_.size()); }

  // Points the renderer at `model`, which must have the content of the model it was made for
  // (the same scene loaded again, as every episode's World does): the OpenGL context keeps the
  // meshes, textures and plane grids uploaded from that one, so reusing it skips the context's
  // creation, which costs more than a tracked trial's rendering. Content = the model's arrays and
  // its visual and statistic settings, compared by a 64-bit hash. Returns false, changing nothing,
  // if they differ. `model` must outlive its use.
  bool rebind(const mjModel* model);

  int numCameras() const { return static_cast<int>(cameras_.size()); }
  const std::vector<int>& cameraIds() const { return camera_ids_; }
  const RenderOptions& options() const { return options_; }

 private:
  mjrRect tileViewport(int index) const;
  void copyTile(int index, int buffer_width_px, CameraImage& frame) const;
  void prepareFrames(const mjData* data, std::vector<CameraImage>& frames) const;
  void renderRegion(const PixelRect& region, CameraImage& frame);
  void cullGeoms(const mjvGLCamera& camera, double aspect);

  const mjModel* model_;
  std::size_t model_content_hash_;
  RenderOptions options_;
  std::vector<int> camera_ids_;
  std::vector<std::string> camera_names_;
  std::vector<mjvCamera> cameras_;
  int tile_columns_ = 1;
  int tile_rows_ = 1;
  std::unique_ptr<GlContext> gl_;
  mjvOption option_;
  mjvScene scene_;
  mjrContext context_;
  std::vector<std::uint8_t> readback_;  // bottom-up RGB of the whole offscreen buffer
  std::vector<mjvGeom> all_geoms_;       // the scene's geoms before a region's culling
  std::vector<int> drawn_geoms_;
};

}  // namespace ttlab::sim
