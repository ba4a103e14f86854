#include "experiments/lab/coffee_task.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/kinematics/wam_kinematics.h"
#include "core/promp/promp_task_space.h"
#include "core/random.h"
#include "experiments/lab/consensus_config.h"

namespace ttlab::experiments {
namespace {

constexpr double kSampleRate_hz = 100.0;  // demonstrations
constexpr double kControlDt_s = 0.002;    // the 500 Hz controller

void readPour(const Params& t, policies::CoffeeTeacherConfig* c) {
  c->pour_height_m = t.number("pour_height_m", c->pour_height_m, 0.0, 0.2);
  c->lip_back_m = t.number("lip_back_m", c->lip_back_m, 0.0, 0.1);
  c->aim_sd_m = t.number("aim_sd_m", c->aim_sd_m, 0.0, 0.1);
  c->height_sd_m = t.number("height_sd_m", c->height_sd_m, 0.0, 0.1);
  c->tilt_sd_rad = t.number("tilt_sd_rad", c->tilt_sd_rad, 0.0, 0.5);
}

std::vector<sim::DesiredJoints> ticksOf(const policies::PrimitiveMotion& m) {
  const int n = static_cast<int>(std::lround(m.duration_s / kControlDt_s)) + 1;
  std::vector<sim::DesiredJoints> ticks(n);
  for (int i = 0; i < n; ++i) {
    const policies::JointSample s = m.sample(i * kControlDt_s);
    ticks[i] = {s.q_rad, s.qd_radps, s.qdd_radps2};
  }
  return ticks;
}

std::vector<sim::DesiredJoints> ticksOf(const ProMP& promp, double duration_s) {
  const int n = static_cast<int>(std::lround(duration_s / kControlDt_s)) + 1;
  std::vector<sim::DesiredJoints> ticks(n);
  for (int i = 0; i < n; ++i) {
    const double z = std::min(1.0, i * kControlDt_s / duration_s);
    const Eigen::VectorXd& w = promp.meanWeights();
    ticks[i].q_rad = promp.basisMatrix(z, Derivative::kPosition, duration_s) * w;
    ticks[i].qd_radps = promp.basisMatrix(z, Derivative::kVelocity, duration_s) * w;
    ticks[i].qdd_radps2 = promp.basisMatrix(z, Derivative::kAcceleration, duration_s) * w;
  }
  return ticks;
}

Demonstration sampled(const policies::PrimitiveMotion& m) {
  const double dt = 1.0 / kSampleRate_hz;
  const int samples = static_cast<int>(std::lround(m.duration_s / dt)) + 1;
  Demonstration d;
  d.t_s.resize(samples);
  d.y.resize(samples, sim::kArmDofs);
  for (int i = 0; i < samples; ++i) {
    d.t_s[i] = std::min(m.duration_s, i * dt);
    d.y.row(i) = m.sample(d.t_s[i]).q_rad.transpose();
  }
  return d;
}

}  // namespace

CoffeeTaskConfig readCoffeeTaskConfig(const Params& p) {
  CoffeeTaskConfig c;
  c.policy = p.choice("policy", {"promp", "teacher"}, "promp") == "teacher"
                 ? CoffeeTaskPolicy::kTeacher
                 : CoffeeTaskPolicy::kProMP;
  c.demos = static_cast<int>(p.integer("demos", c.demos, 1, 50));
  c.demo_seed = static_cast<std::uint64_t>(p.integer("demo_seed", 1, 0));
  c.learning.method = parseLearningMethod(
      p.choice("learning", {"map", "mle", "mle-blockdiag", "em-dirac", "lsm"}, "map"));
  const Params b = p.section("basis");
  c.basis.num_rbf = static_cast<int>(b.integer("num_rbf", c.basis.num_rbf, 0, 80));
  c.basis.rbf_width = b.number("rbf_width", c.basis.rbf_width, 1e-3, 10.0);
  c.basis.poly_degree = static_cast<int>(b.integer("poly_degree", c.basis.poly_degree, -1, 5));
  const Params t = p.section("teacher");
  readPour(t.section("pour_beans"), &c.teacher.beans);
  readPour(t.section("pour_grounds"), &c.teacher.grounds);
  const Params place = t.section("place");
  c.teacher.place.aim_sd_m = place.number("aim_sd_m", c.teacher.place.aim_sd_m, 0.0, 0.1);
  c.teacher.place.height_sd_m = place.number("height_sd_m", c.teacher.place.height_sd_m, 0.0, 0.1);
  c.teacher.place.below_exit_m =
      place.number("below_exit_m", c.teacher.place.below_exit_m, 0.03, 0.15);
  c.teacher.place.untilt_rise_m =
      place.number("untilt_rise_m", c.teacher.place.untilt_rise_m, 0.0, 0.2);
  const Params g = p.section("grinder");
  c.grinder.grind_delay_s = g.number("grind_delay_s", c.grinder.grind_delay_s, 0.0, 5.0);
  c.grinder.release_interval_s =
      g.number("release_interval_s", c.grinder.release_interval_s, 0.04, 1.0);
  c.grinder_W = readVector3(p, "grinder_m", c.grinder_W);
  c.machine_W = readVector3(p, "machine_m", c.machine_W);
  c.demo_spread_m = p.number("demo_spread_m", c.demo_spread_m, 0.0, 0.1);
  c.placement_sd_m = p.number("placement_sd_m", c.placement_sd_m, 0.0, 0.05);
  c.start_sd_rad = p.number("start_sd_rad", c.start_sd_rad, 0.0, 0.2);
  c.target_sd_m = p.number("target_sd_m", c.target_sd_m, 1e-4, 0.1);
  c.settle_s = p.number("settle_s", c.settle_s, 0.0, 10.0);
  const Params v = p.section("vision");
  c.vision.mode = v.choice("mode", {"geometric", "truth"}, "geometric") == "truth"
                      ? CoffeeVision::kTruth
                      : CoffeeVision::kGeometric;
  c.vision.pixel_noise_px = v.number("pixel_noise_px", c.vision.pixel_noise_px, 0.0, 50.0);
  c.vision.frames = static_cast<int>(v.integer("frames", c.vision.frames, 1, 1000));
  c.vision.report_noise_m = v.number("report_noise_m", c.vision.report_noise_m, 0.0, 0.2);
  return c;
}

sim::CoffeeWorldConfig CoffeeTask::worldConfig() const {
  sim::CoffeeWorldConfig w;
  w.scene_file = "coffee_task.xml";
  w.grinder = c_.grinder;
  return w;
}

CoffeeTask::CoffeeTask(const CoffeeTaskConfig& config) : c_(config) {
  sim::CoffeeWorld world(worldConfig());
  std::mt19937_64 rng(0);  // the beans' jitter only; not used below
  world.reset(sim::ArmVector::Zero(), c_.machine_W, c_.grinder_W, rng);
  lip_in_flange_ = world.lipInFlange();
  bowl_in_flange_ = world.bowlInFlange();
  hopper_offset_ = world.grinder()->hopperTop(world.data()) - c_.grinder_W;
  spout_offset_ = world.grinder()->spoutExit(world.data()) - c_.grinder_W;
  opening_offset_ = world.chamberOpening() - world.machineOrigin();
  ball_offset_ = world.machineBallOffset();
  teacher_ =
      std::make_unique<policies::CoffeeTaskTeacher>(lip_in_flange_, bowl_in_flange_, c_.teacher);
  if (c_.policy == CoffeeTaskPolicy::kProMP) learn();
}

double CoffeeTask::duration() const {
  const policies::CoffeeTaskTeacherConfig& t = c_.teacher;
  return t.beans.duration_s + t.place.duration_s + t.grounds.duration_s + c_.settle_s;
}

CoffeeTask::Placement CoffeeTask::drawPlacement(double spread_m, std::mt19937_64& rng) const {
  std::normal_distribution<double> n01(0.0, 1.0);
  Placement at;
  at.grinder_W = c_.grinder_W + spread_m * Eigen::Vector3d(n01(rng), n01(rng), 0.0);
  at.machine_W = c_.machine_W + spread_m * Eigen::Vector3d(n01(rng), n01(rng), 0.0);
  at.q_start = teacher_->startJoints();
  for (int j = 0; j < sim::kArmDofs; ++j) at.q_start[j] += c_.start_sd_rad * n01(rng);
  return at;
}

void CoffeeTask::learn() {
  std::array<std::vector<Demonstration>, kCoffeeSteps> demos;
  // Frame 7 of the arm (no task point): where each demonstration held the scoop at a target.
  WamKinematicsConfig flange = policies::coffeeTeacherArm(Eigen::Vector3d::Zero()).kinematics;
  const WamKinematics fk(flange);
  for (int s = 0; s < kCoffeeSteps; ++s) {
    task_points_[s].assign(targetsOf(s, Targets{}).size(), Eigen::Vector3d::Zero());
  }
  for (int k = 0; k < c_.demos; ++k) {
    // Demonstration k depends on (demo_seed, k) only: more demos extend the same set.
    std::mt19937_64 rng = makeRng(c_.demo_seed, {0xC0FFEE, static_cast<std::uint64_t>(k)});
    // The demonstrator's arm rests a little differently each time, as the trials' does: without
    // it the primitives have no variance at phase 0 and joint-space conditioning on a start a
    // few hundredths of a radian off throws the weights far away.
    const Placement at = drawPlacement(c_.demo_spread_m, rng);
    const Eigen::Vector3d& grinder = at.grinder_W;
    const Eigen::Vector3d& machine = at.machine_W;
    const policies::RobotJoints& q_start = at.q_start;
    const auto demo = teacher_->demonstrate(grinder + hopper_offset_, grinder + spout_offset_,
                                            machine + opening_offset_, q_start, rng);
    if (!demo) continue;
    const Targets placed{grinder + hopper_offset_, grinder + spout_offset_,
                         machine + opening_offset_};
    const policies::PrimitiveMotion* motions[] = {&demo->pour_beans, &demo->place,
                                                  &demo->pour_grounds};
    for (int s = 0; s < kCoffeeSteps; ++s) {
      demos[s].push_back(sampled(*motions[s]));
      const std::vector<Target> goals = targetsOf(s, placed);
      for (std::size_t i = 0; i < goals.size(); ++i) {
        const Eigen::Isometry3d X_W7 =
            fk.forward(motions[s]->sample(goals[i].z * motions[s]->duration_s).q_rad);
        task_points_[s][i] += X_W7.linear().transpose() * (goals[i].p_W - X_W7.translation());
      }
    }
  }
  demos_used_ = static_cast<int>(demos[0].size());
  if (demos_used_ == 0)
    throw std::runtime_error("CoffeeTask: the teacher planned no demonstration");
  for (auto& points : task_points_) {
    for (Eigen::Vector3d& p : points) p /= demos_used_;
  }
  for (int s = 0; s < kCoffeeSteps; ++s) {
    promps_[s] = learnProMP(BasisFunctions(c_.basis), demos[s], c_.learning);
  }
}

double CoffeeTask::stepDuration(int step) const {
  const policies::CoffeeTaskTeacherConfig& t = c_.teacher;
  return step == 0 ? t.beans.duration_s : step == 1 ? t.place.duration_s : t.grounds.duration_s;
}

std::vector<CoffeeTask::Target> CoffeeTask::targetsOf(int step, const Targets& t) const {
  if (step == 1) {
    // The bowl point where the teacher puts it: the approach point, under the spout through the
    // hold, and risen at the end.
    const policies::CoffeePlaceConfig& c = c_.teacher.place;
    const Eigen::Vector3d under = teacher_->underSpout(t.spout_exit);
    const Eigen::Vector3d approach = teacher_->approachPoint(under);
    return {{c.approach_end, approach},
            {c.arrive_end, under},
            {c.leave_start, under},
            {1.0, approach + Eigen::Vector3d(0.0, 0.0, c.rise_m)}};
  }
  // The pours: pour_height_m above the opening, upright and at the pour posture.
  const policies::CoffeeTeacherConfig& c = step == 0 ? c_.teacher.beans : c_.teacher.grounds;
  const Eigen::Vector3d target =
      (step == 0 ? t.hopper_top : t.opening) + Eigen::Vector3d(0.0, 0.0, c.pour_height_m);
  return {{c.approach_end, target}, {c.tilt_end, target}};
}

std::vector<sim::DesiredJoints> CoffeeTask::conditioned(int step, const Targets& targets,
                                                        const sim::ArmVector& q_now) const {
  const double T = stepDuration(step);
  ProMP adapted = promps_[step]->conditionedJoint(0.0, Derivative::kPosition, T, q_now);
  const double report_var = step == 2 ? c_.vision.report_noise_m * c_.vision.report_noise_m : 0.0;
  const double var = c_.target_sd_m * c_.target_sd_m + report_var;
  const std::vector<Target> goals = targetsOf(step, targets);
  TaskSpaceWorkspace ws;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    WamKinematicsConfig kin = policies::coffeeTeacherArm(task_points_[step][i]).kinematics;
    conditionTaskSpace(adapted, WamKinematics(kin), goals[i].z, goals[i].p_W,
                       var * Eigen::Matrix3d::Identity(), ws, adapted);
  }
  return ticksOf(adapted, T);
}

