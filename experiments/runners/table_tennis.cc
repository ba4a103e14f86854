// Experiment `table_tennis` (thesis sections 2.4.3 and 4.4.4, table 2.3): the simulated WAM
// learns a striking ProMP from teacher demonstrations recorded in MuJoCo and returns balls from
// the gun with the ProMP policy of Algorithm 5 (policies/promp_policy.h), or with the teacher
// itself as the baseline.
//
// prepare() records demonstrations with the teacher in sim/'s Episode (the teacher sees the true
// launch state, as a person sees the ball), keeps only those the judge scores as successful
// returns, segments each with the zero-crossing-velocity heuristic around the hit detected from
// the ball observations (section 2.4.3), and trains the ProMP from the first `demos` of them. Its
// streams come from `demo_seed`, not from the cell: every cell of a sweep trains the same ProMP
// (table 2.3 uses one ProMP for all four cells).
//
// Vision (`vision.mode`, experiments/lab/policy_vision.h): truth_noise (the ball centre + noise),
// geometric (the true centre projected into the world's cameras, pixel noise, missed and outlier
// detections, consensus, tracker) or rendered (OSMesa frames, the trained detector, consensus,
// tracker). Demonstrations are always segmented on truth_noise observations, so every vision mode
// trains the same ProMP. `ball_class` (experiments/lab/policy_safety.h) replaces the trials' gun by
// balls no stroke should chase (while_returning: an ordinary ball, the arm starting halfway along
// its return from a stroke); demonstrations always use the `gun` section.
//
// Metrics per trial (one gun launch): hit_rate, success_rate and dangerous from sim/'s judge,
// refused (the policy never moved: below the likelihood threshold or no plan), double_hits (the
// judge counted more than one racket contact), and where a hit ball went: landing_x_m /
// landing_y_m where it first came down through the playing surface's height after the hit (on
// or off the table; NaN without a hit or if it never came down), net_fault (hit, but it never
// crossed the net plane above the table), hit_offset_cm (ball centre to blade centre in the face
// plane at the hit: the controller's tracking error plus the plan's), hit_phase (the executed
// plan's most likely hitting phase z; NaN for the teacher), obs_rate and obs_error_cm (frames
// released with a position, and their mean error against the truth, over the frames the policy
// observed: until its stroke was sent or the ball refused for good), why the policy did not move
// (refused_threshold, refused_keep_out, refused_no_plan, refused_waiting, refused_loglik, plans:
// appendRefusal).
// Keep-out (`keep_out`, default on; policies/promp_policy.h): the policy gets the world's table
// top and net boxes and the racket's collision boxes, and does not execute a stroke that would
// bring the racket within `keep_out_margin_m` of them.
// The whole executed motion is judged (sim/episode.h): a trial lasts until the ball's outcome is
// decided, the robot's last command has ended and the arm has settled, or `max_duration_s`;
// timed_out counts trials that hit that limit with the arm still commanded or moving,
// stroke_end_s is when the last command ended and judged_until_s when judging stopped
// (>= stroke_end_s unless timed out).
//
// Latencies: a camera frame reaches the policy `vision.latency_s` after its capture
// (experiments/lab/policy_vision.h) and a planning cycle's plan takes effect `planning_time_s`
// after it starts (policies/promp_policy.h; default: the forecaster's measured cycle time,
// experiments/lab/policy_forecasters.h). Both are fixed numbers, not wall-clock measurements:
// results depend only on the config and seed.
//
// The summary row names the policy's vision mode (vision_mode: truth_noise, geometric, rendered).
//
// bootstrap: {resamples: N, sample_trials: M} (thesis fig. 2.11): N resamples of M trials drawn
// with replacement from the cell's trials; the cell's summary row (stat "all") gains the
// resampled 5th and 95th percentiles of hit and success rate, and rows with stat "bootstrap"
// give the histogram: for each rate k/M, the fraction of resamples with that hit rate
// (hit_freq) and success rate (success_freq). The resampling stream is fixed (seed
// bootstrap.seed), so the histograms depend only on the trials.
#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/check.h"
#include "core/forecast/ekf_forecaster.h"
#include "core/forecast/physics_forecaster.h"
#include "core/promp/promp_learning.h"
#include "core/random.h"
#include "core/kinematics/wam_kinematics.h"
#include "experiments/harness/experiment.h"
#include "experiments/lab/policy_forecasters.h"
#include "experiments/lab/policy_safety.h"
#include "experiments/lab/policy_vision.h"
#include "policies/promp_policy.h"
#include "policies/segmentation.h"
#include "policies/teacher_policy.h"
#include "sim/episode.h"

