// `ttlab record CONFIG.yaml --out DATASET`: N gun launches in the MuJoCo world (sim/episode.h),
// each recorded at the cameras' frame times (180 Hz by default) as ground-truth ball states with
// bounce flags and, when `vision.enabled`, the observation the vision pipeline produced for that
// frame (vision/detection_sim.h detections from the scene's cameras + vision/consensus.h), gaps
// and outliers included.
//
// DATASET/ (readable with pandas or numpy alone; see README "Simulated world"):
//   trajectories.csv  one row per frame: trajectory, frame, t_s, x_m, y_m, z_m, vx_mps, vy_mps,
//                     vz_mps, wx_radps, wy_radps, wz_radps, table_bounce, net_hit, racket_hit
//                     [+ obs_found, obs_x_m, obs_y_m, obs_z_m, obs_support, obs_available_s]
//                     t_s is the frame timestamp from the launch (t = 0); a flag is 1 if that event
//                     happened in (previous frame, this frame]. Missing observations: obs_found 0
//                     and empty obs_* fields.
//   launches.csv      one row per trajectory: trajectory, frames, launch state (x_m .. wz_radps),
//                     table_bounces, first_bounce_x_m, first_bounce_y_m
//   metadata.json     format version, columns with units, frame rate, world frame, the config
//                     values used, seed, counts.
// Config keys (strict): seed, trajectories, duration_s, robot, park_robot, world{timestep_s,
// aerodynamics}, gun{muzzle_x_m, muzzle_y_m, muzzle_z_m, speed_mps, azimuth_rad, elevation_rad,
// topspin_radps, sidespin_radps}, cameras{rate_hz, latency_s}, vision{enabled, pixel_noise_px,
// detection_outlier_prob, epsilon_px}. A distribution is a number (fixed) or {mean: m, uniform: h} or
// {mean: m, normal: sd}.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/random.h"
#include "experiments/cli/interrupt.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/cancel.h"
#include "experiments/harness/config_tree.h"
#include "experiments/harness/csv.h"
#include "experiments/harness/params.h"
#include "experiments/harness/shard.h"
#include "experiments/harness/renamed_keys.h"
#include "experiments/cli/subcommand.h"
#include "sim/camera_rig.h"
#include "sim/episode.h"
#include "vision/camera.h"
#include "vision/consensus.h"
#include "vision/detection_sim.h"

namespace ttlab::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kFormatVersion = 1;

struct VisionJob {
  bool enabled = false;
  double pixel_noise_px = 1.3;
  double detection_outlier_prob = 0.0;
  double epsilon_px = 4.0;
  int width_px = 640;
  int height_px = 480;
};

struct RecordJob {
  std::uint64_t seed = 1;
  int trajectories = 10;
  sim::EpisodeConfig episode;
  VisionJob vision;
  json config_echo;  // the values used, for metadata.json
};

sim::Distribution readDistribution(const Params& params, std::string_view key, const sim::Distribution& fallback,
                              json& echo) {
  const ConfigValue* raw = params.raw(key);
  sim::Distribution d = fallback;
  if (raw != nullptr && raw->isScalar()) {
    d = sim::Distribution::fixed(params.number(key));
  } else if (raw != nullptr) {
    const Params sub = params.section(key);
    const double mean = sub.number("mean");
    if (sub.has("uniform") == sub.has("normal")) {
      params.fail(key, "expected a number, {mean: m, uniform: h} or {mean: m, normal: sd}");
    }
    d = sub.has("uniform") ? sim::Distribution::uniform(mean, sub.number("uniform", std::nullopt, 0.0))
                           : sim::Distribution::normal(mean, sub.number("normal", std::nullopt, 0.0));
  }
  const char* kind = d.kind == sim::Distribution::Kind::kFixed     ? "fixed"
                     : d.kind == sim::Distribution::Kind::kUniform ? "uniform"
                                                               : "normal";
  echo[std::string(key)] = {{"kind", kind}, {"mean", d.mean}, {"spread", d.spread}};
  return d;
}