std::optional<std::vector<sim::DesiredJoints>> CoffeeTask::plan(int step, const Targets& targets,
                                                                const sim::ArmVector& q_now,
                                                                std::mt19937_64& rng) const {
  if (c_.policy == CoffeeTaskPolicy::kProMP) return conditioned(step, targets, q_now);
  std::optional<policies::PrimitiveMotion> motion;
  if (step == 1) {
    const auto path = teacher_->planPlace(targets.spout_exit, q_now, &rng);
    if (path) motion = policies::motionOf(*path);
  } else {
    const auto pour = step == 0 ? teacher_->beansTeacher().plan(targets.hopper_top, q_now, rng)
                                : teacher_->planGroundsPour(targets.opening, q_now, &rng);
    if (pour) motion = policies::motionOf(*pour);
  }
  if (!motion) return std::nullopt;
  return ticksOf(*motion);
}

CoffeeTaskOutcome CoffeeTask::run(
    sim::CoffeeWorld& world, std::mt19937_64& rng,
    const std::function<void(const sim::CoffeeWorld&)>& after_step) const {
  const Placement at = drawPlacement(c_.placement_sd_m, rng);
  const Eigen::Vector3d& machine_W = at.machine_W;
  world.reset(at.q_start, machine_W, at.grinder_W, rng);
  sim::CoffeeGrinder& grinder = *world.grinder();
  CoffeeTaskOutcome out;
  out.beans = world.numBeans();
  out.report_error_mm = std::numeric_limits<double>::quiet_NaN();
  const auto ball = observeMachineBall(c_.vision, world, rng);
  if (ball) out.report_error_mm = 1e3 * (*ball - world.machineBallPosition()).norm();
  const Targets targets{
      at.grinder_W + hopper_offset_, at.grinder_W + spout_offset_,
      ball ? Eigen::Vector3d(*ball - ball_offset_ + opening_offset_) : Eigen::Vector3d::Zero()};
  out.planned = ball.has_value();
  sim::ArmController controller(world.model(), world.arm());
  const int per_tick = static_cast<int>(std::lround(kControlDt_s / world.timestep()));
  const policies::CoffeePlaceConfig& place = c_.teacher.place;
  for (int step = 0; step < kCoffeeSteps && out.planned; ++step) {
    const auto ticks = plan(step, targets, world.armQ(), rng);
    if (!ticks) {
      out.planned = false;
      break;
    }
    const double T = stepDuration(step);
    const double end_s = T + (step == kCoffeeSteps - 1 ? c_.settle_s : 0.0);
    const int steps = static_cast<int>(std::lround(end_s / world.timestep()));
    for (int s = 0; s < steps; ++s) {
      if (s % per_tick == 0) {
        const std::size_t tick = std::min<std::size_t>(s / per_tick, ticks->size() - 1);
        controller.update(world.model(), world.data(), (*ticks)[tick]);
      }
      const double phase = s * world.timestep() / T;
      grinder.setCranking(step == 1 && phase >= place.arrive_end && phase < place.leave_start);
      world.step();
      out.dangerous[step] = out.dangerous[step] || world.armTouchesObstacle();
      if (after_step) after_step(world);
    }
    judge(step, world, &out);
    out.steps_run = step + 1;
  }
  grinder.setCranking(false);
  out.unstable = world.warningCount() > 0;
  return out;
}

void CoffeeTask::judge(int step, const sim::CoffeeWorld& world, CoffeeTaskOutcome* out) const {
  const sim::CoffeeGrinder& grinder = *world.grinder();
  const auto count = [&](sim::BeanPlace place) {
    int n = 0;
    for (int k = 0; k < grinder.groundsReleased(); ++k) {
      n += world.placeOf(grinder.groundsPosition(world.data(), k)) == place;
    }
    return n;
  };
  out->beans_ground = grinder.beansGround();
  out->grounds_released = grinder.groundsReleased();
  if (step == 0) {
    out->success[0] = out->beans_ground == out->beans;
  } else if (step == 1) {
    out->grounds_in_spoon = count(sim::BeanPlace::kSpoon);
    out->success[1] = out->grounds_released > 0 &&
                      out->grounds_released == c_.grinder.grounds_per_bean * out->beans_ground &&
                      out->grounds_in_spoon == out->grounds_released;
  } else {
    out->grounds_in_chamber = count(sim::BeanPlace::kChamber);
    out->success[2] = out->grounds_released > 0 && out->grounds_in_chamber == out->grounds_released;
  }
}

}  // namespace ttlab::experiments