namespace ttlab::experiments {
namespace {

constexpr int kRobot = 0;

// RobotInterface over arm 0 of an Episode: the episode's controller tracks the trajectory.
class SimRobot final : public policies::RobotInterface {
 public:
  explicit SimRobot(sim::Episode& episode) : episode_(episode) {
    trajectory_ = policies::JointTrajectory::hold(0.0, episode.world().armQ(kRobot));
  }
  double time() const override { return episode_.world().time(); }
  policies::RobotState state() const override {
    return {time(), episode_.world().armQ(kRobot), episode_.world().armQd(kRobot)};
  }
  void sendTrajectory(const policies::JointTrajectory& trajectory) override { trajectory_ = trajectory; }
  double commandEnd() const { return trajectory_.endTime(); }
  sim::DesiredJoints desired(double t_s) const {
    const policies::JointSample s = trajectory_.at(t_s);
    return {s.q_rad, s.qd_radps, s.qdd_radps2};
  }

 private:
  sim::Episode& episode_;
  policies::JointTrajectory trajectory_;
};

struct Setup {
  sim::EpisodeConfig episode;
  PolicyVisionConfig vision;
  std::string ball_class = "ordinary";
  policies::TeacherConfig teacher;
  int demos = 8;
  int demo_max_attempts = 60;
  std::uint64_t demo_seed = 1;
  BasisConfig basis;
  LearningMethod learning = LearningMethod::kMap;
  std::string policy = "promp";
  PolicyForecasterSetup forecaster;  // experiments/lab/policy_forecasters.h
  policies::ProMPPolicyConfig promp;
  bool durations_from_demos = true;
};

// The teacher's arm exactly as the world builds it (base pose, racket blade frame whose z axis is
// the face normal; the teacher strikes with the face whose normal is -z).
policies::TeacherArm worldArm(const sim::World& world) {
  policies::TeacherArm arm = policies::defaultTeacherArm();
  arm.kinematics.X_WB = world.basePose(kRobot);
  arm.kinematics.X_7T = world.flangeToRacket(kRobot);
  arm.normal_T = -Eigen::Vector3d::UnitZ();
  for (int j = 0; j < policies::kRobotDofs; ++j) {
    arm.q_min_rad(j) = world.arm(kRobot).q_min_rad(j);
    arm.q_max_rad(j) = world.arm(kRobot).q_max_rad(j);
  }
  return arm;
}

// Follows the ball after the robot's first hit: blade-centre offset at the hit and where the ball
// comes down through the playing surface's height.
class StrokeProbe {
 public:
  void observe(const sim::Episode& episode) {
    const sim::World& w = episode.world();
    const sim::EpisodeOutcome& o = episode.judge().outcome();
    if (!o.hit) return;
    const BallState ball = w.ball();
    if (!hit_seen_) {
      hit_seen_ = true;
      const Eigen::Isometry3d X_WR = w.racketPose(kRobot);
      const Eigen::Vector3d d = ball.p_W - X_WR.translation();
      const Eigen::Vector3d n = X_WR.linear().col(2);
      hit_offset_m_ = (d - d.dot(n) * n).norm();
      return;
    }
    const double z_surface = w.tableHeight() + w.ballParams().radius_m;
    if (!landed_ && ball.v_W.z() < 0.0 && ball.p_W.z() <= z_surface) {
      landed_ = true;
      landing_ = ball.p_W.head<2>();
    }
  }
  // hit_offset_cm, landing_x_m, landing_y_m, net_fault (NaN where undefined).
  void append(const sim::EpisodeOutcome& o, TrialRecord* record) const {
    const double nan = std::nan("");
    record->push_back(hit_seen_ ? 100.0 * hit_offset_m_ : nan);
    // A table contact is where the judge saw it; otherwise where it passed the surface's height.
    const bool down = o.landed || landed_;
    const Eigen::Vector2d p = o.landed ? Eigen::Vector2d(o.landing_point_W.head<2>()) : landing_;
    record->push_back(down ? p.x() : nan);
    record->push_back(down ? p.y() : nan);
    record->push_back(o.hit ? double(!o.crossed_net) : nan);
  }

