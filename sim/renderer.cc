#include "sim/renderer.h"

#ifdef TTLAB_RENDER_EGL
#include <EGL/egl.h>
#else
#include <GL/osmesa.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/check.h"

namespace ttlab::sim {

#ifdef TTLAB_RENDER_EGL
// An EGL context on the default display with no surface: MuJoCo draws into its own offscreen
// framebuffer. The display is never terminated: it is shared by every Renderer of the process.
struct GlContext {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;

  GlContext() {
    display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    TTLAB_CHECK(display != EGL_NO_DISPLAY, "Renderer", "eglGetDisplay failed");
    EGLint major = 0, minor = 0;
    // Mesa without a display (no X, no Wayland) needs EGL_PLATFORM=surfaceless in the
    // environment; a GPU's driver (e.g. NVIDIA's) does not.
    TTLAB_CHECK(eglInitialize(display, &major, &minor) == EGL_TRUE, "Renderer",
                "eglInitialize failed, error ", eglGetError(),
                " (without a display, Mesa needs EGL_PLATFORM=surfaceless)");
    const EGLint attributes[] = {EGL_RED_SIZE,      8,  EGL_GREEN_SIZE,   8,
                                 EGL_BLUE_SIZE,     8,  EGL_ALPHA_SIZE,   8,
                                 EGL_DEPTH_SIZE,    24, EGL_STENCIL_SIZE, 8,
                                 EGL_COLOR_BUFFER_TYPE, EGL_RGB_BUFFER,
                                 EGL_SURFACE_TYPE,  EGL_PBUFFER_BIT,
                                 EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config;
    EGLint configs = 0;
    TTLAB_CHECK(eglChooseConfig(display, attributes, &config, 1, &configs) == EGL_TRUE &&
                    configs == 1,
                "Renderer", "eglChooseConfig found no RGBA8/depth 24/stencil 8 OpenGL config");
    TTLAB_CHECK(eglBindAPI(EGL_OPENGL_API) == EGL_TRUE, "Renderer", "eglBindAPI failed");
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
    TTLAB_CHECK(context != EGL_NO_CONTEXT, "Renderer", "eglCreateContext failed, error ",
                eglGetError());
  }
  ~GlContext() {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display, context);
  }
  void makeCurrent() {
    // The bound API is per thread.
    const bool ok = eglBindAPI(EGL_OPENGL_API) == EGL_TRUE &&
                    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) == EGL_TRUE;
    TTLAB_CHECK(ok, "Renderer", "eglMakeCurrent failed, error ", eglGetError());
  }
  void release() { eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }
};
#else
struct GlContext {
  // OSMesa wants a default framebuffer even though MuJoCo draws into its own offscreen one.
  static constexpr int kDefaultFramebufferPx = 16;
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> default_framebuffer;

  GlContext() {
    context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
    TTLAB_CHECK(context != nullptr, "Renderer", "OSMesaCreateContextExt failed");
    default_framebuffer.assign(4 * kDefaultFramebufferPx * kDefaultFramebufferPx, 0);
  }
  ~GlContext() { OSMesaDestroyContext(context); }
  void makeCurrent() {
    const bool ok = OSMesaMakeCurrent(context, default_framebuffer.data(), GL_UNSIGNED_BYTE,
                                      kDefaultFramebufferPx, kDefaultFramebufferPx);
    TTLAB_CHECK(ok, "Renderer", "OSMesaMakeCurrent failed");
  }
  void release() { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }
};
#endif

// The context is current only while a Renderer call runs. A context left current in a thread
// that has moved on is still touched by that thread's next make-current (Mesa flushes and unbinds
// it) while another thread may be drawing with it: that crashed renderers handed between threads.
class CurrentDuringCall {
 public:
  explicit CurrentDuringCall(GlContext& gl) : gl_(gl) { gl_.makeCurrent(); }
  ~CurrentDuringCall() { gl_.release(); }
  CurrentDuringCall(const CurrentDuringCall&) = delete;
  CurrentDuringCall& operator=(const CurrentDuringCall&) = delete;

 private:
  GlContext& gl_;
};

