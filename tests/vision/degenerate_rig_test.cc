// Degenerate camera rigs, end to end through the rig file and consensus triangulation: a rig of
// one camera, coincident cameras, cameras whose centres are collinear with the ball, and a ball
// behind the cameras. Each either finds no position (`found` false, the normal "no position"
// output) or a finite one; never NaN coordinates with found set, never an exception.
#include <gtest/gtest.h>

#include <cmath>

#include "vision/consensus.h"
#include "vision/rig_yaml.h"

namespace ttlab::vision {
namespace {

const Intrinsics kIntrinsics = Intrinsics::fromFovy(0.9, 640, 480);

Camera cameraAt(const std::string& name, const Eigen::Vector3d& p_WC,
                const Eigen::Vector3d& target_W) {
  return Camera(name, kIntrinsics, lookAt(p_WC, target_W, Eigen::Vector3d::UnitY()));
}

// The rig through its file format (so that the parser sees it too), then every camera that has
// the ball in front of it observes the ball's exact pixel.
ConsensusResult triangulateBall(const CameraRig& rig_in, const Eigen::Vector3d& p_W,
                                ConsensusMethod method) {
  const CameraRig rig = rigFromYaml(rigToYaml(rig_in), "rig.yaml");
  std::vector<Observation> obs;
  for (int i = 0; i < static_cast<int>(rig.cameras.size()); ++i) {
    const Camera& cam = rig.cameras[i];
    // A ball behind a camera still gets a pixel from P (a detector would not see it at all);
    // this is the hostile case for the pair candidates.
    const Eigen::Vector3d h = cam.P() * p_W.homogeneous();
    if (std::abs(h.z()) < 1e-12) continue;
    obs.push_back({i, h.x() / h.z(), h.y() / h.z()});
  }
  const ConsensusModel model(rig);
  ConsensusWorkspace workspace;
  ConsensusOptions options;
  options.method = method;
  ConsensusResult result;
  consensusTriangulate(model, obs, options, &workspace, &result);
  if (result.found) {
    EXPECT_TRUE(result.p_W.allFinite());
    EXPECT_TRUE(std::isfinite(result.reproj_px));
    EXPECT_GE(result.support, 2);
  } else {
    EXPECT_EQ(result.support, 0);
  }
  return result;
}

TEST(DegenerateRigTest, OneCameraFindsNoPosition) {
  CameraRig rig;
  rig.cameras.push_back(cameraAt("only", {0, 0, 3}, {0, 0, 0}));
  for (ConsensusMethod m : {ConsensusMethod::kAlg7, ConsensusMethod::kRobust}) {
    EXPECT_FALSE(triangulateBall(rig, {0.1, 0.1, 0.5}, m).found);
  }
}

TEST(DegenerateRigTest, CoincidentCamerasFindNoPositionOrAFiniteOne) {
  CameraRig rig;
  rig.cameras.push_back(cameraAt("a", {0, 0, 3}, {0, 0, 0}));
  rig.cameras.push_back(cameraAt("b", {0, 0, 3}, {0, 0, 0}));
  for (ConsensusMethod m : {ConsensusMethod::kAlg7, ConsensusMethod::kRobust}) {
    triangulateBall(rig, {0.1, 0.1, 0.5}, m);
  }
}

TEST(DegenerateRigTest, BallOnTheLineOfCollinearCameraCentres) {
  CameraRig rig;
  rig.cameras.push_back(cameraAt("a", {0, 0, 3}, {0, 0, 0}));
  rig.cameras.push_back(cameraAt("b", {0, 0, 4}, {0, 0, 0}));
  rig.cameras.push_back(cameraAt("c", {0, 0, 5}, {0, 0, 0}));
  for (ConsensusMethod m : {ConsensusMethod::kAlg7, ConsensusMethod::kRobust}) {
    triangulateBall(rig, {0, 0, 0.5}, m);  // every ray is the same line: depth is unobservable
  }
}

TEST(DegenerateRigTest, ABallBehindTheCamerasIsNotFoundByTheRobustMethod) {
  CameraRig rig;
  rig.cameras.push_back(cameraAt("a", {-1, 0, 3}, {0, 0, 0}));
  rig.cameras.push_back(cameraAt("b", {1, 0, 3}, {0, 0, 0}));
  rig.cameras.push_back(cameraAt("c", {0, 1, 3}, {0, 0, 0}));
  const Eigen::Vector3d behind(0, 0, 6);
  // The thesis's Algorithm 7 has no cheirality test: it may accept the mirrored solution, but
  // finitely. The robust variant's cheirality check refuses it.
  triangulateBall(rig, behind, ConsensusMethod::kAlg7);
  EXPECT_FALSE(triangulateBall(rig, behind, ConsensusMethod::kRobust).found);
}

TEST(DegenerateRigTest, ProjectionOnlyCamerasThatCannotBeCamerasAreRefused) {
  auto error = [](const std::string& P) {
    try {
      rigFromYaml("cameras:\n  - name: c\n    image_size_px: [640, 480]\n    P: " + P + "\n",
                  "rig.yaml");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("[[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]]").find("rig.yaml: camera 'c': "),
            std::string::npos);
  EXPECT_NE(error("[[1, 0, 0, 0], [0, 1, 0, 0], [1, 1, 0, 0]]").find("singular"),
            std::string::npos);
  EXPECT_NE(error("[[.nan, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]").find("finite"),
            std::string::npos);
}

TEST(DegenerateRigTest, HugeNumbersAndAZeroProjectionBesideAPoseAreRefused) {
  const std::string pose =
      "    intrinsics: {fx_px: 400, fy_px: 400, cx_px: 320, cy_px: 240}\n"
      "    X_WC: {p_WC_m: [0, 0, 3], R_WC: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}\n";
  auto error = [&](const std::string& size, const std::string& extra) {
    try {
      rigFromYaml("cameras:\n  - name: c\n    image_size_px: " + size + "\n" + pose + extra,
                  "rig.yaml");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("[640, 480]", ""), "no error");
  EXPECT_NE(error("[2e6, 480]", "").find("image_size_px: expected two integers in [1, 1000000]"),
            std::string::npos);
  EXPECT_NE(error("[640, 480]", "    P: [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]]\n")
                .find("P: disagrees with intrinsics and X_WC"),
            std::string::npos);
  const std::string huge = "cameras:\n  - name: c\n    image_size_px: [640, 480]\n" +
                           std::string("    intrinsics: {fx_px: 1e300, fy_px: 400, cx_px: 320, "
                                       "cy_px: 240}\n") +
                           pose.substr(pose.find("    X_WC"));
  try {
    rigFromYaml(huge, "rig.yaml");
    ADD_FAILURE() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("intrinsics.fx_px: expected a finite number of magnitude"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ttlab::vision
