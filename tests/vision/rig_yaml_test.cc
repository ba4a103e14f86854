// Tests for vision/rig_yaml.h.
#include "vision/rig_yaml.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace ttlab::vision {
namespace {

CameraRig ring(int count) {
  return makeCeilingRing(count, {0, 0, 0}, 3.0, 3.0, {-1.0, 0.0, 1.0},
                         Intrinsics{410.5, 412.25, 321.0, 238.5, 640, 480});
}

std::string expectError(const std::string& text) {
  try {
    rigFromYaml(text, "rig.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

TEST(RigYamlTest, RoundTripThroughAFileKeepsEveryCamera) {
  const CameraRig rig = ring(5);
  const std::string path =
      (std::filesystem::temp_directory_path() / "ttlab_rig_yaml_test.yaml").string();
  std::ofstream(path, std::ios::binary) << rigToYaml(rig);
  const CameraRig back = readRigYaml(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.cameras.size(), rig.cameras.size());
  for (std::size_t i = 0; i < rig.cameras.size(); ++i) {
    const Camera& a = rig.cameras[i];
    const Camera& b = back.cameras[i];
    EXPECT_EQ(a.name(), b.name());
    EXPECT_EQ(a.intrinsics().width_px, b.intrinsics().width_px);
    EXPECT_EQ(a.intrinsics().height_px, b.intrinsics().height_px);
    // 17 significant digits round-trip doubles exactly; allow rounding of P's recomputation.
    EXPECT_LT((a.P() - b.P()).cwiseAbs().maxCoeff(), 1e-9 * a.P().norm());
    EXPECT_LT((a.X_WC().matrix() - b.X_WC().matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(RigYamlTest, ACameraGivenOnlyByPIsDecomposed) {
  const Camera cam = ring(3).cameras[1];
  // Any non-zero scale, even negative, is the same camera.
  const Matrix34d P = -2.5 * cam.P();
  const Camera back = cameraFromProjection("p", P, 640, 480);
  EXPECT_NEAR(back.intrinsics().fx_px, cam.intrinsics().fx_px, 1e-8);
  EXPECT_NEAR(back.intrinsics().fy_px, cam.intrinsics().fy_px, 1e-8);
  EXPECT_NEAR(back.intrinsics().cx_px, cam.intrinsics().cx_px, 1e-8);
  EXPECT_NEAR(back.intrinsics().cy_px, cam.intrinsics().cy_px, 1e-8);
  // Decomposition is a QR of a well-conditioned 3x3: 1e-10 m / rad.
  EXPECT_LT((back.X_WC().matrix() - cam.X_WC().matrix()).cwiseAbs().maxCoeff(), 1e-10);

  std::string text = "cameras:\n  - name: p\n    image_size_px: [640, 480]\n    P: [";
  for (int r = 0; r < 3; ++r) {
    text += "[";
    for (int c = 0; c < 4; ++c) text += std::to_string(P(r, c)) + (c < 3 ? ", " : "");
    text += r < 2 ? "], " : "]";
  }
  text += "]\n";
  const CameraRig rig = rigFromYaml(text, "p.yaml");
  ASSERT_EQ(rig.cameras.size(), 1u);
  // std::to_string keeps 6 decimals, so the centre is only good to ~1e-5 m.
  EXPECT_LT((rig.cameras[0].centre_W() - cam.centre_W()).norm(), 1e-4);
}

TEST(RigYamlTest, BadFilesNameFileCameraAndField) {
  EXPECT_EQ(expectError("foo: 1\n"), "rig.yaml: cameras: expected a list of cameras");
  EXPECT_EQ(expectError("cameras:\n  - name: a\n    image_size_px: [640, 480]\n    lens: 3\n"),
            "rig.yaml: camera 'a': lens: unknown field (known: name, image_size_px, "
            "intrinsics, X_WC, P)");
  const std::string good = rigToYaml(ring(2));
  std::string renamed = good;
  renamed.replace(renamed.find("cam1"), 4, "cam0");
  EXPECT_EQ(expectError(renamed), "rig.yaml: camera 'cam0': name: duplicate camera name");
  std::string bad_fx = good;
  bad_fx.replace(bad_fx.find("fx_px: ") + 7, 1, "x");
  EXPECT_THAT(expectError(bad_fx),
              testing::StartsWith("rig.yaml: camera 'cam0': intrinsics.fx_px: expected a number"));
  std::string moved = good;
  // Change P's first entry only: P must agree with intrinsics + X_WC.
  const std::size_t p_at = moved.find("[", moved.find("    P:\n")) + 1;
  if (moved[p_at] == '-') {
    moved.erase(p_at, 1);
  } else {
    moved.insert(p_at, "-");
  }
  EXPECT_EQ(expectError(moved), "rig.yaml: camera 'cam0': P: disagrees with intrinsics and X_WC");
}

TEST(RigYamlTest, MissingFileIsAClearError) {
  EXPECT_THROW(readRigYaml("/nonexistent/rig.yaml"), std::runtime_error);
}

}  // namespace
}  // namespace ttlab::vision