namespace {

void checkRenderOptions(const mjModel* model, const RenderOptions& options) {
  TTLAB_CHECK(model != nullptr, "Renderer", "model is null");
  TTLAB_CHECK(options.width_px > 0 && options.height_px > 0, "Renderer", "image size is ",
              options.width_px, "x", options.height_px, ", expected positive");
  TTLAB_CHECK(options.msaa_samples >= 0, "Renderer", "msaa_samples is ", options.msaa_samples,
              ", expected >= 0");
  TTLAB_CHECK(options.curve_slices >= 0 && options.curve_stacks >= 0, "Renderer",
              "curve detail is ", options.curve_slices, " slices x ", options.curve_stacks,
              " stacks, expected >= 0 (0: model's)");
  TTLAB_CHECK(options.plane_grid_m >= 0.0, "Renderer", "plane_grid_m is ", options.plane_grid_m,
              ", expected >= 0 (0: model's)");
  TTLAB_CHECK(options.max_geoms > 0, "Renderer", "max_geoms is ", options.max_geoms,
              ", expected > 0");
}

// What an mjrContext is made from: every array of the model (its one buffer) and the visual and
// statistic settings (mjr_makeContext reads both).
std::size_t modelContentHash(const mjModel* model) {
  const auto bytes = [](const void* p, std::size_t n) {
    return std::hash<std::string_view>{}(std::string_view(static_cast<const char*>(p), n));
  };
  std::size_t h = bytes(model->buffer, static_cast<std::size_t>(model->nbuffer));
  for (const std::size_t part : {bytes(&model->vis, sizeof(model->vis)),
                                 bytes(&model->stat, sizeof(model->stat)),
                                 static_cast<std::size_t>(model->nbuffer)}) {
    h ^= part + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  }
  return h;
}

// A copy of `model` with this renderer's offscreen buffer size, multisampling, curve tessellation
// and plane grids (the caller deletes it).
mjModel* renderModel(const mjModel* model, const RenderOptions& options, int buffer_width_px,
                     int buffer_height_px) {
  mjModel* render_model = mj_copyModel(nullptr, model);
  TTLAB_CHECK(render_model != nullptr, "Renderer", "mj_copyModel failed");
  render_model->vis.global.offwidth = buffer_width_px;
  render_model->vis.global.offheight = buffer_height_px;
  render_model->vis.quality.offsamples = options.msaa_samples;
  if (options.curve_slices > 0) render_model->vis.quality.numslices = options.curve_slices;
  if (options.curve_stacks > 0) render_model->vis.quality.numstacks = options.curve_stacks;
  if (options.plane_grid_m > 0.0) {
    for (int geom = 0; geom < render_model->ngeom; ++geom) {
      if (render_model->geom_type[geom] == mjGEOM_PLANE) {
        render_model->geom_size[3 * geom + 2] = options.plane_grid_m;
      }
    }
  }
  return render_model;
}

}  // namespace