RecordJob readJob(const std::string& config_path) {
  const ConfigValue root = loadYamlFile(config_path);
  const Params params(root, "");
  RecordJob job;
  json& echo = job.config_echo;
  job.seed = static_cast<std::uint64_t>(params.integer("seed", 1, 0));
  job.trajectories = static_cast<int>(params.integer("trajectories", 10, 1, 10000000));
  sim::EpisodeConfig& e = job.episode;
  e.max_duration_s = params.number("duration_s", 2.0, 0.01, 60.0);
  e.judge.robot = static_cast<int>(params.integer("robot", 0, 0, 1));
  e.park_robot = params.boolean("park_robot", true);
  echo["seed"] = job.seed;
  echo["trajectories"] = job.trajectories;
  echo["duration_s"] = e.max_duration_s;
  echo["robot"] = e.judge.robot;
  echo["park_robot"] = e.park_robot;
  const Params world = params.section("world");
  e.world.timestep_s = world.number("timestep_s", 0.001, 1e-4, 0.005);
  e.world.aerodynamics = world.boolean("aerodynamics", true);
  echo["world"] = {{"timestep_s", e.world.timestep_s}, {"aerodynamics", e.world.aerodynamics}};
  const Params gun = params.section("gun");
  json& g = echo["gun"];
  sim::BallGunConfig& c = e.gun;
  c.muzzle_W[0] = readDistribution(gun, "muzzle_x_m", c.muzzle_W[0], g);
  c.muzzle_W[1] = readDistribution(gun, "muzzle_y_m", c.muzzle_W[1], g);
  c.muzzle_W[2] = readDistribution(gun, "muzzle_z_m", c.muzzle_W[2], g);
  c.speed_mps = readDistribution(gun, "speed_mps", c.speed_mps, g);
  c.azimuth_rad = readDistribution(gun, "azimuth_rad", c.azimuth_rad, g);
  c.elevation_rad = readDistribution(gun, "elevation_rad", c.elevation_rad, g);
  c.topspin_radps = readDistribution(gun, "topspin_radps", c.topspin_radps, g);
  c.sidespin_radps = readDistribution(gun, "sidespin_radps", c.sidespin_radps, g);
  const Params cameras = params.section("cameras");
  e.cameras.rate_hz = cameras.number("rate_hz", 180.0, 1.0, 10000.0);
  e.cameras.latency_s = cameras.number("latency_s", 0.0, 0.0, 1.0);
  echo["cameras"] = {{"rate_hz", e.cameras.rate_hz}, {"latency_s", e.cameras.latency_s}};
  const Params vision = params.section("vision");
  VisionJob& v = job.vision;
  v.enabled = vision.boolean("enabled", false);
  refuseRenamedKeys(vision, kRenamedVisionKeys);
  v.pixel_noise_px = vision.number("pixel_noise_px", v.pixel_noise_px, 0.0);
  v.detection_outlier_prob = vision.number("detection_outlier_prob", v.detection_outlier_prob, 0.0, 1.0);
  v.epsilon_px = vision.number("epsilon_px", v.epsilon_px, 0.0);
  echo["vision"] = {{"enabled", v.enabled}, {"pixel_noise_px", v.pixel_noise_px},
                    {"detection_outlier_prob", v.detection_outlier_prob}, {"epsilon_px", v.epsilon_px}, {"detector", "vision/detection_sim.h"},
                    {"consensus", "vision/consensus.h kAlg7"}};
  rejectUnreadKeys(root, "");
  try {
    c.validate();
  } catch (const std::invalid_argument& error) {
    throw ConfigError(root.where(), "gun", error.what());
  }
  return job;
}

// The scene's cameras as the vision library's rig (same intrinsics, pose in the vision frame).
vision::CameraRig visionRigFromWorld(const sim::World& world, int width_px, int height_px) {
  vision::CameraRig rig;
  for (const sim::CameraModel& c : sim::camerasFromModel(*world.model(), *world.data(), width_px, height_px)) {
    const Eigen::Matrix3d K = sim::intrinsicMatrix(c.fovy_deg, c.width_px, c.height_px);
    vision::Intrinsics intrinsics;
    intrinsics.fx_px = K(0, 0);
    intrinsics.fy_px = K(1, 1);
    intrinsics.cx_px = K(0, 2);
    intrinsics.cy_px = K(1, 2);
    intrinsics.width_px = c.width_px;
    intrinsics.height_px = c.height_px;
    Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
    X_WC.linear() = c.R_WC;
    X_WC.translation() = c.p_WC;
    rig.cameras.push_back(vision::Camera(c.name, intrinsics, vision::cameraFromOpenGlPose(X_WC)));
  }
  return rig;
}

