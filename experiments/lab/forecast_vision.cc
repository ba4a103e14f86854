#include "experiments/lab/forecast_vision.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "core/random.h"
#include "experiments/harness/renamed_keys.h"
#include "experiments/lab/consensus_config.h"
#include "sim/camera_rig.h"
#include "vision/rig_yaml.h"

namespace ttlab::experiments {
namespace {

// The comma-separated fields of one line of a `ttlab record` file (plain numbers, no quoting),
// without a trailing '\r'.
void splitCsvLine(const std::string& text, std::vector<std::string>* fields) {
  fields->clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    fields->push_back(text.substr(start, comma == std::string::npos ? std::string::npos
                                                                    : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (!fields->empty() && !fields->back().empty() && fields->back().back() == '\r') {
    fields->back().pop_back();
  }
}

std::size_t recordColumn(const std::vector<std::string>& header, const char* name,
                         const std::string& path) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) {
    throw std::runtime_error(path + ": no column '" + name +
                             "' (expected a `ttlab record` trajectories.csv)");
  }
  return static_cast<std::size_t>(it - header.begin());
}

// Field c as a finite number; `where` ("path:line: ") prefixes the error.
double csvNumber(const std::vector<std::string>& fields, std::size_t c, const std::string& where) {
  char* end = nullptr;
  const double v = std::strtod(fields[c].c_str(), &end);
  if (fields[c].empty() || *end != '\0' || !std::isfinite(v)) {
    throw std::runtime_error(where + "field " + std::to_string(c + 1) +
                             ": expected a number, got \"" + fields[c] + "\"");
  }
  return v;
}

}  // namespace

GeometricVisionConfig readGeometricVisionConfig(const Params& p) {
  refuseRenamedKeys(p, kRenamedVisionKeys);
  GeometricVisionConfig c;
  c.pixel_noise_px = p.number("pixel_noise_px", c.pixel_noise_px, 0.0, 100.0);
  c.detection_outlier_prob = p.number("detection_outlier_prob", c.detection_outlier_prob, 0.0, 1.0);
  c.detection_miss_prob = p.number("detection_miss_prob", c.detection_miss_prob, 0.0, 1.0);
  c.epsilon_px = p.number("epsilon_px", c.epsilon_px, 1e-6);
  c.consensus = vision::parseConsensusMethod(p.choice("consensus", {"alg7", "robust"}, "robust"));
  c.gate_W = readBox(p, "gate_m", c.gate_W);
  c.rig_path = p.has("rig") ? p.path("rig") : "";
  return c;
}

GeometricVision::GeometricVision(const GeometricVisionConfig& config) : config_(config) {
  if (config_.rig_path.empty()) {
    for (const sim::CameraModel& cam : sim::makeCeilingRig(sim::CeilingRigOptions{})) {
      rig_.cameras.push_back(vision::cameraFromProjection(cam.name, sim::projectionMatrix(cam),
                                                          cam.width_px, cam.height_px));
    }
  } else {
    rig_ = vision::readRigYaml(config_.rig_path);
  }
  model_ = std::make_unique<vision::ConsensusModel>(rig_);
  options_.method = config_.consensus;
  options_.epsilon_px = config_.epsilon_px;
  options_.workspace_W = config_.gate_W;
}

Eigen::Vector3d GeometricVision::observe(const Eigen::Vector3d& p_W, std::mt19937_64& rng) const {
  thread_local vision::ConsensusWorkspace workspace;
  thread_local vision::SimulatedDetections detections;
  thread_local vision::ConsensusResult result;
  const vision::DetectionSimOptions sim{config_.pixel_noise_px, config_.detection_outlier_prob};
  vision::simulateDetections(rig_, p_W, sim, rng, &detections);
  auto& obs = detections.observations;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (unit(rng) >= config_.detection_miss_prob) {
      detections.is_inlier[kept] = detections.is_inlier[i];
      obs[kept++] = obs[i];
    }
  }
  obs.resize(kept);
  detections.is_inlier.resize(kept);
  vision::consensusTriangulate(*model_, obs, options_, &workspace, &result);
  return result.found ? result.p_W
                      : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
}