Renderer::Renderer(const mjModel* model, const RenderOptions& options,
                   const std::vector<std::string>& camera_names)
    : model_(model), model_content_hash_(0), options_(options) {
  checkRenderOptions(model, options);
  model_content_hash_ = modelContentHash(model);
  TTLAB_CHECK(model->ncam > 0, "Renderer", "model has no cameras");

  if (camera_names.empty()) {
    for (int id = 0; id < model->ncam; ++id) {
      camera_ids_.push_back(id);
      const char* name = mj_id2name(model, mjOBJ_CAMERA, id);
      camera_names_.push_back(name ? name : "");
    }
  } else {
    for (const std::string& name : camera_names) {
      const int id = mj_name2id(model, mjOBJ_CAMERA, name.c_str());
      TTLAB_CHECK(id >= 0, "Renderer", "model has no camera named '", name, "'");
      camera_ids_.push_back(id);
      camera_names_.push_back(name);
    }
  }
  for (int id : camera_ids_) {
    mjvCamera camera;
    mjv_defaultCamera(&camera);
    camera.type = mjCAMERA_FIXED;
    camera.fixedcamid = id;
    cameras_.push_back(camera);
  }

  const int n = numCameras();
  if (options.tile_cameras) {
    tile_columns_ = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
    tile_rows_ = (n + tile_columns_ - 1) / tile_columns_;
  }
  const int buffer_width_px = tile_columns_ * options.width_px;
  const int buffer_height_px = tile_rows_ * options.height_px;

  gl_ = std::make_unique<GlContext>();
  const CurrentDuringCall current(*gl_);

  // The offscreen buffer size, multisampling, curve tessellation and plane grids are read from
  // the model when the context is made, so a copy carries this renderer's values.
  mjModel* render_model = renderModel(model, options, buffer_width_px, buffer_height_px);
  mjr_defaultContext(&context_);
  mjr_makeContext(render_model, &context_, mjFONTSCALE_50);
  mj_deleteModel(render_model);

  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  TTLAB_CHECK(context_.currentBuffer == mjFB_OFFSCREEN, "Renderer",
              "offscreen rendering is not supported by this OpenGL context");
  const mjrRect max_viewport = mjr_maxViewport(&context_);
  TTLAB_CHECK(max_viewport.width >= buffer_width_px && max_viewport.height >= buffer_height_px,
              "Renderer", "offscreen buffer is ", max_viewport.width, "x", max_viewport.height,
              ", expected at least ", buffer_width_px, "x", buffer_height_px);

  mjv_defaultOption(&option_);
  mjv_defaultScene(&scene_);
  mjv_makeScene(model, &scene_, options.max_geoms);
  scene_.flags[mjRND_SHADOW] = options.shadows ? 1 : 0;
  scene_.flags[mjRND_REFLECTION] = options.reflections ? 1 : 0;

  readback_.resize(3 * static_cast<std::size_t>(options.tile_cameras ? buffer_width_px : options.width_px) *
                   (options.tile_cameras ? buffer_height_px : options.height_px));
  TTLAB_CHECK(mjr_getError() == 0, "Renderer", "OpenGL error ", mjr_getError(),
              " while creating the context");
}