// One frame's record.
struct FrameRecord {
  sim::CameraFrame frame;
  BallState truth;
  bool table = false, net = false, racket = false;
  bool obs_found = false;
  Eigen::Vector3d obs_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  int obs_support = 0;
};

std::string flag(bool b) { return b ? "1" : "0"; }

// The table bounces of one trajectory: how many, and where the first was (NaN if none).
struct BounceSummary {
  int count = 0;
  double first_x_m = std::numeric_limits<double>::quiet_NaN();
  double first_y_m = std::numeric_limits<double>::quiet_NaN();
};

// Flags each frame of trajectory n with the contact events since the frame before and writes its
// trajectories.csv row.
BounceSummary writeFrameRows(int n, bool vision_on, const std::vector<sim::ContactEvent>& events,
                             std::vector<FrameRecord>* records, CsvWriter* frames_csv) {
  BounceSummary bounces;
  // Flags: an event belongs to the first frame at or after it.
  size_t next = 0;
  for (FrameRecord& r : *records) {
    while (next < events.size() && events[next].t_s <= r.frame.t_s + 1e-12) {
      const sim::ContactEvent& e = events[next++];
      if (e.surface == sim::Surface::kTable) {
        r.table = true;
        if (bounces.count++ == 0) {
          bounces.first_x_m = e.p_WBall.x();
          bounces.first_y_m = e.p_WBall.y();
        }
      }
      r.net = r.net || e.surface == sim::Surface::kNet;
      r.racket = r.racket || e.surface == sim::Surface::kRacket;
    }
    const BallState& s = r.truth;
    std::vector<std::string> row = {
        std::to_string(n), std::to_string(r.frame.index), formatNumber(r.frame.t_s),
        formatNumber(s.p_W.x()), formatNumber(s.p_W.y()), formatNumber(s.p_W.z()),
        formatNumber(s.v_W.x()), formatNumber(s.v_W.y()), formatNumber(s.v_W.z()),
        formatNumber(s.w_W.x()), formatNumber(s.w_W.y()), formatNumber(s.w_W.z()),
        flag(r.table), flag(r.net), flag(r.racket)};
    if (vision_on) {
      row.push_back(flag(r.obs_found));
      row.push_back(r.obs_found ? formatNumber(r.obs_W.x()) : "");
      row.push_back(r.obs_found ? formatNumber(r.obs_W.y()) : "");
      row.push_back(r.obs_found ? formatNumber(r.obs_W.z()) : "");
      row.push_back(std::to_string(r.obs_support));
      row.push_back(formatNumber(r.frame.available_s));
    }
    frames_csv->row(row);
  }
  return bounces;
}

// The columns of trajectories.csv: the truth, then with vision the observation.
std::vector<std::string> trajectoryColumns(bool vision_on) {
  std::vector<std::string> columns = {"trajectory", "frame", "t_s", "x_m", "y_m", "z_m",
                                      "vx_mps", "vy_mps", "vz_mps", "wx_radps", "wy_radps",
                                      "wz_radps", "table_bounce", "net_hit", "racket_hit"};
  if (vision_on) {
    for (const char* c : {"obs_found", "obs_x_m", "obs_y_m", "obs_z_m", "obs_support", "obs_available_s"}) {
      columns.push_back(c);
    }
  }
  return columns;
}