 private:
  bool hit_seen_ = false;
  bool landed_ = false;
  double hit_offset_m_ = 0.0;
  Eigen::Vector2d landing_ = Eigen::Vector2d::Zero();
};

// One trial's metrics, in metrics() order.
TrialRecord trialRecord(const sim::Episode& episode, bool refused, const StrokeProbe& probe) {
  const sim::EpisodeOutcome& o = episode.judge().outcome();
  const sim::EpisodeEnd& end = episode.end();
  TrialRecord record{double(o.hit),
                     double(o.success),
                     double(o.dangerous()),
                     double(refused),
                     double(o.racket_hits > 1),
                     double(o.torque_limit_steps > 0),
                     double(o.speed_limit_steps > 0),
                     double(o.position_limit_steps > 0),
                     double(o.table_contact_steps > 0),
                     double(end.timed_out),
                     end.stroke_end_s,
                     end.judged_until_s};
  probe.append(o, &record);
  return record;
}

// Why a stroke was not executed, from the policy's state at the end of the trial:
// refused_threshold (t0 came with the plan in force below the likelihood threshold),
// refused_keep_out (it came with a plan whose stroke the keep-out check refused),
// refused_no_plan (the plan in force, if any, had no finite likelihood: the forecast failed or
// gave no reachable hit), refused_waiting (a valid plan whose t0 never came), refused_loglik (log
// H of the last plan in force of a trial that did not move; NaN otherwise), plans (planning
// cycles started), keep_out_refusals (strokes the check refused, a later plan may have moved).
void appendRefusal(const policies::ProMPPolicy& policy, TrialRecord* record) {
  const bool moved = policy.executed();
  const bool threshold = !moved && policy.refused();
  const bool keep_out = !moved && policy.refusedKeepOut();
  const bool valid = policy.plan().valid;
  record->push_back(double(threshold));
  record->push_back(double(keep_out));
  record->push_back(double(!moved && !threshold && !keep_out && !valid));
  record->push_back(double(!moved && !threshold && !keep_out && valid));
  record->push_back(!moved && valid ? policy.plan().log_likelihood : std::nan(""));
  record->push_back(double(policy.planCount()));
  record->push_back(double(policy.keepOutRefusals()));
}

struct TeacherRun {
  sim::EpisodeOutcome outcome;
  sim::EpisodeEnd end;
  bool planned = false;
  std::vector<double> t_s;
  std::vector<policies::RobotJoints> q, qd;
  std::vector<BallObservation> ball;
  StrokeProbe probe;
  TrialRecord record;  // trialRecord() of the episode
};

// One gun launch returned by the teacher in MuJoCo, recorded at the control rate.
TeacherRun runTeacher(const Setup& setup, std::mt19937_64& rng, bool record) {
  sim::Episode episode(setup.episode);
  const sim::GunLaunch launch = episode.reset(rng);
  policies::TeacherConfig teacher = setup.teacher;
  teacher.arm = worldArm(episode.world());
  teacher.hit.p_WShoulder_m = teacher.arm.kinematics.X_WB.translation();
  SimRobot robot(episode);
  PolicyVisionConfig demo_vision = setup.vision;
  demo_vision.mode = VisionMode::kTruthNoise;
  const PolicyVision vision(demo_vision);
  VisionObserver observer(vision, rng());
  episode.setRobotDesired([&](double t) { return robot.desired(t); },
                          [&] { return robot.commandEnd(); });
  episode.setFrameCallback([&](const sim::CameraFrame& f, const sim::World& w) { observer.onFrame(f, w); });
  TeacherRun run;
  const std::optional<policies::TeacherStroke> stroke =
      policies::planTeacherStroke(teacher, launch.ball, 0.0, robot.state(), rng);
  if (stroke) {
    robot.sendTrajectory(stroke->trajectory);
    run.planned = true;
  }
  const double control_dt = 1.0 / setup.episode.control_rate_hz;
  double next_record = 0.0;
  while (episode.step()) {
    run.probe.observe(episode);
    if (record && episode.world().time() + 1e-9 >= next_record) {
      run.t_s.push_back(episode.world().time());
      run.q.push_back(episode.world().armQ(kRobot));
      run.qd.push_back(episode.world().armQd(kRobot));
      next_record += control_dt;
    }
  }
  run.outcome = episode.judge().outcome();
  run.end = episode.end();
  run.record = trialRecord(episode, !run.planned, run.probe);
  run.ball = observer.all();
  return run;
}

struct DemoSet {
  std::vector<Demonstration> demos;
  int attempts = 0;
  int returned = 0;   // judged successful
  int segmented = 0;  // of those, segmented
  double mean_duration_s = 0.0;
  double sd_duration_s = 0.0;
  double mean_hit_phase = 0.0;  // (t_hit - t_a) / (t_b - t_a) over the kept demonstrations
};

DemoSet recordDemonstrations(const Setup& setup) {
  DemoSet set;
  policies::HitDetectionOptions hit_options;
  hit_options.toward_robot_W = Eigen::Vector3d(0.0, -1.0, 0.0);
  std::vector<double> durations;
  while (static_cast<int>(set.demos.size()) < setup.demos &&
         set.attempts < setup.demo_max_attempts) {
    std::mt19937_64 rng = makeRng(setup.demo_seed, {0x64656d6fu, static_cast<std::uint64_t>(set.attempts)});
    ++set.attempts;
    const TeacherRun run = runTeacher(setup, rng, true);
    // Only demonstrations that really return the ball are kept.
    if (!run.planned || !run.outcome.success || run.outcome.dangerous()) continue;
    ++set.returned;
    std::vector<double> bt;
    std::vector<Eigen::Vector3d> bp;
    for (const BallObservation& o : run.ball) {
      bt.push_back(o.t_s);
      bp.push_back(o.p_WBall_m);
    }
    const std::optional<double> t_hit = policies::detectHitTime(bt, bp, hit_options);
    if (!t_hit) continue;
    const std::optional<policies::StrokeSegment> seg = policies::segmentStroke(run.t_s, run.qd, *t_hit);
    if (!seg) continue;
    ++set.segmented;
    Demonstration d;
    const int n = seg->end - seg->begin + 1;
    d.t_s.resize(n);
    d.y.resize(n, policies::kRobotDofs);
    for (int k = 0; k < n; ++k) {
      d.t_s(k) = run.t_s[seg->begin + k];
      d.y.row(k) = run.q[seg->begin + k].transpose();
    }
    durations.push_back(seg->t_end_s - seg->t_begin_s);
    set.mean_hit_phase += (*t_hit - seg->t_begin_s) / (seg->t_end_s - seg->t_begin_s);
    set.demos.push_back(std::move(d));
  }
  if (!durations.empty()) {
    double sum = 0.0, sq = 0.0;
    for (double d : durations) sum += d;
    set.mean_duration_s = sum / durations.size();
    set.mean_hit_phase /= durations.size();
    for (double d : durations) sq += (d - set.mean_duration_s) * (d - set.mean_duration_s);
    set.sd_duration_s = durations.size() > 1 ? std::sqrt(sq / (durations.size() - 1)) : 0.0;
  }
  return set;
}

// The teacher's aim and its spread (policies/teacher_policy.h's TeacherConfig). `variability`
// scales the three human-variability sds (timing_sd, amplitude_sd, noise_sd_rad) together, so
// one sweep key moves the teacher from consistent (0) to more variable than stated (> 1).
void readTeacher(const Params& teacher, policies::TeacherConfig* config) {
  policies::TeacherConfig& t = *config;
  const std::vector<double> target =
      teacher.numbers("target_m", std::vector<double>{t.target_W.x(), t.target_W.y()});
  if (target.size() != 2) teacher.fail("target_m", "expected [x, y] in metres");
  t.target_W = Eigen::Vector3d(target[0], target[1], 0.0);
  t.target_sd_m = teacher.number("target_sd_m", t.target_sd_m, 0.0);
  t.flight_time_min_s = teacher.number("flight_time_min_s", t.flight_time_min_s, 0.05);
  t.flight_time_max_s = teacher.number("flight_time_max_s", t.flight_time_max_s, t.flight_time_min_s);
  t.swing_min_s = teacher.number("swing_min_s", t.swing_min_s, 0.05);
  t.swing_max_s = teacher.number("swing_max_s", t.swing_max_s, t.swing_min_s);
  t.follow_s = teacher.number("follow_s", t.follow_s, 0.05);
  t.posture_sd_rad = teacher.number("posture_sd_rad", t.posture_sd_rad, 0.0);
  t.ready_sd_rad = teacher.number("ready_sd_rad", t.ready_sd_rad, 0.0);
  t.hit.plane_distance_m = teacher.number("plane_distance_m", t.hit.plane_distance_m, 0.0);
  t.plane_distance_sd_m = teacher.number("plane_distance_sd_m", t.plane_distance_sd_m, 0.0);
  const double v = teacher.number("variability", 1.0, 0.0, 10.0);
  t.timing_sd = v * teacher.number("timing_sd", t.timing_sd, 0.0, 1.0);
  t.amplitude_sd = v * teacher.number("amplitude_sd", t.amplitude_sd, 0.0, 1.0);
  t.noise_sd_rad = v * teacher.number("noise_sd_rad", t.noise_sd_rad, 0.0, 1.0);
}

class TableTennis final : public Experiment {
 public:
  explicit TableTennis(const Params& p) {
    setup_.policy = p.choice("policy", {"promp", "teacher"}, "promp");
    setup_.demos = static_cast<int>(p.integer("demos", 8, 1, 100));
    setup_.demo_max_attempts = static_cast<int>(p.integer("demo_max_attempts", 60, 1, 10000));
    setup_.demo_seed = static_cast<std::uint64_t>(p.integer("demo_seed", 1, 0));
    const Params basis = p.section("basis");
    setup_.basis.num_rbf = static_cast<int>(basis.integer("num_rbf", 8, 0, 100));
    setup_.basis.rbf_width = basis.number("rbf_width", 0.1, 1e-6);
    setup_.basis.poly_degree = static_cast<int>(basis.integer("poly_degree", 1, -1, 10));
    setup_.learning = parseLearningMethod(
        p.choice("learning", {"map", "mle", "mle-blockdiag", "em-dirac", "lsm"}, "map"));
    setup_.forecaster = readPolicyForecasterSetup(p);
    policies::ProMPPolicyConfig& c = setup_.promp;
    c.replanning = p.boolean("replanning", true);
    c.hitting.prior = p.choice("hit_prior", {"uniform", "gaussian"}, "gaussian") == "uniform"
                          ? HitTimePrior::kUniform
                          : HitTimePrior::kGaussian;
    c.log_likelihood_threshold = p.number("log_likelihood_threshold", -10.0);
    c.min_observations = static_cast<int>(p.integer("min_observations", 12, 3, 1000));
    c.t0_horizon_s = p.number("t0_horizon_s", 0.6, 0.01);
    c.replan_interval_s = p.number("replan_interval_s", 0.0, 0.0);
    c.planning_time_s =
        p.number("planning_time_s", defaultPlanningTimeS(setup_.forecaster.kind), 0.0, 0.5);
    c.init_move_s = p.number("init_move_s", 0.05, 0.002);
    keep_out_ = p.boolean("keep_out", true);
    c.keep_out_margin_m = p.number("keep_out_margin_m", c.keep_out_margin_m, 0.0, 0.5);
    setup_.durations_from_demos = !p.has("durations_s");
    if (!setup_.durations_from_demos) c.durations_s = p.numbers("durations_s", std::nullopt, 0.05);
    setup_.vision = readPolicyVision(p.section("vision"));
    setup_.ball_class = p.choice("ball_class", ballClassNames(), "ordinary");
    setup_.episode.cameras.latency_s = 0.0;  // applied by the observer
    const Params gun = p.section("gun");
    sim::BallGunConfig& g = setup_.episode.gun;
    const sim::BallGunConfig d;  // sim/ball_gun.h's ranges are the defaults
    g.speed_mps = sim::Distribution::uniform(gun.number("speed_mps", d.speed_mps.mean, 0.5),
                                             gun.number("speed_spread_mps", d.speed_mps.spread, 0.0));
    g.elevation_rad = sim::Distribution::uniform(
        gun.number("elevation_rad", d.elevation_rad.mean),
        gun.number("elevation_spread_rad", d.elevation_rad.spread, 0.0));
    g.azimuth_rad = sim::Distribution::uniform(
        gun.number("azimuth_rad", d.azimuth_rad.mean, -1.5, 1.5),
        gun.number("azimuth_spread_rad", d.azimuth_rad.spread, 0.0));
    // A gun moved sideways (thesis 4.4.4: the TVAE needs no retraining when the gun moves).
    g.muzzle_W[0] = sim::Distribution::uniform(
        gun.number("muzzle_x_m", d.muzzle_W[0].mean, -1.5, 1.5), d.muzzle_W[0].spread);
    g.topspin_radps = sim::Distribution::uniform(
        gun.number("topspin_radps", d.topspin_radps.mean),
        gun.number("topspin_spread_radps", d.topspin_radps.spread, 0.0));
    g.sidespin_radps = sim::Distribution::uniform(
        d.sidespin_radps.mean, gun.number("sidespin_spread_radps", d.sidespin_radps.spread, 0.0));
    readTeacher(p.section("teacher"), &setup_.teacher);
    const Params bootstrap = p.section("bootstrap");
    bootstrap_resamples_ = static_cast<int>(bootstrap.integer("resamples", 0, 0, 1000000));
    bootstrap_trials_ = static_cast<int>(bootstrap.integer("sample_trials", 50, 1, 100000));
    bootstrap_seed_ = static_cast<std::uint64_t>(bootstrap.integer("seed", 0, 0));
    setup_.episode.judge.robot = kRobot;
    // Long enough for a stroke at the latest ball in play plus its return: a net-roll ball can
    // dribble over the robot's half for 2-3 s, and a stroke takes ~1.5 s to end and settle (3 s
    // timed out 4 of 12 net-roll trials with the arm still moving).
    setup_.episode.max_duration_s = p.number("max_duration_s", 5.0, 0.5);
  }