Renderer::~Renderer() {
  const CurrentDuringCall current(*gl_);
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

bool Renderer::rebind(const mjModel* model) {
  TTLAB_CHECK(model != nullptr, "Renderer::rebind", "model is null");
  // The address alone proves nothing: the next episode's model may be allocated where the last
  // one was freed.
  if (modelContentHash(model) != model_content_hash_) return false;
  model_ = model;
  return true;
}

mjrRect Renderer::tileViewport(int index) const {
  if (!options_.tile_cameras) return mjrRect{0, 0, options_.width_px, options_.height_px};
  // Tiles fill the grid left to right, top to bottom (OpenGL's y axis points up).
  const int column = index % tile_columns_;
  const int row_from_top = index / tile_columns_;
  return mjrRect{column * options_.width_px,
                 (tile_rows_ - 1 - row_from_top) * options_.height_px, options_.width_px,
                 options_.height_px};
}

void Renderer::copyTile(int index, int buffer_width_px, CameraImage& frame) const {
  const mjrRect tile = options_.tile_cameras ? tileViewport(index) : mjrRect{0, 0, 0, 0};
  const std::size_t row_bytes = 3 * static_cast<std::size_t>(options_.width_px);
  for (int row = 0; row < options_.height_px; ++row) {
    // Image row 0 is the top: the last OpenGL row of the tile.
    const int gl_row = tile.bottom + options_.height_px - 1 - row;
    const std::uint8_t* source =
        readback_.data() + 3 * (static_cast<std::size_t>(gl_row) * buffer_width_px + tile.left);
    std::memcpy(frame.image.rgb.data() + row * row_bytes, source, row_bytes);
  }
}

void Renderer::prepareFrames(const mjData* data, std::vector<CameraImage>& frames) const {
  const int n = numCameras();
  if (static_cast<int>(frames.size()) != n) frames.resize(n);
  for (int i = 0; i < n; ++i) {
    CameraImage& frame = frames[i];
    frame.camera_id = camera_ids_[i];
    if (frame.camera_name != camera_names_[i]) frame.camera_name = camera_names_[i];
    frame.time_s = data->time;
    frame.region = PixelRect{0, 0, options_.width_px, options_.height_px};
    frame.image.width_px = options_.width_px;
    frame.image.height_px = options_.height_px;
    frame.image.rgb.resize(3 * static_cast<std::size_t>(options_.width_px) * options_.height_px);
  }
}

void Renderer::render(mjData* data, std::vector<CameraImage>& frames) {
  TTLAB_CHECK(data != nullptr, "Renderer::render", "data is null");
  const int n = numCameras();
  prepareFrames(data, frames);

  const CurrentDuringCall current(*gl_);
  // The geoms do not depend on the camera (mjr_render sorts transparent ones per camera), so the
  // scene is built once and only its camera changes.
  mjv_updateScene(model_, data, &option_, nullptr, &cameras_[0], mjCAT_ALL, &scene_);
  const int buffer_width_px = options_.tile_cameras ? tile_columns_ * options_.width_px
                                                    : options_.width_px;
  for (int i = 0; i < n; ++i) {
    if (i > 0) mjv_updateCamera(model_, data, &cameras_[i], &scene_);
    mjr_render(tileViewport(i), &scene_, &context_);
    if (!options_.tile_cameras) {
      mjr_readPixels(readback_.data(), nullptr, tileViewport(i), &context_);
      copyTile(i, buffer_width_px, frames[i]);
    }
  }
  if (options_.tile_cameras) {
    const mjrRect whole{0, 0, buffer_width_px, tile_rows_ * options_.height_px};
    mjr_readPixels(readback_.data(), nullptr, whole, &context_);
    for (int i = 0; i < n; ++i) copyTile(i, buffer_width_px, frames[i]);
  }
  const int error = mjr_getError();
  TTLAB_CHECK(error == 0, "Renderer::render", "OpenGL error ", error);
}

void Renderer::renderRegions(mjData* data, const std::vector<PixelRect>& regions,
                             std::vector<CameraImage>& frames) {
  const char* where = "Renderer::renderRegions";
  TTLAB_CHECK(data != nullptr, where, "data is null");
  TTLAB_CHECK(!options_.tile_cameras, where, "regions need tile_cameras = false");
  const int n = numCameras();
  TTLAB_CHECK(static_cast<int>(regions.size()) == n, where, "got ", regions.size(),
              " regions, expected one per camera (", n, ")");
  prepareFrames(data, frames);

  const CurrentDuringCall current(*gl_);
  mjv_updateScene(model_, data, &option_, nullptr, &cameras_[0], mjCAT_ALL, &scene_);
  all_geoms_.assign(scene_.geoms, scene_.geoms + scene_.ngeom);
  drawn_geoms_.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    // Clipped to the image.
    const PixelRect& want = regions[i];
    const int left = std::max(0, want.left_px), top = std::max(0, want.top_px);
    const int right = std::min(options_.width_px, want.left_px + std::max(0, want.width_px));
    const int bottom = std::min(options_.height_px, want.top_px + std::max(0, want.height_px));
    CameraImage& frame = frames[i];
    frame.region = PixelRect{left, top, std::max(0, right - left), std::max(0, bottom - top)};
    if (frame.region.empty()) frame.region = PixelRect{};
    frame.image.width_px = frame.region.width_px;
    frame.image.height_px = frame.region.height_px;
    frame.image.rgb.resize(3 * static_cast<std::size_t>(frame.image.width_px) *
                           frame.image.height_px);
    if (frame.region.empty()) continue;
    if (i > 0) mjv_updateCamera(model_, data, &cameras_[i], &scene_);
    renderRegion(frame.region, frame);
    drawn_geoms_[i] = scene_.ngeom;
  }
  std::copy(all_geoms_.begin(), all_geoms_.end(), scene_.geoms);
  scene_.ngeom = static_cast<int>(all_geoms_.size());
  const int error = mjr_getError();
  TTLAB_CHECK(error == 0, where, "OpenGL error ", error);
}

