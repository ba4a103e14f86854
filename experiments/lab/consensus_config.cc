#include "experiments/lab/consensus_config.h"

#include <cmath>
#include <stdexcept>

#include "experiments/harness/renamed_keys.h"
#include "experiments/harness/stats.h"
#include "sim/camera_rig.h"
#include "vision/rig_yaml.h"

namespace ttlab::experiments {

using vision::CameraRig;

Eigen::Vector3d readVector3(const Params& p, std::string_view key,
                            const Eigen::Vector3d& fallback) {
  const std::vector<double> v =
      p.numbers(key, std::vector<double>{fallback.x(), fallback.y(), fallback.z()});
  if (v.size() != 3) p.fail(key, "expected a list of 3 numbers [x, y, z] in metres");
  return {v[0], v[1], v[2]};
}

Eigen::AlignedBox3d readBox(const Params& p, std::string_view key,
                            const Eigen::AlignedBox3d& fallback) {
  const Params s = p.section(key);
  const Eigen::AlignedBox3d b(readVector3(s, "min", fallback.min()),
                              readVector3(s, "max", fallback.max()));
  if (b.isEmpty() || (b.max() - b.min()).minCoeff() <= 0.0) {
    p.fail(key, "expected min < max in every axis");
  }
  return b;
}

RigSpec::RigSpec(const Params& p, int camera_count) : cameras(camera_count) {
  const Params r = p.section("rig");
  source = r.choice("source", {"world", "ring", "file"}, "world");
  file = r.has("file") ? r.path("file") : "";
  if (source == "file" && file.empty()) p.fail("rig", "source: file needs rig.file");
  radius_m = r.number("radius_m", radius_m, 0.1, 100.0);
  height_m = r.number("height_m", height_m, -100.0, 100.0);
  target_W = readVector3(r, "target_m", target_W);
  fovy_deg = r.number("fovy_deg", fovy_deg, 1.0, 179.0);
  width_px = static_cast<int>(r.integer("width_px", width_px, 1, 100000));
  height_px = static_cast<int>(r.integer("height_px", height_px, 1, 100000));
}

CameraRig RigSpec::build() const {
  if (source == "world") {
    sim::CeilingRigOptions options;
    options.num_cameras = cameras;
    CameraRig rig;
    for (const sim::CameraModel& cam : sim::makeCeilingRig(options)) {
      rig.cameras.push_back(vision::cameraFromProjection(
          cam.name, sim::projectionMatrix(cam), cam.width_px, cam.height_px));
    }
    return rig;
  }
  if (source == "file") {
    std::string path = file;
    if (const auto at = path.find("{cameras}"); at != std::string::npos) {
      path.replace(at, 9, std::to_string(cameras));
    }
    CameraRig rig = vision::readRigYaml(path);
    if (static_cast<int>(rig.cameras.size()) != cameras) {
      throw std::runtime_error(path + ": has " + std::to_string(rig.cameras.size()) +
                               " cameras, the cell asks for " + std::to_string(cameras));
    }
    return rig;
  }
  return vision::makeCeilingRing(
      cameras, Eigen::Vector3d::Zero(), radius_m, height_m, target_W,
      vision::Intrinsics::fromFovy(fovy_deg * M_PI / 180.0, width_px, height_px));
}

const Eigen::AlignedBox3d kRobotWorkspace_W(Eigen::Vector3d(-0.7, -1.8, 0.85),
                                            Eigen::Vector3d(0.7, -0.9, 1.5));

vision::ConsensusOptions readConsensusOptions(const Params& p) {
  vision::ConsensusOptions options;
  options.epsilon_px = p.number("epsilon_px", 4.0, 1e-6);
  options.workspace_W = readBox(p, "gate_m", vision::kTablePlayVolume_W);
  const Params parts = p.section("robust");
  options.cheirality = parts.boolean("cheirality", true);
  options.workspace_gate = parts.boolean("workspace_gate", true);
  options.reverify = parts.boolean("reverify", true);
  return options;
}

void addConsensusAccuracyColumns(const std::vector<double>& error_cm_all,
                                 const std::vector<double>& gross_all,
                                 const std::vector<double>& failure, const std::vector<double>& few,
                                 const std::vector<double>& visible, ResultRow* row) {
  std::vector<double> error, gross;
  for (double e : error_cm_all) {
    if (std::isfinite(e)) error.push_back(e);
  }
  for (double g : gross_all) {
    if (std::isfinite(g)) gross.push_back(g);
  }
  const double nan = std::nan("");
  auto rate = [](const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
  };
  auto wilson = [](const std::vector<double>& v) {
    std::int64_t s = 0;
    for (double x : v) s += x == 1.0;
    return v.empty() ? Interval{std::nan(""), std::nan("")}
                     : wilsonInterval(s, static_cast<std::int64_t>(v.size()));
  };
  row->add("error_cm", error.empty() ? nan : mean(error));
  row->add("error_std_cm", error.size() >= 2 ? stddev(error) : nan);
  row->add("error_median_cm", error.empty() ? nan : median(error));
  row->add("gross_error_rate", rate(gross));
  row->add("failure_rate", rate(failure));
  const Interval e = error.empty() ? Interval{nan, nan} : meanInterval(error);
  row->add("error_cm_ci95_lo", e.lo);
  row->add("error_cm_ci95_hi", e.hi);
  const Interval g = wilson(gross);
  row->add("gross_error_rate_ci95_lo", g.lo);
  row->add("gross_error_rate_ci95_hi", g.hi);
  const Interval f = wilson(failure);
  row->add("failure_rate_ci95_lo", f.lo);
  row->add("failure_rate_ci95_hi", f.hi);
  row->add("fewer_than_two_inliers_rate", rate(few));
  row->add("visible_cameras", mean(visible));
}

SimulatedConsensusCell::SimulatedConsensusCell(const Params& p, double default_outlier_prob)
    : rig_spec(p, static_cast<int>(p.integer("cameras", 4, 2, 1000))) {
  refuseRenamedKeys(p, kRenamedVisionKeys);
  options = readConsensusOptions(p);
  options.method = vision::parseConsensusMethod(p.choice("consensus", {"alg7", "robust"}));
  sim.pixel_noise_px = p.number("pixel_noise_px", 1.3, 0.0);
  sim.detection_outlier_prob =
      p.number("detection_outlier_prob", default_outlier_prob, 0.0, 1.0);
  workspace_W = readBox(p, "workspace_m", kRobotWorkspace_W);
}

void SimulatedConsensusCell::build() {
  rig = rig_spec.build();
  model = std::make_unique<vision::ConsensusModel>(rig);
}

}  // namespace ttlab::experiments
