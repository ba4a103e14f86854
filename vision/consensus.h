// Consensus triangulation: one 3D ball position from per-camera detections that may be outliers
// (thesis section 3.2.2, Algorithm 7), and our hardened variant.
//
// kAlg7 is the thesis's algorithm: every pair of observations proposes a candidate (two-view
// linear triangulation); a camera supports a candidate if its reprojection error is < epsilon
// pixels; the candidate with the most support wins (ties: lower sum of squared errors of the
// supporters), and the point is re-triangulated (DLT + Gauss-Newton) from its supporters. Fewer
// than two supporters is a failure: `found` is false (normal output, not an exception).
//
// kRobust adds (each part can be switched off; README measures them one by one: the workspace
// gate does nearly all the work, cheirality matters only without it):
//   - cheirality: a candidate must lie in front of both cameras that proposed it, and a camera
//     supports a candidate only if the candidate is in front of it;
//   - workspace gating: candidates and the final point outside `workspace_W` are rejected;
//   - re-verification: after re-triangulating, the support set is recomputed against the refined
//     point and the point re-triangulated until the set stops changing (at most 3 rounds).
//
// Cost: c observations give c(c-1)/2 candidates, each checked against all c cameras: O(c^3)
// projections, the dominant cost. They run over a structure-of-arrays copy of the observed
// cameras' P (4 at a time), stop early once a candidate can no longer beat the best, and need no
// square roots (squared errors). ConsensusModel is immutable and shared; ConsensusWorkspace is
// per thread and holds every buffer, so a call allocates nothing once the workspace has seen a
// frame of that size (it grows, once, for a larger frame).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vision/camera.h"
#include "vision/triangulation.h"

namespace ttlab::vision {

enum class ConsensusMethod { kAlg7, kRobust };

// "alg7" / "robust"; throws std::invalid_argument on anything else.
ConsensusMethod parseConsensusMethod(const std::string& name);
const char* consensusMethodName(ConsensusMethod method);

struct Observation {
  int camera = 0;   // index into the rig
  double u_px = 0.0;
  double v_px = 0.0;
};

// The play volume of the ttlab world (m, world frame of models/README.md): above the table top
// (z = 0.76 m), over the 2.74 m x 1.525 m table plus margins for the robots' reach. The robust
// consensus's gate in the vision experiments.
inline const Eigen::AlignedBox3d kTablePlayVolume_W{Eigen::Vector3d(-1.0, -2.4, 0.76),
                                                    Eigen::Vector3d(1.0, 2.4, 2.0)};

struct ConsensusOptions {
  ConsensusMethod method = ConsensusMethod::kAlg7;
  double epsilon_px = 4.0;  // support threshold on reprojection error
  // kRobust only: the volume a ball can be in (m, world frame). Default: unbounded.
  Eigen::AlignedBox3d workspace_W{
      Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity()),
      Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity())};
  // kRobust only: switch its parts off one at a time (ablations in README).
  bool cheirality = true;
  bool workspace_gate = true;
  bool reverify = true;
};

struct ConsensusResult {
  bool found = false;
  Eigen::Vector3d p_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  int support = 0;          // supporters of the final point (0 when not found)
  double reproj_px = std::numeric_limits<double>::quiet_NaN();  // RMS error over supporters
  std::vector<int> inliers;  // indices into the observations; capacity kept across calls
};

class ConsensusModel {
 public:
  explicit ConsensusModel(const CameraRig& rig);
  int cameraCount() const { return static_cast<int>(P_.size()); }
  const Matrix34d& P(int camera) const { return P_[camera]; }

 private:
  std::vector<Matrix34d> P_;
};

class ConsensusWorkspace {
 public:
  explicit ConsensusWorkspace(int max_observations = 64);
  void reserve(int max_observations);

 private:
  friend void consensusTriangulate(const ConsensusModel&, std::span<const Observation>,
                                   const ConsensusOptions&, ConsensusWorkspace*,
                                   ConsensusResult*);
  int capacity_ = 0;
  std::vector<double> soa_;  // 14 arrays (12 P entries, u, v), each padded to a multiple of 4
  int stride_ = 0;
  std::vector<Eigen::Matrix<double, 2, 4>> rows_;  // normalised DLT rows per observation
  std::vector<Matrix34d> P_fit_;
  std::vector<Eigen::Vector2d> uv_fit_;
  std::vector<int> support_;
};

// Observations: camera indices must be valid and pixels finite (checked, std::invalid_argument).
// An observation list with one camera twice is allowed; such a pair proposes no candidate.
void consensusTriangulate(const ConsensusModel& model, std::span<const Observation> observations,
                          const ConsensusOptions& options, ConsensusWorkspace* workspace,
                          ConsensusResult* result);

}  // namespace ttlab::vision