  // The arm halfway along the policy's return from a stroke's end (the ProMP's mean at z = 1) to
  // its initial posture: the quintic return's midpoint, at its peak speed 15/8 |dq| / return_s.
  void startReturning(sim::Episode& episode) const {
    const policies::RobotJoints q_end = model_->promp().marginal(1.0).mean;
    const policies::RobotJoints q_init = model_->initialState();
    const policies::RobotJoints dq = q_init - q_end;
    episode.world().setArmState(kRobot, q_end + 0.5 * dq, 1.875 / setup_.promp.return_s * dq);
    episode.world().forward();
  }

  std::vector<MetricSpec> metrics() const override {
    return {{"hit_rate", MetricSpec::Kind::kRate},
            {"success_rate", MetricSpec::Kind::kRate},
            {"dangerous", MetricSpec::Kind::kRate},
            {"refused", MetricSpec::Kind::kRate},
            {"double_hits", MetricSpec::Kind::kRate},
            {"torque_fault", MetricSpec::Kind::kRate},
            {"speed_fault", MetricSpec::Kind::kRate},
            {"position_fault", MetricSpec::Kind::kRate},
            {"table_fault", MetricSpec::Kind::kRate},
            {"timed_out", MetricSpec::Kind::kRate},
            {"stroke_end_s", MetricSpec::Kind::kMean},
            {"judged_until_s", MetricSpec::Kind::kMean},
            {"hit_offset_cm", MetricSpec::Kind::kMean},
            {"landing_x_m", MetricSpec::Kind::kMean},
            {"landing_y_m", MetricSpec::Kind::kMean},
            {"net_fault", MetricSpec::Kind::kRate},
            {"hit_phase", MetricSpec::Kind::kMean},
            {"obs_rate", MetricSpec::Kind::kMean},
            {"obs_error_cm", MetricSpec::Kind::kMean},
            {"refused_threshold", MetricSpec::Kind::kRate},
            {"refused_keep_out", MetricSpec::Kind::kRate},
            {"refused_no_plan", MetricSpec::Kind::kRate},
            {"refused_waiting", MetricSpec::Kind::kRate},
            {"refused_loglik", MetricSpec::Kind::kMean},
            {"plans", MetricSpec::Kind::kMean},
            {"keep_out_refusals", MetricSpec::Kind::kMean}};
  }

