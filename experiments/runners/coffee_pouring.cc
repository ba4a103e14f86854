// experiments/runners/coffee_pouring.cc (`experiment: coffee_pouring`): the generalization
// experiment of the coffee task, thesis section 2.4.2, Algorithm 4 and table 2.2.
//
// The machine stands on a 59.4 x 42 cm (A2) target area in front of the arm (models/README.md).
// Training positions T1..T10: Lloyd's algorithm on the rectangle (core/sampling/lloyd.h, from
// `pattern_seed`), numbered farthest-first from the one nearest the centre; validation positions
// V1..V10: greedy farthest points from T over a 2 mm grid. Both are written to pattern.csv in the
// run's folder. A cell trains on T1..Tn (`demos: n`): the teacher (policies/coffee_teacher.h)
// pours once at each, its joint trajectory sampled at 100 Hz is a demonstration, and Algorithm 1
// (`learning:`) learns a ProMP over the 7 joints. Trial i places the machine at position
// i mod 20 (T1..T10, then V1..V10) plus a placement error (sd `placement_sd_m` per axis); the
// cameras report the tracking ball (experiments/lab/coffee_vision.h, `vision.mode`: geometric,
// the ball projected into the scene's four cameras with pixel noise, consensus over `frames`
// frames, averaged; or rendered, one frame per camera through the 5x5 unit detector trained on
// `train_frames` rendered frames of this scene; plus isotropic noise `report_noise_m`); the arm starts at the teacher's start posture
// plus noise `start_sd_rad` per joint (the teacher's demonstrations start likewise). `policy:
// promp` conditions the ProMP (Algorithm 3) on the reported opening, twice — the scoop's aim
// points, the points the teacher holds above the chamber's centre, at the phase where the teacher
// holds the scoop upright above it and at the phase the pour posture is reached — and then in
// joint space on the start joints (phase 0); the mean trajectory goes to the 500 Hz controller.
// `policy: teacher` is the baseline: the teacher's own plan for the reported position.
//
// Metrics: success (every bean in the chamber `settle_s` after the primitive ends) on T1..Tn
// (training_success), on V1..V10 (validation_success) and on T(n+1)..T10 (other_training_success,
// which the thesis also tried); dangerous (an arm or spoon geom touched the table, grinder or
// machine); the beans' fraction in the chamber; the reported position's error; no_plan (the
// cameras found no ball, or the teacher no IK solution); unstable (MuJoCo reported a diverging
// step and reset the state: such a trial fails, as no bean is left in the chamber); simulated_s
// (the trial's simulated time, for speed: experiments/bench/coffee_bench.cc). NaN where a trial is
// not in the set.
#include <Eigen/Cholesky>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include "core/check.h"
#include "core/kinematics/wam_kinematics.h"
#include "core/promp/promp_learning.h"
#include "core/promp/promp_task_space.h"
#include "core/random.h"
#include "core/sampling/lloyd.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/experiment.h"
#include "experiments/lab/coffee_vision.h"
#include "policies/coffee_teacher.h"
#include "sim/arm_controller.h"
#include "sim/coffee_world.h"

