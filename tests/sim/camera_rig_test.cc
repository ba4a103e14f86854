// Tests for sim/camera_rig.h.
#include "sim/camera_rig.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "sim/world.h"

namespace ttlab::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<std::string>* g_warnings = nullptr;

void recordWarning(const char* message) {
  if (g_warnings) g_warnings->push_back(message);
}

class CameraRigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    g_warnings = &warnings_;
    mju_user_warning = recordWarning;
    dir_ = std::filesystem::temp_directory_path() /
           ("ttlab_camera_rig_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::filesystem::remove_all(dir_);
    mju_user_warning = nullptr;
    g_warnings = nullptr;
    EXPECT_THAT(warnings_, ::testing::IsEmpty());
  }

  // Compiles a scene that includes `cameras_mjcf` the way models/scene.xml includes
  // models/cameras.xml, through a file on disk.
  mjModel* loadSceneWithCameras(const std::string& cameras_mjcf) {
    std::ofstream(dir_ / "cameras.xml") << cameras_mjcf;
    std::ofstream(dir_ / "scene.xml") << R"(
<mujoco model="rig test">
  <include file="cameras.xml"/>
  <worldbody>
    <geom name="table" type="box" pos="0 0 0.74" size="0.7625 1.37 0.02"/>
  </worldbody>
</mujoco>)";
    char error[1000] = "";
    mjModel* model = mj_loadXML((dir_ / "scene.xml").c_str(), nullptr, error, sizeof(error));
    EXPECT_NE(model, nullptr) << error;
    EXPECT_STREQ(error, "");
    return model;
  }

  std::vector<std::string> warnings_;
  std::filesystem::path dir_;
};

TEST(IntrinsicMatrixTest, MatchesMujocoVerticalFieldOfView) {
  const Eigen::Matrix3d K = intrinsicMatrix(50.0, 640, 480);
  // f = 240 / tan(25 deg) = 514.6814 px; exact to rounding.
  EXPECT_NEAR(K(0, 0), 240.0 / std::tan(25.0 * kPi / 180.0), 1e-12);
  EXPECT_DOUBLE_EQ(K(1, 1), K(0, 0));
  EXPECT_DOUBLE_EQ(K(0, 2), 319.5);
  EXPECT_DOUBLE_EQ(K(1, 2), 239.5);
  EXPECT_DOUBLE_EQ(K(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(K(2, 2), 1.0);
}

TEST(IntrinsicMatrixTest, RejectsBadSizes) {
  try {
    intrinsicMatrix(50.0, 0, 480);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "intrinsicMatrix: image size is 0x480, expected positive");
  }
  EXPECT_THROW(intrinsicMatrix(180.0, 640, 480), std::invalid_argument);
}

TEST(ProjectionMatrixTest, FollowsTheMujocoCameraFrame) {
  // A camera 3 m above the origin looking down (-z_C = -z_W) with image right = +x_W, image up = +y_W.
  CameraModel camera;
  camera.name = "down";
  camera.p_WC = Eigen::Vector3d(0.0, 0.0, 3.0);
  camera.R_WC = Eigen::Matrix3d::Identity();
  camera.fovy_deg = 60.0;
  const double focal_px = 240.0 / std::tan(30.0 * kPi / 180.0);

  const Eigen::Vector2d centre = projectPoint(camera, Eigen::Vector3d::Zero());
  EXPECT_NEAR(centre.x(), 319.5, 1e-9);
  EXPECT_NEAR(centre.y(), 239.5, 1e-9);
  // +x_W is image right; +y_W is image up, i.e. a smaller row index. 0.3 m at 3 m depth is 0.1 f.
  const Eigen::Vector2d right = projectPoint(camera, Eigen::Vector3d(0.3, 0.0, 0.0));
  EXPECT_NEAR(right.x(), 319.5 + 0.1 * focal_px, 1e-9);
  EXPECT_NEAR(right.y(), 239.5, 1e-9);
  const Eigen::Vector2d up = projectPoint(camera, Eigen::Vector3d(0.0, 0.3, 0.0));
  EXPECT_NEAR(up.x(), 319.5, 1e-9);
  EXPECT_NEAR(up.y(), 239.5 - 0.1 * focal_px, 1e-9);

  // The optical centre spans P's null space.
  const ProjectionMatrix P = projectionMatrix(camera);
  EXPECT_LT((P * camera.p_WC.homogeneous()).norm(), 1e-9);

  try {
    projectPoint(camera, Eigen::Vector3d(0.0, 0.0, 4.0));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_THAT(error.what(), ::testing::HasSubstr("projectPoint: point is behind camera 'down'"));
  }
}

TEST(CeilingRigTest, RejectsNoCameras) {
  CeilingRigOptions options;
  options.num_cameras = 0;
  try {
    makeCeilingRig(options);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "makeCeilingRig: num_cameras is 0, expected >= 1");
  }
}