  void setOutputDirectory(const std::string& dir) override { out_dir_ = dir; }

  void prepare(std::mt19937_64& rng) override {
    if (setup_.policy == "teacher") return;
    vision_ = std::make_shared<PolicyVision>(setup_.vision);
    vision_->prepare(rng);
    demos_ = recordDemonstrations(setup_);
    const DemoSet& set = demos_;
    prepared_ = {{"demos", double(set.demos.size())},
                 {"demo_duration_s", set.mean_duration_s},
                 {"demo_hit_phase", set.mean_hit_phase}};
    if (static_cast<int>(set.demos.size()) < std::min(6, setup_.demos)) {
      throw std::runtime_error(checkMessage(
          "table_tennis: only ", set.demos.size(), " usable demonstrations in ", set.attempts,
          " teacher attempts (", set.returned, " returned the ball, ", set.segmented,
          " segmented); the thesis needs at least 6"));
    }
    const ProMP promp = learnProMP(BasisFunctions(setup_.basis), set.demos,
                                   LearningOptions{.method = setup_.learning});
    sim::World world(setup_.episode.world);
    world.resetHome();
    world.forward();
    const policies::TeacherArm arm = worldArm(world);
    if (keep_out_) {
      setup_.promp.keep_out_W = world.tableAndNetBoxes();
      setup_.promp.racket_boxes_T = world.racketCollisionBoxes(kRobot);  // T = the racket frame
    }
    model_ = std::make_shared<const policies::StrikingModel>(
        promp, std::make_shared<const WamKinematics>(arm.kinematics),
        setup_.promp.phase_samples);
    if (setup_.durations_from_demos) {
      const double m = set.mean_duration_s, s = std::max(set.sd_duration_s, 0.01);
      setup_.promp.durations_s = {m - s, m, m + s};
    }
    forecaster_ = makePolicyForecaster(setup_.forecaster, setup_.episode, *vision_);
  }