namespace ttlab::experiments {
namespace {

constexpr int kPositions = 10;             // T1..T10 and V1..V10 (fig. 2.9)
constexpr double kAreaWidth_m = 0.594;     // A2, along W x
constexpr double kAreaHeight_m = 0.42;     // along W y
const Eigen::Vector3d kAreaCentre_W(0.0, -1.11, 0.75);  // on the table top (models/README.md)
const Eigen::Vector3d kGrinder_W(-0.48, -1.11, 0.75);
constexpr double kSampleRate_hz = 100.0;   // demonstrations

enum class CoffeePolicy { kProMP, kTeacher };

struct CoffeeConfig {
  CoffeePolicy policy = CoffeePolicy::kProMP;
  int demos = 2;
  LearningOptions learning;
  BasisConfig basis;
  policies::CoffeeTeacherConfig teacher;
  std::uint64_t pattern_seed = 1;
  std::uint64_t demo_seed = 1;
  double placement_sd_m = 0.005;
  double start_sd_rad = 0.02;
  double target_sd_m = 0.003;  // Sigma_x of Algorithm 3 (plus the reported noise's variance)
  double settle_s = 1.0;
  CoffeeVisionConfig vision;  // the machine's ball as the cameras report it
  int train_frames = 40;      // rendered vision: the detector's training frames
  std::uint64_t train_seed = 1;
};

CoffeeConfig readConfig(const Params& p) {
  CoffeeConfig c;
  c.policy = p.choice("policy", {"promp", "teacher"}, "promp") == "teacher" ? CoffeePolicy::kTeacher
                                                                           : CoffeePolicy::kProMP;
  c.demos = static_cast<int>(p.integer("demos", 2, 1, kPositions));
  c.learning.method = parseLearningMethod(
      p.choice("learning", {"map", "mle", "mle-blockdiag", "em-dirac", "lsm"}, "map"));
  const Params b = p.section("basis");
  c.basis.num_rbf = static_cast<int>(b.integer("num_rbf", 3, 0, 50));
  c.basis.rbf_width = b.number("rbf_width", 0.25, 1e-3, 10.0);
  c.basis.poly_degree = static_cast<int>(b.integer("poly_degree", 1, -1, 5));
  const Params t = p.section("teacher");
  c.teacher.aim_sd_m = t.number("aim_sd_m", c.teacher.aim_sd_m, 0.0, 0.1);
  c.teacher.height_sd_m = t.number("height_sd_m", c.teacher.height_sd_m, 0.0, 0.1);
  c.teacher.tilt_sd_rad = t.number("tilt_sd_rad", c.teacher.tilt_sd_rad, 0.0, 0.5);
  c.teacher.pour_height_m = t.number("pour_height_m", c.teacher.pour_height_m, 0.0, 0.3);
  c.teacher.lip_back_m = t.number("lip_back_m", c.teacher.lip_back_m, -0.05, 0.05);
  c.teacher.pour_drop_m = t.number("pour_drop_m", c.teacher.pour_drop_m, 0.0, 0.1);
  c.teacher.tilt_rad = t.number("tilt_rad", c.teacher.tilt_rad, 0.5, 3.0);
  c.pattern_seed = static_cast<std::uint64_t>(p.integer("pattern_seed", 1, 0));
  c.demo_seed = static_cast<std::uint64_t>(p.integer("demo_seed", 1, 0));
  c.placement_sd_m = p.number("placement_sd_m", c.placement_sd_m, 0.0, 0.05);
  c.start_sd_rad = p.number("start_sd_rad", c.start_sd_rad, 0.0, 0.2);
  c.target_sd_m = p.number("target_sd_m", c.target_sd_m, 1e-4, 0.1);
  c.settle_s = p.number("settle_s", c.settle_s, 0.0, 10.0);
  const Params v = p.section("vision");
  const std::string mode = v.choice("mode", {"geometric", "rendered", "truth"}, "geometric");
  c.vision.mode = mode == "rendered" ? CoffeeVision::kRendered
                  : mode == "truth"  ? CoffeeVision::kTruth
                                     : CoffeeVision::kGeometric;
  c.vision.pixel_noise_px = v.number("pixel_noise_px", c.vision.pixel_noise_px, 0.0, 50.0);
  c.vision.frames = static_cast<int>(v.integer("frames", c.vision.frames, 1, 1000));
  c.vision.report_noise_m = v.number("report_noise_m", c.vision.report_noise_m, 0.0, 0.2);
  c.train_frames = static_cast<int>(v.integer("train_frames", c.train_frames, 1, 100000));
  c.train_seed = static_cast<std::uint64_t>(v.integer("train_seed", 1, 0));
  return c;
}

// T (first 10 columns) and V (next 10) on the table top, W frame.
Eigen::Matrix3Xd pattern(std::uint64_t seed) {
  std::mt19937_64 rng = makeRng(seed, {0x11071});
  const Eigen::Matrix2Xd t = lloydRectangle(kAreaWidth_m, kAreaHeight_m, kPositions, rng);
  Eigen::Index centre = 0;
  (t.colwise() - Eigen::Vector2d(0.5 * kAreaWidth_m, 0.5 * kAreaHeight_m))
      .colwise()
      .squaredNorm()
      .minCoeff(&centre);
  const Eigen::VectorXi order = farthestFirstOrder(t, static_cast<int>(centre));
  const Eigen::Matrix2Xd v = farthestPoints(t, kAreaWidth_m, kAreaHeight_m, kPositions, 297);
  Eigen::Matrix3Xd out(3, 2 * kPositions);
  const Eigen::Vector3d corner = kAreaCentre_W - Eigen::Vector3d(0.5 * kAreaWidth_m, 0.5 * kAreaHeight_m, 0);
  for (int k = 0; k < kPositions; ++k) {
    out.col(k) = corner + Eigen::Vector3d(t(0, order[k]), t(1, order[k]), 0.0);
    out.col(kPositions + k) = corner + Eigen::Vector3d(v(0, k), v(1, k), 0.0);
  }
  return out;
}

// A joint trajectory sampled at the controller's 500 Hz, for `duration_s`.
struct Plan {
  std::vector<sim::DesiredJoints> ticks;
};

Plan planFromProMP(const ProMP& promp, double duration_s, double dt_s) {
  Plan plan;
  const int n = static_cast<int>(std::lround(duration_s / dt_s)) + 1;
  plan.ticks.resize(n);
  for (int i = 0; i < n; ++i) {
    const double z = std::min(1.0, i * dt_s / duration_s);
    plan.ticks[i].q_rad = promp.basisMatrix(z, Derivative::kPosition, duration_s) * promp.meanWeights();
    plan.ticks[i].qd_radps = promp.basisMatrix(z, Derivative::kVelocity, duration_s) * promp.meanWeights();
    plan.ticks[i].qdd_radps2 =
        promp.basisMatrix(z, Derivative::kAcceleration, duration_s) * promp.meanWeights();
  }
  return plan;
}

Plan planFromPour(const policies::CoffeePour& pour, double dt_s) {
  Plan plan;
  const int n = static_cast<int>(std::lround(pour.duration() / dt_s)) + 1;
  plan.ticks.resize(n);
  for (int i = 0; i < n; ++i) {
    const policies::JointSample s = pour.sample(i * dt_s);
    plan.ticks[i] = {s.q_rad, s.qd_radps, s.qdd_radps2};
  }
  return plan;
}

class CoffeePouring final : public Experiment {
 public:
  explicit CoffeePouring(const Params& p) : c_(readConfig(p)) {}