TEST(CeilingRigTest, CamerasAreOrthonormalRightHandedAndAimed) {
  for (int n : {1, 4, 8, 15, 30}) {
    CeilingRigOptions options;
    options.num_cameras = n;
    const std::vector<CameraModel> rig = makeCeilingRig(options);
    ASSERT_EQ(static_cast<int>(rig.size()), n);
    for (const CameraModel& camera : rig) {
      EXPECT_LT((camera.R_WC.transpose() * camera.R_WC - Eigen::Matrix3d::Identity()).norm(), 1e-12);
      EXPECT_NEAR(camera.R_WC.determinant(), 1.0, 1e-12);
      EXPECT_NEAR(camera.p_WC.z(), options.ceiling_height_m, 1e-12);
      // Image x is horizontal, and the aim point projects to the principal point.
      EXPECT_NEAR(camera.R_WC(2, 0), 0.0, 1e-12);
      const Eigen::Vector2d aim = projectPoint(camera, options.p_WAim);
      EXPECT_NEAR(aim.x(), 319.5, 1e-9);
      EXPECT_NEAR(aim.y(), 239.5, 1e-9);
    }
  }
}

TEST_F(CameraRigTest, MujocoCompilesTheRigToTheSamePoses) {
  for (int n : {4, 8, 15, 30}) {
    CeilingRigOptions options;
    options.num_cameras = n;
    const std::vector<CameraModel> rig = makeCeilingRig(options);
    mjModel* model = loadSceneWithCameras(rigToMjcf(rig));
    ASSERT_NE(model, nullptr);
    mjData* data = mj_makeData(model);
    mj_forward(model, data);
    ASSERT_EQ(model->ncam, n);
    for (int i = 0; i < n; ++i) {
      const int id = mj_name2id(model, mjOBJ_CAMERA, rig[i].name.c_str());
      ASSERT_GE(id, 0) << rig[i].name;
      const CameraModel compiled = cameraFromModel(*model, *data, id, 640, 480);
      // MuJoCo normalizes xyaxes and stores a quaternion: pose agrees to double rounding.
      EXPECT_LT((compiled.p_WC - rig[i].p_WC).norm(), 1e-12) << rig[i].name;
      EXPECT_LT((compiled.R_WC - rig[i].R_WC).norm(), 1e-9) << rig[i].name;
      EXPECT_DOUBLE_EQ(compiled.fovy_deg, rig[i].fovy_deg);
      // Hence the projections agree to far below a pixel.
      EXPECT_LT((projectionMatrix(compiled) - projectionMatrix(rig[i])).norm() /
                    projectionMatrix(rig[i]).norm(),
                1e-9);
    }
    mj_deleteData(data);
    mj_deleteModel(model);
  }
}

