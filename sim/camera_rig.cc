#include "sim/camera_rig.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/check.h"

namespace ttlab::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

void checkImageSize(const char* where, double fovy_deg, int width_px, int height_px) {
  TTLAB_CHECK(width_px > 0 && height_px > 0, where, "image size is ", width_px, "x", height_px,
              ", expected positive");
  TTLAB_CHECK(fovy_deg > 0.0 && fovy_deg < 180.0, where, "fovy is ", fovy_deg,
              " deg, expected in (0, 180)");
}

std::string formatVector(const double* values, int n) {
  std::string out;
  char buffer[32];
  for (int i = 0; i < n; ++i) {
    // Adding +0.0 turns -0 into 0, which reads better and compiles the same. 15 significant
    // digits (DBL_DIG) keep the pose to ~1e-15 relative while hiding the last-bit differences
    // between builds with and without FMA, so the committed models/cameras.xml matches every build.
    std::snprintf(buffer, sizeof(buffer), "%.15g", values[i] + 0.0);
    if (i > 0) out += ' ';
    out += buffer;
  }
  return out;
}

}  // namespace

Eigen::Matrix3d intrinsicMatrix(double fovy_deg, int width_px, int height_px) {
  checkImageSize("intrinsicMatrix", fovy_deg, width_px, height_px);
  const double focal_px = 0.5 * height_px / std::tan(0.5 * fovy_deg * kPi / 180.0);
  Eigen::Matrix3d K;
  K << focal_px, 0.0, 0.5 * (width_px - 1), 0.0, focal_px, 0.5 * (height_px - 1), 0.0, 0.0, 1.0;
  return K;
}

Eigen::Matrix3d rotationVisionFromCamera() {
  return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
}

ProjectionMatrix projectionMatrix(const CameraModel& camera) {
  const Eigen::Matrix3d R_VW = rotationVisionFromCamera() * camera.R_WC.transpose();
  const Eigen::Vector3d p_VW = -R_VW * camera.p_WC;
  ProjectionMatrix extrinsics;
  extrinsics << R_VW, p_VW;
  return intrinsicMatrix(camera.fovy_deg, camera.width_px, camera.height_px) * extrinsics;
}

Eigen::Vector2d projectPoint(const CameraModel& camera, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d homogeneous = projectionMatrix(camera) * p_W.homogeneous();
  TTLAB_CHECK(homogeneous.z() > 0.0, "projectPoint",
              "point is behind camera '", camera.name, "' (depth ", homogeneous.z(), " m)");
  return homogeneous.hnormalized();
}

CameraModel cameraFromModel(const mjModel& model, const mjData& data, int camera_id, int width_px,
                            int height_px) {
  TTLAB_CHECK(camera_id >= 0 && camera_id < model.ncam, "cameraFromModel", "camera id ", camera_id,
              " out of range [0, ", model.ncam, ")");
  CameraModel camera;
  const char* name = mj_id2name(&model, mjOBJ_CAMERA, camera_id);
  camera.name = name ? name : "";
  for (int i = 0; i < 3; ++i) {
    camera.p_WC[i] = data.cam_xpos[3 * camera_id + i];
    for (int j = 0; j < 3; ++j) camera.R_WC(i, j) = data.cam_xmat[9 * camera_id + 3 * i + j];
  }
  camera.fovy_deg = model.cam_fovy[camera_id];
  camera.width_px = width_px;
  camera.height_px = height_px;
  checkImageSize("cameraFromModel", camera.fovy_deg, width_px, height_px);
  return camera;
}

std::vector<CameraModel> camerasFromModel(const mjModel& model, const mjData& data, int width_px,
                                          int height_px) {
  std::vector<CameraModel> cameras;
  cameras.reserve(model.ncam);
  for (int id = 0; id < model.ncam; ++id) {
    cameras.push_back(cameraFromModel(model, data, id, width_px, height_px));
  }
  return cameras;
}

std::vector<CameraModel> makeCeilingRig(const CeilingRigOptions& options) {
  TTLAB_CHECK(options.num_cameras >= 1, "makeCeilingRig", "num_cameras is ", options.num_cameras,
              ", expected >= 1");
  TTLAB_CHECK(options.semi_axis_x_m > 0.0 && options.semi_axis_y_m > 0.0, "makeCeilingRig",
              "ellipse semi-axes are ", options.semi_axis_x_m, " and ", options.semi_axis_y_m,
              " m, expected positive");
  TTLAB_CHECK(options.ceiling_height_m > options.p_WAim.z(), "makeCeilingRig", "ceiling height ",
              options.ceiling_height_m, " m is not above the aim point (z ", options.p_WAim.z(),
              " m)");
  checkImageSize("makeCeilingRig", options.fovy_deg, options.width_px, options.height_px);

  std::vector<CameraModel> cameras;
  cameras.reserve(options.num_cameras);
  for (int i = 0; i < options.num_cameras; ++i) {
    const double angle = options.first_angle_rad + 2.0 * kPi * i / options.num_cameras;
    CameraModel camera;
    camera.name = options.name_prefix + std::to_string(i);
    camera.p_WC = Eigen::Vector3d(options.p_WAim.x() + options.semi_axis_x_m * std::cos(angle),
                                  options.p_WAim.y() + options.semi_axis_y_m * std::sin(angle),
                                  options.ceiling_height_m);
    // The camera looks along -z_C. Its x axis (image right) is horizontal, and y = z x x makes the
    // frame right-handed; the forward axis is never vertical because the ellipse has no centre point.
    const Eigen::Vector3d forward_W = (options.p_WAim - camera.p_WC).normalized();
    const Eigen::Vector3d x_W = forward_W.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d z_W = -forward_W;
    const Eigen::Vector3d y_W = z_W.cross(x_W);
    camera.R_WC.col(0) = x_W;
    camera.R_WC.col(1) = y_W;
    camera.R_WC.col(2) = z_W;
    camera.fovy_deg = options.fovy_deg;
    camera.width_px = options.width_px;
    camera.height_px = options.height_px;
    cameras.push_back(camera);
  }
  return cameras;
}

std::string rigToMjcf(const std::vector<CameraModel>& cameras) {
  std::ostringstream out;
  out << "<!-- Generated by ttlab::sim::rigToMjcf (sim/camera_rig.h): " << cameras.size()
      << " ceiling cameras";
  if (!cameras.empty()) {
    out << ", rendered at " << cameras.front().width_px << "x" << cameras.front().height_px
        << " px (MJCF has no image size)";
  }
  out << ".\n     MuJoCo cameras look along -z with +y up; xyaxes are the image's right and up"
         " directions in the world frame. -->\n";
  out << "<mujoco model=\"ttlab cameras\">\n  <worldbody>\n";
  for (const CameraModel& camera : cameras) {
    TTLAB_CHECK(!camera.name.empty(), "rigToMjcf", "a camera has no name");
    double xyaxes[6];
    for (int i = 0; i < 3; ++i) {
      xyaxes[i] = camera.R_WC(i, 0);
      xyaxes[3 + i] = camera.R_WC(i, 1);
    }
    char fovy[32];
    std::snprintf(fovy, sizeof(fovy), "%.17g", camera.fovy_deg);
    out << "    <camera name=\"" << camera.name << "\" mode=\"fixed\" pos=\""
        << formatVector(camera.p_WC.data(), 3) << "\" xyaxes=\"" << formatVector(xyaxes, 6)
        << "\" fovy=\"" << fovy << "\"/>\n";
  }
  out << "  </worldbody>\n</mujoco>\n";
  return out.str();
}

}  // namespace ttlab::sim
