// The module ttlab_media_module (experiments/lab/media.h): sim/renderer.h with OSMesa, and
// OpenCV's videoio and imgcodecs.
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

#include "experiments/lab/media.h"

namespace ttlab::experiments {
namespace {

// MuJoCo loads its OpenGL functions through the global symbol scope (OSMesaGetProcAddress), but a
// module's libraries are loaded into a local one: put libOSMesa into the global scope, once.
void makeOsMesaGlobal() {
  static const bool done = [] {
    Dl_info info{};
    if (::dladdr(reinterpret_cast<void*>(&OSMesaGetProcAddress), &info) == 0 ||
        info.dli_fname == nullptr ||
        ::dlopen(info.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_GLOBAL) == nullptr) {
      throw std::runtime_error("cannot make libOSMesa's symbols global for MuJoCo");
    }
    return true;
  }();
  (void)done;
}

class OsMesaRenderer final : public FrameRenderer {
 public:
  OsMesaRenderer(const mjModel* model, const sim::RenderOptions& options,
                 const std::vector<std::string>& camera_names)
      : renderer_(model, options, camera_names) {}
  void render(mjData* data, std::vector<sim::CameraImage>& frames) override {
    renderer_.render(data, frames);
  }
  void renderRegions(mjData* data, const std::vector<sim::PixelRect>& regions,
                     std::vector<sim::CameraImage>& frames) override {
    renderer_.renderRegions(data, regions, frames);
  }
  int numCameras() const override { return renderer_.numCameras(); }
  const std::vector<int>& cameraIds() const override { return renderer_.cameraIds(); }
  bool rebind(const mjModel* model) override { return renderer_.rebind(model); }

 private:
  sim::Renderer renderer_;
};

class OpenCvVideo final : public VideoFile {
 public:
  OpenCvVideo(const std::string& path, double fps, cv::Size size)
      : writer_(path, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, size) {
    if (!writer_.isOpened()) throw std::runtime_error("cannot write the video " + path);
  }
  ~OpenCvVideo() override { writer_.release(); }
  void write(const cv::Mat& bgr) override { writer_.write(bgr); }

 private:
  cv::VideoWriter writer_;
};

class OsMesaOpenCvMedia final : public Media {
 public:
  std::unique_ptr<FrameRenderer> makeRenderer(
      const mjModel* model, const sim::RenderOptions& options,
      const std::vector<std::string>& camera_names) const override {
    makeOsMesaGlobal();
    return std::make_unique<OsMesaRenderer>(model, options, camera_names);
  }
  std::unique_ptr<VideoFile> openVideo(const std::string& path, double fps,
                                       cv::Size size) const override {
    return std::make_unique<OpenCvVideo>(path, fps, size);
  }
  void writePng(const std::string& path, const cv::Mat& bgr) const override {
    if (!cv::imwrite(path, bgr)) throw std::runtime_error("cannot write " + path);
  }
};

}  // namespace
}  // namespace ttlab::experiments

extern "C" const void* ttlab_module_ttlab_media_module() {
  static const ttlab::experiments::OsMesaOpenCvMedia media;
  return &media;
}