  std::vector<MetricSpec> metrics() const override {
    using K = MetricSpec::Kind;
    return {{"training_success", K::kRate},      {"validation_success", K::kRate},
            {"other_training_success", K::kRate}, {"dangerous", K::kRate},
            {"beans_in_chamber", K::kMean},       {"report_error_mm", K::kMean},
            {"no_plan", K::kRate},                {"unstable", K::kRate},
            {"simulated_s", K::kMean}};
  }

  void setOutputDirectory(const std::string& dir) override { out_dir_ = dir; }

  void prepare(std::mt19937_64&) override {
    positions_ = pattern(c_.pattern_seed);
    if (!out_dir_.empty()) writePattern();
    sim::CoffeeWorld world;
    lip_in_flange_ = world.lipInFlange();
    teacher_ = std::make_unique<policies::CoffeeTeacher>(policies::coffeeTeacherArm(lip_in_flange_),
                                                         c_.teacher);
    opening_offset_ = world.chamberOpening() - world.machineOrigin();
    ball_offset_ = world.machineBallOffset();
    if (c_.vision.mode == CoffeeVision::kRendered) classifier_ = detector();
    if (c_.policy == CoffeePolicy::kProMP) learn();
  }

  PreparedValues preparedValues() const override { return {{"demos_used", demos_used_}}; }
  void restorePrepared(const PreparedValues& values) override {
    for (const auto& [k, v] : values) {
      if (k == "demos_used") demos_used_ = v;
    }
  }

  TrialRecord runTrial(std::int64_t trial, std::mt19937_64& rng) const override;

  std::vector<ResultRow> aggregate(const std::vector<TrialRecord>& trials) const override {
    std::vector<ResultRow> rows = Experiment::aggregate(trials);
    for (ResultRow& row : rows) row.add("demos_used", demos_used_);
    return rows;
  }

 private:
  void learn();
  void writePattern() const;
  vision::BallClassifier detector() const;
  // Where the arm is when a pour starts, demonstrated or executed: near the teacher's start
  // posture (sd start_sd_rad per joint), as an arm moved there by hand or by the last primitive.
  sim::ArmVector startJoints(std::mt19937_64& rng) const;
  std::optional<Plan> planProMP(const Eigen::Vector3d& opening_W, const sim::ArmVector& q_start) const;