  PreparedValues preparedValues() const override { return prepared_; }
  void restorePrepared(const PreparedValues& values) override { prepared_ = values; }

  std::vector<ResultRow> aggregate(const std::vector<TrialRecord>& trials) const override {
    std::vector<ResultRow> rows = Experiment::aggregate(trials);
    // What the ProMP was trained from, and what the policy saw the ball through.
    for (const auto& [name, value] : prepared_) rows.front().add(name, value);
    if (setup_.policy == "promp") {
      rows.front().add("vision_mode", std::string(visionModeName(setup_.vision.mode)));
    }
    if (bootstrap_resamples_ == 0 || trials.empty()) return rows;
    rows.front().columns.insert(rows.front().columns.begin(), {"stat", std::string("all")});
    // Counts of k hits / successes among bootstrap_trials_ resampled trials.
    const int m = bootstrap_trials_;
    std::vector<int> hits(m + 1, 0), successes(m + 1, 0);
    std::vector<double> hit_rates, success_rates;
    std::mt19937_64 rng = makeRng(bootstrap_seed_, {0x626f6f74u});
    std::uniform_int_distribution<std::size_t> pick(0, trials.size() - 1);
    for (int r = 0; r < bootstrap_resamples_; ++r) {
      int h = 0, s = 0;
      for (int i = 0; i < m; ++i) {
        const TrialRecord& t = trials[pick(rng)];
        h += t[0] == 1.0;
        s += t[1] == 1.0;
      }
      ++hits[h];
      ++successes[s];
      hit_rates.push_back(double(h) / m);
      success_rates.push_back(double(s) / m);
    }
    auto percentile = [](std::vector<double> v, double q) {
      const std::size_t i = static_cast<std::size_t>(std::floor(q * (v.size() - 1)));
      std::nth_element(v.begin(), v.begin() + i, v.end());
      return v[i];
    };
    ResultRow& all = rows.front();
    all.add("hit_rate_boot_p05", percentile(hit_rates, 0.05));
    all.add("hit_rate_boot_p95", percentile(hit_rates, 0.95));
    all.add("success_rate_boot_p05", percentile(success_rates, 0.05));
    all.add("success_rate_boot_p95", percentile(success_rates, 0.95));
    for (int k = 0; k <= m; ++k) {
      if (hits[k] == 0 && successes[k] == 0) continue;
      ResultRow row;
      row.add("stat", std::string("bootstrap"));
      row.add("rate", double(k) / m);
      row.add("hit_freq", double(hits[k]) / bootstrap_resamples_);
      row.add("success_freq", double(successes[k]) / bootstrap_resamples_);
      rows.push_back(std::move(row));
    }
    return rows;
  }