void Renderer::renderRegion(const PixelRect& region, CameraImage& frame) {
  const double width_px = options_.width_px, height_px = options_.height_px;
  for (mjvGLCamera& camera : scene_.camera) {
    // The full image spans [center - half_width, center + half_width] x [bottom, top] on the near
    // plane (mjr_render matches the half width to the viewport's aspect); one pixel is
    // (top - bottom) / height_px wide and high, so the region's part is cut out pixel-exactly.
    const double top = camera.frustum_top, bottom = camera.frustum_bottom;
    const double pixel = (top - bottom) / height_px;
    const double left = camera.frustum_center - 0.5 * width_px * pixel;
    camera.frustum_center =
        static_cast<float>(left + pixel * (region.left_px + 0.5 * region.width_px));
    camera.frustum_top = static_cast<float>(top - pixel * region.top_px);
    camera.frustum_bottom = static_cast<float>(top - pixel * (region.top_px + region.height_px));
  }
  cullGeoms(mjv_averageCamera(&scene_.camera[0], &scene_.camera[1]),
            static_cast<double>(region.width_px) / region.height_px);
  const mjrRect viewport{0, 0, region.width_px, region.height_px};
  mjr_render(viewport, &scene_, &context_);
  mjr_readPixels(readback_.data(), nullptr, viewport, &context_);
  const std::size_t row_bytes = 3 * static_cast<std::size_t>(region.width_px);
  for (int row = 0; row < region.height_px; ++row) {
    // Image row 0 is the top: the last OpenGL row.
    std::memcpy(frame.image.rgb.data() + row * row_bytes,
                readback_.data() + (region.height_px - 1 - row) * row_bytes, row_bytes);
  }
}

void Renderer::cullGeoms(const mjvGLCamera& camera, double aspect) {
  if (options_.shadows || options_.reflections) {
    // Shadow maps and mirror passes draw geoms outside the frustum into it.
    std::copy(all_geoms_.begin(), all_geoms_.end(), scene_.geoms);
    scene_.ngeom = static_cast<int>(all_geoms_.size());
    return;
  }
  // Side planes of the (off-axis) frustum in camera coordinates (x right, y up, z forward), as
  // inward normals; near = n, x in [l, r] and y in [b, t] at z = n; `aspect` = viewport width /
  // height, from which mjr_render sets the horizontal extent.
  const double n = camera.frustum_near;
  const double half_width = 0.5 * static_cast<double>(camera.frustum_top - camera.frustum_bottom) *
                            aspect;
  const double l = camera.frustum_center - half_width, r = camera.frustum_center + half_width;
  const double b = camera.frustum_bottom, t = camera.frustum_top;
  const Eigen::Vector3d planes[4] = {Eigen::Vector3d(n, 0, -l).normalized(),
                                     Eigen::Vector3d(-n, 0, r).normalized(),
                                     Eigen::Vector3d(0, n, -b).normalized(),
                                     Eigen::Vector3d(0, -n, t).normalized()};
  const Eigen::Vector3d forward(camera.forward[0], camera.forward[1], camera.forward[2]);
  const Eigen::Vector3d up(camera.up[0], camera.up[1], camera.up[2]);
  const Eigen::Vector3d right = forward.cross(up);
  const Eigen::Vector3d eye(camera.pos[0], camera.pos[1], camera.pos[2]);
  int kept = 0;
  for (const mjvGeom& geom : all_geoms_) {
    bool visible = true;
    // Model geoms have a bounding sphere about their frame; planes (rbound 0) and decor do not
    // and are always drawn.
    if (geom.modelrbound > 0.0f) {
      const Eigen::Vector3d d = Eigen::Vector3d(geom.pos[0], geom.pos[1], geom.pos[2]) - eye;
      const Eigen::Vector3d p_C(d.dot(right), d.dot(up), d.dot(forward));
      for (const Eigen::Vector3d& plane : planes) {
        if (plane.dot(p_C) < -geom.modelrbound) visible = false;
      }
    }
    if (visible) scene_.geoms[kept++] = geom;
  }
  scene_.ngeom = kept;
}

}  // namespace ttlab::sim