TEST(CeilingRigTest, EveryCameraSeesTheTableAndTheFlightVolume) {
  // The ITTF table top (1.525 m along x, 2.74 m along y, at 0.76 m; models/table.xml) and the
  // volume the ball flies through, up to 0.6 m above it and 0.3 m past its ends, lie inside every
  // image with a 5 px margin.
  for (int n : {4, 8, 15, 30}) {
    CeilingRigOptions options;
    options.num_cameras = n;
    for (const CameraModel& camera : makeCeilingRig(options)) {
      for (double y : {-1.67, -1.37, 0.0, 1.37, 1.67}) {
        for (double x : {-0.7625, 0.7625}) {
          for (double z : {0.76, 1.36}) {
            const Eigen::Vector2d uv = projectPoint(camera, Eigen::Vector3d(x, y, z));
            EXPECT_GT(uv.x(), 5.0) << camera.name << " " << x << " " << y << " " << z;
            EXPECT_LT(uv.x(), 634.0) << camera.name << " " << x << " " << y << " " << z;
            EXPECT_GT(uv.y(), 5.0) << camera.name << " " << x << " " << y << " " << z;
            EXPECT_LT(uv.y(), 474.0) << camera.name << " " << x << " " << y << " " << z;
          }
        }
      }
    }
  }
}

TEST_F(CameraRigTest, TheWorldLoadsGeneratedRigsInPlaceOfItsCameras) {
  // The lab of models/scene.xml with its cameras.xml replaced through WorldConfig::cameras_mjcf:
  // it has exactly the rig's cameras, at the rig's poses, and compiles without warnings.
  for (int n : {8, 15, 30}) {
    CeilingRigOptions options;
    options.num_cameras = n;
    const std::vector<CameraModel> rig = makeCeilingRig(options);
    WorldConfig config;
    config.cameras_mjcf = rigToMjcf(rig);
    World world(config);
    world.resetHome();
    world.forward();
    ASSERT_EQ(world.model()->ncam, n);
    for (const CameraModel& camera : rig) {
      const int id = mj_name2id(world.model(), mjOBJ_CAMERA, camera.name.c_str());
      ASSERT_GE(id, 0) << camera.name;
      const CameraModel compiled = cameraFromModel(*world.model(), *world.data(), id, 640, 480);
      EXPECT_LT((compiled.p_WC - camera.p_WC).norm(), 1e-12) << camera.name;
      EXPECT_LT((compiled.R_WC - camera.R_WC).norm(), 1e-9) << camera.name;
    }
    EXPECT_EQ(world.warningCount(), 0);
  }
}

// The text with every number replaced by '#', and the numbers in order.
std::pair<std::string, std::vector<double>> splitNumbers(const std::string& text) {
  static const std::regex number(R"(-?[0-9]+(\.[0-9]+)?(e[-+]?[0-9]+)?)");
  std::pair<std::string, std::vector<double>> out;
  out.first = std::regex_replace(text, number, "#");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), number); it != std::sregex_iterator();
       ++it) {
    out.second.push_back(std::stod(it->str()));
  }
  return out;
}

TEST(CeilingRigTest, DefaultCamerasXmlIsTheGeneratedFourCameraRig) {
  // models/cameras.xml is the output of rigToMjcf(makeCeilingRig({})); regenerate it with
  // `ttlab rig --cameras 4 --out models` (rig.yaml there is not needed) if the defaults change.
  // The numbers are compared to 1e-12 (poses are O(1) m and unit vectors): builds with other
  // optimisation or FMA settings differ in the last printed digit, a changed rig by far more.
  std::ifstream file(defaultModelsDir() + "/cameras.xml");
  ASSERT_TRUE(file.good());
  std::stringstream text;
  text << file.rdbuf();
  const auto [committed_text, committed] = splitNumbers(text.str());
  const auto [generated_text, generated] = splitNumbers(rigToMjcf(makeCeilingRig(CeilingRigOptions{})));
  EXPECT_EQ(committed_text, generated_text);
  ASSERT_EQ(committed.size(), generated.size());
  for (std::size_t i = 0; i < committed.size(); ++i) {
    EXPECT_NEAR(committed[i], generated[i], 1e-12) << "number " << i;
  }
}

}  // namespace
}  // namespace ttlab::sim
