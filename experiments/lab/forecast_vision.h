// Geometric vision for the forecasting and tracking experiments: what the vision pipeline reports
// for a ball at p_W, and the true flights of a `ttlab record` dataset.
//
// GeometricVision per frame: the rig's detections (vision/detection_sim.h: pinhole projection,
// Gaussian pixel noise, each report replaced by a uniformly random pixel with outlier_prob), each
// report then lost with miss_prob (a detector that saw nothing), and consensus triangulation
// (vision/consensus.h; robust by default, with the play-volume gate). The result is one position
// or none (NaN) — gross outliers included, as consensus reports them.
// Rig: empty `rig_path` = the world's generated 4-camera ceiling rig (sim/camera_rig.h defaults,
// i.e. models/cameras.xml) through its exact projection matrices; otherwise a rig YAML
// (vision/rig_yaml.h, e.g. what `ttlab rig --cameras 4` writes).
// Units: metres, pixels; world frame W.
#pragma once

#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "experiments/lab/forecast_data.h"
#include "experiments/harness/params.h"
#include "vision/consensus.h"
#include "vision/detection_sim.h"

namespace ttlab::experiments {

struct GeometricVisionConfig {
  double pixel_noise_px = 1.3;
  double detection_outlier_prob = 0.05;
  double detection_miss_prob = 0.05;
  double epsilon_px = 4.0;
  vision::ConsensusMethod consensus = vision::ConsensusMethod::kRobust;
  Eigen::AlignedBox3d gate_W = vision::kTablePlayVolume_W;
  std::string rig_path;
};

// Keys pixel_noise_px, detection_outlier_prob, detection_miss_prob, epsilon_px, consensus,
// gate_m{min, max}, rig (all optional; defaults above). The old keys noise_px, outlier_prob,
// miss_prob and method are refused with the new key's name.
GeometricVisionConfig readGeometricVisionConfig(const Params& p);

class GeometricVision {
 public:
  explicit GeometricVision(const GeometricVisionConfig& config);
  // Consensus position for a ball at p_W, NaN if consensus found none. Thread-safe (per-thread
  // buffers); draws only from `rng`.
  Eigen::Vector3d observe(const Eigen::Vector3d& p_W, std::mt19937_64& rng) const;
  const vision::CameraRig& rig() const { return rig_; }

 private:
  GeometricVisionConfig config_;
  vision::CameraRig rig_;
  std::unique_ptr<vision::ConsensusModel> model_;
  vision::ConsensusOptions options_;
};

// True positions per trajectory from DATASET/trajectories.csv of `ttlab record` (frames in order;
// the frames from the first with z < floor_z_m on are cut: the ball has reached the floor).
// `net_hit` (may be null) receives per trajectory whether its kept frames touched the net (the
// file's net_hit column, then required). Throws std::runtime_error naming the file and line on a
// malformed file, one without trajectories, or one whose trajectory ids skip a number. A
// trajectory that starts below the floor is kept with no frames.
std::vector<std::vector<Eigen::Vector3d>> readRecordedFlights(const std::string& dataset_dir,
                                                              double floor_z_m,
                                                              std::vector<char>* net_hit = nullptr);

// Flights [first, first + count) of `flights` (each capped at max_steps frames) as a forecasting
// data set: truth = the recorded positions, observed = what `vision` reports for them; flight i
// draws from makeRng(seed, {i}), so the result does not depend on which others are taken.
FlightDataSet observeFlights(const std::vector<std::vector<Eigen::Vector3d>>& flights, int first,
                             int count, int max_steps, const GeometricVision& vision,
                             std::uint64_t seed);

}  // namespace ttlab::experiments
