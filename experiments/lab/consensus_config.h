// The config and result columns that the consensus experiments share (experiments/runners/
// vision_consensus*.cc): points and boxes in metres (world frame W), the camera rig of a cell, the
// consensus options, and table 3.1's result columns.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "experiments/harness/experiment.h"
#include "experiments/harness/params.h"
#include "vision/camera.h"
#include "vision/consensus.h"
#include "vision/detection_sim.h"

namespace ttlab::experiments {

// `key: [x, y, z]` in metres; `fallback` when absent.
Eigen::Vector3d readVector3(const Params& p, std::string_view key, const Eigen::Vector3d& fallback);

// `key: {min: [x, y, z], max: [x, y, z]}` in metres, min < max in every axis; each side falls
// back to `fallback`'s.
Eigen::AlignedBox3d readBox(const Params& p, std::string_view key,
                            const Eigen::AlignedBox3d& fallback);

// The rig of a cell, `rig.source`:
//   world: the world's generated ceiling rig with `cameras` cameras (sim/camera_rig.h, the rigs
//          `ttlab rig --cameras N` writes), converted through its exact projection matrices;
//   ring:  `cameras` on a circle of radius_m at height_m aimed at target_m, fovy_deg;
//   file:  a rig YAML (vision/rig_yaml.h); "{cameras}" in the path becomes the camera count.
struct RigSpec {
  int cameras = 4;
  std::string source = "world";
  std::string file;
  double radius_m = 2.5;
  double height_m = 3.0;
  Eigen::Vector3d target_W{0.0, -1.35, 1.15};
  double fovy_deg = 45.0;
  int width_px = 640;
  int height_px = 480;

  RigSpec(const Params& p, int camera_count);
  vision::CameraRig build() const;
};

// Robot A's reach in front of its base (models/: base at y = -1.92 m, racket at z ~ 1.04 m).
extern const Eigen::AlignedBox3d kRobotWorkspace_W;

// epsilon_px, gate_m and the robust method's parts (`robust: {cheirality, workspace_gate,
// reverify}`); the method itself is left to the caller.
vision::ConsensusOptions readConsensusOptions(const Params& p);

// The thesis's table 3.1 columns first (error over reported positions, its median, gross-error
// rate among reported positions, failure rate), then intervals and diagnostics. One entry per
// trial in each vector; NaN error/gross = no position reported in that trial.
void addConsensusAccuracyColumns(const std::vector<double>& error_cm_all,
                                 const std::vector<double>& gross_all,
                                 const std::vector<double>& failure, const std::vector<double>& few,
                                 const std::vector<double>& visible, ResultRow* row);

// A cell of simulated detections and one consensus method: keys cameras, rig, pixel_noise_px,
// detection_outlier_prob, consensus, epsilon_px, gate_m, robust and workspace_m (the ball's
// region); the old key names are refused. build() makes the rig and its model (prepare() time).
struct SimulatedConsensusCell {
  SimulatedConsensusCell(const Params& p, double default_outlier_prob);
  void build();

  RigSpec rig_spec;
  vision::ConsensusOptions options;
  vision::DetectionSimOptions sim;
  Eigen::AlignedBox3d workspace_W;
  vision::CameraRig rig;
  std::unique_ptr<vision::ConsensusModel> model;
};

}  // namespace ttlab::experiments