std::vector<std::vector<Eigen::Vector3d>> readRecordedFlights(const std::string& dataset_dir,
                                                              double floor_z_m,
                                                              std::vector<char>* net_hit) {
  // Streamed line by line: a full dataset has ~600k rows, too many to hold as strings. The file
  // is written by `ttlab record` (plain numbers, no quoting).
  const std::string path = (std::filesystem::path(dataset_dir) / "trajectories.csv").string();
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open (run `ttlab record` first?)");
  std::string line;
  std::vector<std::string> fields;
  const auto split = [&](const std::string& text) { splitCsvLine(text, &fields); };
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file");
  split(line);
  const auto column = [&](const char* name) { return recordColumn(fields, name, path); };
  const std::size_t c_traj = column("trajectory"), c_frame = column("frame"), c_x = column("x_m"),
                    c_y = column("y_m"), c_z = column("z_m");
  const std::size_t c_net = net_hit != nullptr ? column("net_hit") : 0;
  if (net_hit != nullptr) net_hit->clear();
  const std::size_t width = fields.size();
  std::vector<std::vector<Eigen::Vector3d>> flights;
  std::vector<int> frames;  // frames seen per trajectory (cut ones included)
  std::vector<char> on_floor;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    split(line);
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (fields.size() != width) {
      throw std::runtime_error(where + "expected " + std::to_string(width) + " fields, got " +
                               std::to_string(fields.size()));
    }
    const auto number = [&](std::size_t c) { return csvNumber(fields, c, where); };
    const double id_value = number(c_traj);
    if (id_value < 0 || id_value != std::floor(id_value) || id_value > 1e7) {
      throw std::runtime_error(where + "trajectory id must be a whole number in [0, 1e7]");
    }
    const auto id = static_cast<std::size_t>(id_value);
    if (id >= flights.size()) {
      flights.resize(id + 1);
      frames.resize(id + 1, 0);
      on_floor.resize(id + 1, 0);
      if (net_hit != nullptr) net_hit->resize(id + 1, 0);
    }
    const double frame = number(c_frame);
    if (frame != frames[id]) {
      throw std::runtime_error(where + "frame " + fields[c_frame] + " of trajectory " +
                               std::to_string(id) + ", expected " + std::to_string(frames[id]) +
                               " (frames must be consecutive from 0)");
    }
    ++frames[id];
    const Eigen::Vector3d p(number(c_x), number(c_y), number(c_z));
    if (p.z() < floor_z_m) on_floor[id] = 1;
    if (on_floor[id]) continue;
    flights[id].push_back(p);
    if (net_hit != nullptr && number(c_net) != 0) (*net_hit)[id] = 1;
  }
  if (flights.empty()) throw std::runtime_error(path + ": no trajectories (only a header)");
  for (std::size_t id = 0; id < frames.size(); ++id) {
    if (frames[id] == 0) {
      throw std::runtime_error(path + ": trajectory " + std::to_string(id) +
                               " has no rows (trajectory ids must be consecutive from 0)");
    }
  }
  return flights;
}

FlightDataSet observeFlights(const std::vector<std::vector<Eigen::Vector3d>>& flights, int first,
                             int count, int max_steps, const GeometricVision& vision,
                             std::uint64_t seed) {
  if (first < 0 || count < 0 || first + count > static_cast<int>(flights.size())) {
    throw std::invalid_argument("observeFlights: flights [" + std::to_string(first) + ", " +
                                std::to_string(first + count) + ") requested, the dataset has " +
                                std::to_string(flights.size()));
  }
  FlightDataSet d;
  for (int i = first; i < first + count; ++i) {
    auto rng = makeRng(seed, {static_cast<std::uint64_t>(i)});
    SampledTrajectory truth, seen;
    truth.dt_s = seen.dt_s = 1.0 / 180.0;
    const auto& f = flights[i];
    const int n = std::min<int>(max_steps, static_cast<int>(f.size()));
    for (int k = 0; k < n; ++k) {
      truth.p_WBall_m.push_back(f[k]);
      seen.p_WBall_m.push_back(vision.observe(f[k], rng));
    }
    d.truth.push_back(std::move(truth));
    d.observed.push_back(std::move(seen));
  }
  return d;
}

}  // namespace ttlab::experiments