// metadata.json of a recorded data set (or one shard's part of it: `trajectories` recorded) with
// `columns` of trajectories.csv.
json recordMetadata(const RecordJob& job, const std::vector<std::string>& columns,
                    int trajectories, long total_frames) {
  const bool vision_on = job.vision.enabled;
  json meta;
  meta["format_version"] = kFormatVersion;
  meta["description"] =
      "Gun launches in the ttlab MuJoCo world; ground-truth ball states at the camera frame times";
  meta["world_frame"] =
      "origin on the floor below the table centre; x along the net, y along the table (robot 0 at "
      "y < 0), z up; playing surface z = 0.76 m; SI units";
  meta["frame_rate_hz"] = job.episode.cameras.rate_hz;
  meta["trajectories"] = trajectories;
  meta["frames"] = total_frames;
  meta["files"] = {{"trajectories.csv", "one row per frame"}, {"launches.csv", "one row per trajectory"}};
  json cols = json::object();
  const char* units[] = {"id", "index from 0", "s since launch", "m", "m", "m", "m/s", "m/s", "m/s",
                         "rad/s", "rad/s", "rad/s", "0/1 table bounce in (prev frame, frame]",
                         "0/1 net contact in (prev frame, frame]", "0/1 racket contact in (prev frame, frame]"};
  for (size_t i = 0; i < 15; ++i) cols[columns[i]] = units[i];
  if (vision_on) {
    cols["obs_found"] = "0/1 vision produced a position (0: gap)";
    cols["obs_x_m"] = "m, empty when obs_found = 0";
    cols["obs_y_m"] = "m, empty when obs_found = 0";
    cols["obs_z_m"] = "m, empty when obs_found = 0";
    cols["obs_support"] = "cameras supporting the consensus point";
    cols["obs_available_s"] = "s, t_s + vision latency";
  }
  meta["columns"] = cols;
  meta["config"] = job.config_echo;
  return meta;
}

// Where a recording writes and which trajectory ids [first, end) it records.
struct RecordShard {
  std::string out_dir;
  int first = 0;
  int end = 0;
  std::optional<ShardClock> clock;
};

RecordShard beginRecordShard(const std::string& config_path, const std::string& dataset_dir,
                             int trajectories, const std::optional<ShardSpec>& shard) {
  if (!shard) return {dataset_dir, 0, trajectories, std::nullopt};
  RecordShard part;
  part.clock = ShardClock::start();
  part.out_dir = dataset_dir + "/shards/" + shardFolderName(*shard);
  const auto slice = shardSlice(trajectories, *shard);
  part.first = static_cast<int>(slice.first);
  part.end = static_cast<int>(slice.second);
  fs::create_directories(part.out_dir);
  removeStaleTemporaries(part.out_dir);
  // The done marker goes first: a shard being rerun is not finished.
  fs::remove(part.out_dir + "/provenance.json");
  const ShardPlan plan{"record", config_path, readFile(config_path), {}, std::nullopt, *shard};
  writeFileAtomically(part.out_dir + "/plan.json", planToJson(plan).dump(2) + "\n");
  return part;
}

void finishRecordShard(RecordShard& part, const ShardSpec& shard) {
  part.clock->stop();
  json provenance = part.clock->toJson();
  provenance["shard"] = shardLabel(shard);
  writeFileAtomically(part.out_dir + "/provenance.json", provenance.dump(2) + "\n");
}

// One row of launches.csv (its header is in runRecord).
std::vector<std::string> launchRow(int trajectory, std::size_t frames, const BallState& l,
                                   const BounceSummary& bounces) {
  return {std::to_string(trajectory), std::to_string(frames), formatNumber(l.p_W.x()),
          formatNumber(l.p_W.y()), formatNumber(l.p_W.z()), formatNumber(l.v_W.x()),
          formatNumber(l.v_W.y()), formatNumber(l.v_W.z()), formatNumber(l.w_W.x()),
          formatNumber(l.w_W.y()), formatNumber(l.w_W.z()), std::to_string(bounces.count),
          formatNumber(bounces.first_x_m), formatNumber(bounces.first_y_m)};
}