  CoffeeConfig c_;
  std::string out_dir_;
  Eigen::Matrix3Xd positions_;
  Eigen::Vector3d lip_in_flange_, opening_offset_, ball_offset_;
  std::unique_ptr<policies::CoffeeTeacher> teacher_;
  std::optional<vision::BallClassifier> classifier_;
  std::optional<ProMP> promp_;
  double demos_used_ = 0.0;
};

sim::ArmVector CoffeePouring::startJoints(std::mt19937_64& rng) const {
  std::normal_distribution<double> n01(0.0, 1.0);
  sim::ArmVector q = teacher_->startJoints();
  for (int j = 0; j < sim::kArmDofs; ++j) q[j] += c_.start_sd_rad * n01(rng);
  return q;
}

// The rendered vision's detector, trained once per process for each (train_frames, train_seed):
// the cells of a sweep share it.
vision::BallClassifier CoffeePouring::detector() const {
  static std::mutex mutex;
  static std::map<std::pair<int, std::uint64_t>, vision::BallClassifier> trained;
  const std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_pair(c_.train_frames, c_.train_seed);
  if (const auto it = trained.find(key); it != trained.end()) return it->second;
  CoffeeDetectorTraining scene;
  scene.frames = c_.train_frames;
  scene.p_WAreaCentre = kAreaCentre_W;
  scene.width_m = kAreaWidth_m;
  scene.height_m = kAreaHeight_m;
  scene.p_WGrinder = kGrinder_W;
  scene.q_arm_rad = teacher_->startJoints();
  std::mt19937_64 rng = makeRng(c_.train_seed, {0xC0FFEE});
  return trained.emplace(key, trainCoffeeDetector(scene, rng)).first->second;
}

// Every cell's prepare() writes the same pattern, possibly two at once: each write is whole.
void CoffeePouring::writePattern() const {
  std::ostringstream f;
  f << "name,x_m,y_m\n";
  for (int k = 0; k < 2 * kPositions; ++k) {
    f << (k < kPositions ? "T" : "V") << (k % kPositions + 1) << ',' << positions_(0, k) << ','
      << positions_(1, k) << '\n';
  }
  writeFileAtomically(out_dir_ + "/pattern.csv", f.str());
}

void CoffeePouring::learn() {
  std::vector<Demonstration> demos;
  const double dt = 1.0 / kSampleRate_hz;
  const double T = c_.teacher.duration_s;
  const int samples = static_cast<int>(std::lround(T / dt)) + 1;
  for (int k = 0; k < c_.demos; ++k) {
    // Demonstration k depends on (demo_seed, k) only: cells with more demos extend the same set.
    std::mt19937_64 rng = makeRng(c_.demo_seed, {0xDE70, static_cast<std::uint64_t>(k)});
    const auto pour = teacher_->plan(positions_.col(k) + opening_offset_, startJoints(rng), rng);
    if (!pour) continue;
    Demonstration d;
    d.t_s.resize(samples);
    d.y.resize(samples, sim::kArmDofs);
    for (int i = 0; i < samples; ++i) {
      d.t_s[i] = std::min(T, i * dt);
      d.y.row(i) = pour->sample(d.t_s[i]).q_rad.transpose();
    }
    demos.push_back(std::move(d));
  }
  demos_used_ = static_cast<double>(demos.size());
  if (demos.empty()) return;
  promp_ = learnProMP(BasisFunctions(c_.basis), demos, c_.learning);
}

std::optional<Plan> CoffeePouring::planProMP(const Eigen::Vector3d& opening_W,
                                             const sim::ArmVector& q_start) const {
  if (!promp_) return std::nullopt;
  const double T = c_.teacher.duration_s;
  ProMP adapted = *promp_;
  // Two task points of the scoop (frame 7) that the teacher holds over the opening's centre:
  // while upright (phase approach_end, pour_height_m above the opening) the lip moved lip_back_m
  // along the lip wall's outward normal (+y); in the pour posture (phase tilt_end, tilted by
  // tilt_rad about z, pour_drop_m lower) the lip moved lip_back_m along the same world direction,
  // (sin, cos, 0) of the mean tilt in frame 7. Algorithm 3 conditions on each in turn.
  const policies::CoffeeTeacherConfig& t = c_.teacher;
  const double var =
      c_.target_sd_m * c_.target_sd_m + c_.vision.report_noise_m * c_.vision.report_noise_m;
  struct AimPoint {
    double z;
    Eigen::Vector3d offset_7;
    double height_m;
  };
  const AimPoint points[] = {
      {t.approach_end, Eigen::Vector3d(0.0, t.lip_back_m, 0.0), t.pour_height_m},
      {t.tilt_end, t.lip_back_m * Eigen::Vector3d(std::sin(t.tilt_rad), std::cos(t.tilt_rad), 0.0),
       t.pour_height_m - t.pour_drop_m}};
  TaskSpaceWorkspace ws;
  for (const AimPoint& point : points) {
    WamKinematicsConfig kin = policies::coffeeTeacherArm(lip_in_flange_).kinematics;
    kin.X_7T.translation() += point.offset_7;
    conditionTaskSpace(adapted, WamKinematics(kin), point.z,
                       opening_W + Eigen::Vector3d(0.0, 0.0, point.height_m),
                       var * Eigen::Matrix3d::Identity(), ws, adapted);
  }
  // Last, as the thesis orders it (section 2.4.3, Algorithm 5): the adapted pour starts at the
  // current joints.
  return planFromProMP(adapted.conditionedJoint(0.0, Derivative::kPosition, T, q_start), T, 0.002);
}

TrialRecord CoffeePouring::runTrial(std::int64_t trial, std::mt19937_64& rng) const {
  const int p = static_cast<int>(trial % (2 * kPositions));
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::Vector3d machine_W =
      positions_.col(p) + c_.placement_sd_m * Eigen::Vector3d(n01(rng), n01(rng), 0.0);
  const sim::ArmVector q_start = startJoints(rng);

  sim::CoffeeWorld world;
  world.reset(q_start, machine_W, kGrinder_W, rng);
  const auto ball =
      observeMachineBall(c_.vision, world, rng, classifier_ ? &*classifier_ : nullptr);
  std::optional<Plan> plan;
  double report_error_mm = std::numeric_limits<double>::quiet_NaN();
  if (ball) {
    report_error_mm = 1e3 * (*ball - world.machineBallPosition()).norm();
    const Eigen::Vector3d opening = *ball - ball_offset_ + opening_offset_;
    if (c_.policy == CoffeePolicy::kTeacher) {
      const auto pour = teacher_->plan(opening, q_start, rng);
      if (pour) plan = planFromPour(*pour, 0.002);
    } else {
      plan = planProMP(opening, q_start);
    }
  }
  bool dangerous = false;
  if (plan) {
    sim::ArmController controller(world.model(), world.arm());
    const double end_s = c_.teacher.duration_s + c_.settle_s;
    const int steps = static_cast<int>(std::lround(end_s / world.timestep()));
    const int per_tick = static_cast<int>(std::lround(0.002 / world.timestep()));
    for (int s = 0; s < steps; ++s) {
      if (s % per_tick == 0) {
        const std::size_t tick = std::min<std::size_t>(s / per_tick, plan->ticks.size() - 1);
        controller.update(world.model(), world.data(), plan->ticks[tick]);
      }
      world.step();
      dangerous = dangerous || world.armTouchesObstacle();
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double success = plan && world.beansInChamber() == world.numBeans() ? 1.0 : 0.0;
  const bool training = p < c_.demos;
  const bool validation = p >= kPositions;
  return {training ? success : nan,
          validation ? success : nan,
          (!training && !validation) ? success : nan,
          dangerous ? 1.0 : 0.0,
          plan ? static_cast<double>(world.beansInChamber()) / world.numBeans() : 0.0,
          report_error_mm,
          plan ? 0.0 : 1.0,
          world.warningCount() > 0 ? 1.0 : 0.0,
          world.time()};
}

TTLAB_REGISTER_EXPERIMENT("coffee_pouring",
                          "Pouring beans into the chamber at trained and new positions (thesis "
                          "table 2.2, Algorithm 4)",
                          [](const Params& p) { return std::make_unique<CoffeePouring>(p); });

}  // namespace
}  // namespace ttlab::experiments