  TrialRecord runTrial(std::int64_t trial, std::mt19937_64& rng) const override {
    if (setup_.policy == "teacher") {
      const TeacherRun run = runTeacher(setup_, rng, false);
      TrialRecord record = run.record;
      record.insert(record.end(), 10, std::nan(""));
      return record;
    }
    sim::EpisodeConfig episode_config = setup_.episode;
    episode_config.gun = ballClassGun(setup_.ball_class, setup_.episode.gun);
    sim::Episode episode(episode_config);
    episode.reset(rng);
    if (ballClassStartsReturning(setup_.ball_class)) startReturning(episode);
    SimRobot robot(episode);
    const bool video = trial == setup_.vision.video_trial && !out_dir_.empty();
    VisionObserver observer(*vision_, rng(),
                            video ? out_dir_ + "/" + setup_.vision.video_file : std::string());
    policies::ProMPPolicy policy(model_, forecaster_, setup_.promp, rng());
    episode.setRobotDesired([&](double t) { return robot.desired(t); },
                          [&] { return robot.commandEnd(); });
    // Frames after the policy stopped observing are not rendered or detected: nothing reads them
    // (the judge sees the simulation itself). The video trial renders them all.
    episode.setFrameCallback([&](const sim::CameraFrame& f, const sim::World& w) {
      if (video || policy.observing()) observer.onFrame(f, w);
    });
    policy.reset(robot);
    StrokeProbe probe;
    while (episode.step()) {
      probe.observe(episode);
      observer.setNow(episode.world().time());
      policy.update(robot, observer);
    }
    TrialRecord record = trialRecord(episode, !policy.executed(), probe);
    record.push_back(policy.executed() ? policy.executedPlan().z_hit : std::nan(""));
    record.push_back(observer.frames() > 0 ? double(observer.positions()) / observer.frames()
                                           : std::nan(""));
    record.push_back(observer.positions() > 0 ? 100.0 * observer.meanErrorM() : std::nan(""));
    appendRefusal(policy, &record);
    return record;
  }

 private:
  Setup setup_;
  bool keep_out_ = true;
  int bootstrap_resamples_ = 0;
  int bootstrap_trials_ = 50;
  std::uint64_t bootstrap_seed_ = 0;
  DemoSet demos_;
  PreparedValues prepared_;  // the demonstrations' columns of the summary row
  std::shared_ptr<const policies::StrikingModel> model_;
  std::shared_ptr<const BallForecaster> forecaster_;
  std::shared_ptr<PolicyVision> vision_;
  std::string out_dir_;
};

TTLAB_REGISTER_EXPERIMENT(
    "table_tennis",
    "ProMP striking policy (Algorithm 5) learned from teacher demonstrations in MuJoCo: hit and "
    "success rates vs re-planning and hit-time prior (thesis table 2.3)",
    [](const Params& p) { return std::make_unique<TableTennis>(p); });

}  // namespace
}  // namespace ttlab::experiments