// With `shard`, only that shard's consecutive trajectory ids, into DATASET/shards/I-of-N/ (with its
// plan.json and provenance.json); `ttlab merge DATASET` concatenates them.
int runRecord(const std::string& config_path, const std::string& dataset_dir,
              const std::optional<ShardSpec>& shard) {
  const RecordJob job = readJob(config_path);
  RecordShard part = beginRecordShard(config_path, dataset_dir, job.trajectories, shard);
  const std::string& out_dir = part.out_dir;
  const int first = part.first, end = part.end;
  sim::Episode episode(job.episode);
  const bool vision_on = job.vision.enabled;
  std::unique_ptr<vision::ConsensusModel> consensus;
  vision::ConsensusWorkspace workspace;
  vision::CameraRig rig;
  if (vision_on) {
    rig = visionRigFromWorld(episode.world(), job.vision.width_px, job.vision.height_px);
    consensus = std::make_unique<vision::ConsensusModel>(rig);
  }
  vision::DetectionSimOptions detection{job.vision.pixel_noise_px, job.vision.detection_outlier_prob};
  vision::ConsensusOptions consensus_options;
  consensus_options.epsilon_px = job.vision.epsilon_px;
  vision::SimulatedDetections detections;
  vision::ConsensusResult result;

  CsvWriter frames_csv, launches_csv;
  const std::vector<std::string> columns = trajectoryColumns(vision_on);
  frames_csv.header(columns);
  launches_csv.header({"trajectory", "frames", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps",
                       "wx_radps", "wy_radps", "wz_radps", "table_bounces", "first_bounce_x_m",
                       "first_bounce_y_m"});
  std::vector<FrameRecord> records;
  std::vector<sim::ContactEvent> events;
  std::mt19937_64 vision_rng;
  episode.setFrameCallback([&](const sim::CameraFrame& f, const sim::World& w) {
    FrameRecord r;
    r.frame = f;
    r.truth = w.ballAt(f.t_s);
    if (vision_on) {
      vision::simulateDetections(rig, r.truth.p_W, detection, vision_rng, &detections);
      vision::consensusTriangulate(*consensus, detections.observations, consensus_options, &workspace,
                                   &result);
      r.obs_found = result.found;
      r.obs_W = result.p_W;
      r.obs_support = result.support;
    }
    records.push_back(r);
  });
  long total_frames = 0;
  for (int n = first; n < end; ++n) {
    // The files are written whole at the end, so an interrupted recording leaves the old ones.
    if (stopRequested()) {
      throw Interrupted("record: " + std::to_string(n - first) + " of " +
                        std::to_string(end - first) + " trajectories recorded, nothing written to " +
                        out_dir + "; rerun the command to record");
    }
    std::mt19937_64 rng = makeRng(job.seed, {static_cast<std::uint64_t>(n), 0});
    vision_rng = makeRng(job.seed, {static_cast<std::uint64_t>(n), 1});
    records.clear();
    events.clear();
    const sim::GunLaunch launch = episode.reset(rng);
    while (episode.step()) {
      for (const sim::ContactEvent& e : episode.world().stepEvents()) events.push_back(e);
    }
    for (const sim::ContactEvent& e : episode.world().stepEvents()) events.push_back(e);
    const BounceSummary bounces = writeFrameRows(n, vision_on, events, &records, &frames_csv);
    total_frames += static_cast<long>(records.size());
    launches_csv.row(launchRow(n, records.size(), launch.ball, bounces));
    if ((n + 1) % 100 == 0 || n + 1 == end) {
      std::fprintf(stderr, "\rttlab record: %d/%d trajectories", n + 1 - first, end - first);
    }
  }
  std::fprintf(stderr, "\n");

  const json meta = recordMetadata(job, columns, end - first, total_frames);
  fs::create_directories(out_dir);
  writeFileAtomically((fs::path(out_dir) / "trajectories.csv").string(), frames_csv.str());
  writeFileAtomically((fs::path(out_dir) / "launches.csv").string(), launches_csv.str());
  writeFileAtomically((fs::path(out_dir) / "metadata.json").string(), meta.dump(2) + "\n");
  if (shard) finishRecordShard(part, *shard);
  std::printf("ttlab record: %d trajectories, %ld frames -> %s\n", end - first, total_frames,
              out_dir.c_str());
  return 0;
}

SubcommandAction setupRecord(CLI::App& app) {
  auto config = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto shard = std::make_shared<std::string>();
  app.add_option("config", *config, "record config YAML")->required();
  app.add_option("--out", *out, "dataset folder")->required();
  app.add_option("--shard", *shard,
                 "Record only shard I of N (0-based) into OUT/shards/I-of-N; `ttlab merge OUT` "
                 "assembles the dataset")
      ->type_name("I/N")
      ->check([](const std::string& text) {
        return parseShardSpec(text) ? "" : "expected I/N with 0 <= I < N, got " + text;
      });
  return [config, out, shard] {
    installInterruptHandlers();
    return runRecord(*config, *out, shard->empty() ? std::nullopt : parseShardSpec(*shard));
  };
}

}  // namespace

TTLAB_REGISTER_SUBCOMMAND("record",
                          "Record gun launches (ground-truth ball states at 180 Hz) to a dataset",
                          setupRecord);

}  // namespace ttlab::experiments
