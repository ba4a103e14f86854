// Pictures out of the MuJoCo world and into files: the OSMesa renderer (sim/renderer.h) and
// OpenCV's MP4 and PNG writers, behind an interface that the module ttlab_media_module implements
// (module_loader.h), so that only the commands that render or write pictures load OSMesa (with
// LLVM) and OpenCV's video and image-file libraries. Images are 8-bit BGR cv::Mat.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/renderer.h"

namespace ttlab::experiments {

// sim::Renderer's interface.
class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  virtual void render(mjData* data, std::vector<sim::CameraImage>& frames) = 0;
  virtual void renderRegions(mjData* data, const std::vector<sim::PixelRect>& regions,
                             std::vector<sim::CameraImage>& frames) = 0;
  virtual int numCameras() const = 0;
  virtual const std::vector<int>& cameraIds() const = 0;
  // sim::Renderer::rebind: true if it now draws `model` (the content it was made for).
  virtual bool rebind(const mjModel* model) = 0;
};

// An MP4 file (fourcc mp4v) being written; the destructor finishes it.
class VideoFile {
 public:
  virtual ~VideoFile() = default;
  virtual void write(const cv::Mat& bgr) = 0;
};

class Media {
 public:
  virtual ~Media() = default;
  // sim::Renderer(model, options, camera_names); its errors.
  virtual std::unique_ptr<FrameRenderer> makeRenderer(
      const mjModel* model, const sim::RenderOptions& options,
      const std::vector<std::string>& camera_names = {}) const = 0;
  // Throws std::runtime_error naming `path` if it cannot be opened.
  virtual std::unique_ptr<VideoFile> openVideo(const std::string& path, double fps,
                                               cv::Size size) const = 0;
  // Throws std::runtime_error naming `path` if it cannot be written.
  virtual void writePng(const std::string& path, const cv::Mat& bgr) const = 0;
};

// Loads the module on first use (std::runtime_error if it cannot be loaded).
const Media& media();

}  // namespace ttlab::experiments
