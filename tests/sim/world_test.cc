// Tests for sim/world.h.
#include "sim/world.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "core/random.h"
#include "core/kinematics/wam_kinematics.h"
#include "tests/sim/mujoco_fixture.h"

namespace ttlab::sim {
namespace {

using Eigen::Vector3d;

class WorldTest : public MujocoTest {};

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Standard DH (libbarrett wam7), written out independently of the MJCF.
Eigen::Isometry3d dhFlange(const ArmVector& q) {
  const double d[7] = {0, 0, 0.55, 0, 0.30, 0, 0.0609};
  const double a[7] = {0, 0, 0.045, -0.045, 0, 0, 0};
  const double alpha[7] = {-M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, 0};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 7; ++i) {
    Eigen::Isometry3d A = Eigen::Isometry3d::Identity();
    A.rotate(Eigen::AngleAxisd(q[i], Vector3d::UnitZ()));
    A.translate(Vector3d(a[i], 0, d[i]));
    A.rotate(Eigen::AngleAxisd(alpha[i], Vector3d::UnitX()));
    T = T * A;
  }
  return T;
}

TEST_F(WorldTest, LoadsTheSceneWithNamedParts) {
  World world;
  const mjModel* m = world.model();
  EXPECT_EQ(m->nu, 14);
  EXPECT_EQ(m->ncam, 4);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.001);
  EXPECT_NEAR(world.ballParams().mass_kg, 0.0027, 1e-12);
  EXPECT_NEAR(world.ballParams().radius_m, 0.020, 1e-12);
  // Thin shell inertia 2/3 m r^2 from ball.xml, not MuJoCo's solid 2/5.
  EXPECT_NEAR(world.ballParams().inertia_factor, 2.0 / 3.0, 1e-6);
  for (int a = 0; a < 2; ++a) {
    EXPECT_EQ(world.arm(a).torque_limit_nm, (ArmVector() << 150, 125, 40, 60, 5, 5, 2).finished());
    EXPECT_EQ(world.arm(a).q_min_rad, (ArmVector() << -2.6, -2.0, -2.8, -0.9, -4.76, -1.6, -3.0).finished());
    EXPECT_GE(world.arm(a).collision_geoms.size(), 8u);
  }
  // Home: the two rackets mirror each other through the net plane, ready at z ~ 1.04 m.
  const Vector3d ra = world.racketPose(0).translation();
  const Vector3d rb = world.racketPose(1).translation();
  EXPECT_NEAR(ra.y(), -rb.y(), 1e-9);
  EXPECT_NEAR(ra.z(), 1.04, 0.01);
  EXPECT_LT(ra.y(), -1.37);  // behind the table's end line
  EXPECT_EQ(world.warningCount(), 0);
}

TEST_F(WorldTest, CamerasCanBeReplacedThroughTheVirtualFileSystem) {
  WorldConfig config;
  std::string rig = "<mujoco><worldbody>";
  for (int i = 0; i < 8; ++i) {
    rig += "<camera name=\"rig" + std::to_string(i) + "\" pos=\"" + std::to_string(0.3 * i - 1.0) +
           " 0 3\" xyaxes=\"1 0 0 0 1 0\" fovy=\"45\"/>";
  }
  rig += "</worldbody></mujoco>";
  config.cameras_mjcf = rig;
  World world(config);
  EXPECT_EQ(world.model()->ncam, 8);
  EXPECT_GE(mj_name2id(world.model(), mjOBJ_CAMERA, "rig7"), 0);
  EXPECT_LT(mj_name2id(world.model(), mjOBJ_CAMERA, "cam0"), 0);
}

TEST_F(WorldTest, BadConfigsAreNamed) {
  WorldConfig config;
  config.timestep_s = 0.01;
  EXPECT_THAT([&] { World w(config); }, testing::ThrowsMessage<std::invalid_argument>(
                                            "World: timestep_s is 0.01, expected in (0, 0.005]"));
  config = WorldConfig{};
  config.cameras_mjcf = "<mujoco><worldbody><camera name=";
  EXPECT_THROW(World w(config), std::runtime_error);
}

TEST_F(WorldTest, ArmBIsArmAMirrored) {
  // wam_b.xml must stay the same arm as wam_a.xml: line by line equal after the prefix swap,
  // apart from the header comment and the base pose.
  std::istringstream a(readFile(defaultModelsDir() + "/wam_a.xml"));
  std::istringstream b(readFile(defaultModelsDir() + "/wam_b.xml"));
  std::string la, lb;
  int compared = 0;
  bool in_header = true;
  while (std::getline(a, la)) {
    ASSERT_TRUE(static_cast<bool>(std::getline(b, lb)));
    if (in_header) {
      in_header = la.find("-->") == std::string::npos;
      continue;
    }
    if (la.find("name=\"a_base\"") != std::string::npos) {
      EXPECT_EQ(lb, "    <body name=\"b_base\" pos=\"0 1.92 1.25\" quat=\"0.70710678 0 0 -0.70710678\">");
      continue;
    }
    std::string expected = la;
    for (const std::string key : {"name=\"", "joint=\""}) {
      for (size_t p = expected.find(key + "a_"); p != std::string::npos; p = expected.find(key + "a_", p)) {
        expected[p + key.size()] = 'b';
      }
    }
    EXPECT_EQ(lb, expected);
    ++compared;
  }
  EXPECT_GT(compared, 50);
}

TEST_F(WorldTest, MujocoKinematicsMatchesTheDhTable) {
  World world;
  std::mt19937_64 rng = makeRng(7, {1});
  for (int trial = 0; trial < 20; ++trial) {
    for (int a = 0; a < 2; ++a) {
      ArmVector q;
      for (int j = 0; j < kArmDofs; ++j) {
        std::uniform_real_distribution<double> u(world.arm(a).q_min_rad[j], world.arm(a).q_max_rad[j]);
        q[j] = u(rng);
      }
      world.setArmState(a, q, ArmVector::Zero());
      world.forward();
      const Eigen::Isometry3d X_BF = world.basePose(a).inverse() * world.flangePose(a);
      const Eigen::Isometry3d dh = dhFlange(q);
      // Both are exact rigid-body compositions: agreement to rounding (1e-9 m, 1e-9 rad).
      EXPECT_LT((X_BF.translation() - dh.translation()).norm(), 1e-9);
      EXPECT_LT((X_BF.linear() - dh.linear()).norm(), 1e-9);
    }
  }
}

// What a keep-out check knows of the scene: the racket's blade (6.74 cm half side, 5 mm half
// thickness along the face normal z) and handle in the blade frame, and the table top and net
// boxes, whose tops are the playing surface and the net's 15.25 cm.
TEST_F(WorldTest, RacketAndTableBoxesMatchTheModel) {
  World world;
  const std::vector<OrientedBox> racket = world.racketCollisionBoxes(0);
  ASSERT_EQ(racket.size(), 2u);
  bool blade = false;
  for (const OrientedBox& b : racket) {
    if (b.X_FB.translation().norm() > 1e-9) continue;  // the handle sits off the blade centre
    blade = true;
    // The blade's thin axis is the frame's z (the face normal); tolerance: rounding.
    const Eigen::Vector3d thin_R = b.X_FB.linear() * Vector3d::UnitX() * b.half_extents_m.x();
    EXPECT_NEAR(std::abs(thin_R.z()), 0.005, 1e-9);
    EXPECT_NEAR(b.half_extents_m.y(), 0.0674, 1e-12);
  }
  EXPECT_TRUE(blade);
  const std::vector<Eigen::AlignedBox3d> fixed = world.tableAndNetBoxes();
  ASSERT_EQ(fixed.size(), 2u);
  EXPECT_NEAR(fixed[0].max().z(), world.tableHeight(), 1e-12);
  EXPECT_NEAR(fixed[0].max().y(), 1.37, 1e-12);
  EXPECT_NEAR(fixed[1].max().z() - world.tableHeight(), 0.1525, 1e-12);
}

TEST_F(WorldTest, RacketPoseMatchesCoreWamKinematics) {
  // The MJCF against core/kinematics/wam_kinematics.h: same DH table, base from the model, racket offset
  // from the model; MuJoCo's racket pose must equal core's forward kinematics.
  World world;
  std::mt19937_64 rng = makeRng(7, {2});
  for (int a = 0; a < 2; ++a) {
    WamKinematicsConfig kc;
    kc.X_WB = world.basePose(a);
    kc.X_7T = world.flangeToRacket(a);
    // The racket blade centre lies 0.17 m out along the flange z axis, face normal along x_7.
    EXPECT_LT((kc.X_7T.translation() - Vector3d(0, 0, 0.17)).norm(), 1e-9);
    EXPECT_LT((kc.X_7T.linear().col(2) - Vector3d::UnitX()).norm(), 1e-6);
    const WamKinematics kin(kc);
    for (int trial = 0; trial < 20; ++trial) {
      ArmVector q;
      for (int j = 0; j < kArmDofs; ++j) {
        std::uniform_real_distribution<double> u(world.arm(a).q_min_rad[j], world.arm(a).q_max_rad[j]);
        q[j] = u(rng);
      }
      world.setArmState(a, q, ArmVector::Zero());
      world.forward();
      const Eigen::Isometry3d X_mujoco = world.racketPose(a);
      const Eigen::Isometry3d X_core = kin.forward(q);
      // Rigid compositions in double precision; the site euler is given to 8 digits (1e-7 rad).
      EXPECT_LT((X_mujoco.translation() - X_core.translation()).norm(), 1e-6);
      EXPECT_LT((X_mujoco.linear() - X_core.linear()).norm(), 1e-6);
    }
  }
}

TEST_F(WorldTest, DragAndLiftAccelerationsMatchTheFormulas) {
  WorldConfig config;
  config.impulse_contacts = false;
  World world(config);
  const double rho = 1.204, cd = 0.47, cm = 0.6, r = 0.02, mass = 0.0027;
  const double area = std::numbers::pi * r * r;
  const Vector3d g(0, 0, -9.81);
  for (const Vector3d& w : {Vector3d(0, 0, 0), Vector3d(-120, 30, 60), Vector3d(0, 0, 400)}) {
    BallState s;
    s.p_W = Vector3d(0.0, 0.0, 2.0);  // 1.2 m above the net: no contact
    s.v_W = Vector3d(1.5, -8.0, 2.5);
    s.w_W = w;
    world.setBall(s);
    world.step();
    const BallState after = world.ball();
    const Vector3d a_measured = (after.v_W - s.v_W) / world.timestep() - g;
    const Vector3d drag = -0.5 * rho * cd * area * s.v_W.norm() * s.v_W / mass;
    const Vector3d lift = 0.5 * rho * cm * area * r * w.cross(s.v_W) / mass;
    // The tolerance is 2%; MuJoCo's Euler step applies the force at the step's start
    // velocity, so the agreement is far tighter.
    EXPECT_LT((a_measured - drag - lift).norm(), 0.02 * (drag + lift).norm()) << w.transpose();
    EXPECT_LT((a_measured - drag - lift).norm(), 1e-6);
    // Spin is constant in flight.
    EXPECT_LT((after.w_W - w).norm(), 1e-9);
  }
}

// Steps until the first impact event on `surface`, at most max_steps. Returns the event and the
// ball state at the end of that step.
struct Impact {
  ContactEvent event;
  BallState end;
  bool found = false;
};
Impact stepToImpact(World& world, Surface surface, int max_steps) {
  Impact impact;
  for (int i = 0; i < max_steps; ++i) {
    world.step();
    for (const ContactEvent& e : world.stepEvents()) {
      if (e.surface == surface && !impact.found) {
        impact.event = e;
        impact.end = world.ball();
        impact.found = true;
      }
    }
    if (impact.found) break;
  }
  return impact;
}

// Ball state just before impact, propagated back from a flight state `steps_before` steps earlier
// in vacuum: gravity only, so the flight is an exact parabola.
TEST_F(WorldTest, TableBouncesFollowTheImpulseModel) {
  WorldConfig config;
  config.aerodynamics = false;
  World world(config);
  const double e = 0.876, mu = 0.25, r = 0.02, k = 2.0 / 3.0;
  struct Case {
    Vector3d v, w;
  };
  // Vertical, oblique sliding, oblique with backspin (rolling), topspin, sidespin.
  for (const Case& c : {Case{{0, 0, -3.0}, {0, 0, 0}}, Case{{0, 6.0, -2.0}, {0, 0, 0}},
                        Case{{0, 3.0, -4.0}, {40, 0, 0}}, Case{{1.0, 2.0, -3.5}, {-150, 20, 0}},
                        Case{{0.5, -4.0, -2.5}, {30, 60, 200}}}) {
    world.resetHome();
    BallState s;
    s.v_W = c.v;
    s.w_W = c.w;
    s.p_W = Vector3d(0.2, 0.3, 0.76 + r + 0.05);
    world.setBall(s);
    const Impact impact = stepToImpact(world, Surface::kTable, 200);
    ASSERT_TRUE(impact.found);
    // Incoming state at impact, from the exact parabola.
    const double tau = impact.event.t_s;
    const Vector3d v_in = c.v + Vector3d(0, 0, -9.81) * tau;
    EXPECT_NEAR(impact.event.p_WBall.z(), 0.76 + r, 1e-9);
    // Outgoing velocity from the end-of-step state, propagated back to the impact.
    const double rest = world.time() - tau;
    const Vector3d v_out = impact.end.v_W - Vector3d(0, 0, -9.81) * rest;
    const Vector3d w_out = impact.end.w_W;
    // The impulse model by hand: normal, then sliding or rolling friction on the contact slip.
    const Vector3d n(0, 0, 1), rc(0, 0, -r);
    const Vector3d slip = v_in + c.w.cross(rc) - v_in.dot(n) * n;
    const double jn = (1 + e) * -v_in.z();  // per unit mass
    const double j = std::min(mu * jn, slip.norm() * k / (1 + k));
    const Vector3d dv = slip.norm() > 0 ? Vector3d(-j * slip.normalized()) : Vector3d::Zero();
    const Vector3d v_expected = v_in + jn * n + dv;
    const Vector3d w_expected = c.w + rc.cross(dv) / (k * r * r);
    // 2% of the speed (spin) as the issue asks; the remaining error is rounding.
    EXPECT_NEAR(v_out.z() / -v_in.z(), e, 0.02 * e) << c.v.transpose();
    EXPECT_LT((v_out - v_expected).norm(), 0.02 * v_expected.norm()) << c.v.transpose();
    EXPECT_LT((w_out - w_expected).norm(), 0.02 * std::max(1.0, w_expected.norm())) << c.v.transpose();
    EXPECT_LT((v_out - v_expected).norm(), 1e-9) << v_out.transpose() << " / " << v_expected.transpose() << " in " << v_in.transpose() << " ev " << impact.event.before.v_W.transpose();
    // Exactly one table event, and the ball then leaves the table.
    int events = 0;
    for (int i = 0; i < 50; ++i) {
      world.step();
      events += static_cast<int>(world.stepEvents().size());
    }
    EXPECT_EQ(events, 0);
    EXPECT_GT(world.ball().p_W.z(), 0.76 + r + 0.01);
  }
  EXPECT_EQ(world.warningCount(), 0);
}

// Holds arm a still at home, the racket face pointing along +y (the table); returns the face normal.
struct RacketFrame {
  Vector3d center, normal;
};
RacketFrame racketFrame(World& world, int arm) {
  world.forward();
  const Eigen::Isometry3d X = world.racketPose(arm);
  return {X.translation(), X.linear().col(2)};
}

// Moves arm a kinematically with constant joint velocity qd from q0 (a test rig, not control).
void driveArm(World& world, int arm, const ArmVector& q0, const ArmVector& qd, double t) {
  world.setArmState(arm, q0 + qd * t, qd);
}

// Arm a's shot of trial 0, 1 or 2: fire at the blade centre against its normal, from 0.3 m:
// 24 m/s with an oblique component and spin (trial 1, 2), plus a swinging racket in trial 2.
struct RacketShot {
  BallState ball;
  ArmVector qd = ArmVector::Zero();
  Vector3d n_toward_ball;  // face side the ball comes from
};

RacketShot racketShot(const RacketFrame& f, int trial) {
  RacketShot shot;
  const Vector3d side = f.normal.cross(Vector3d::UnitZ()).normalized();
  const double n_side = f.normal.dot(Vector3d(0, -1, 0)) < 0 ? 1.0 : -1.0;
  shot.n_toward_ball = n_side * f.normal;
  Vector3d dir = -shot.n_toward_ball;
  if (trial >= 1) dir = (dir + 0.3 * side).normalized();
  shot.ball.v_W = 24.0 * dir;
  shot.ball.w_W = trial >= 1 ? Vector3d(50, -80, 120) : Vector3d::Zero();
  shot.ball.p_W = f.center - 0.3 * dir;
  if (trial == 2) {
    // Swing the elbow and wrist so the blade moves ~10 m/s along its normal towards a 14 m/s
    // ball (joints 4 and 6 move the blade centre 0.44 and 0.23 m/rad along the normal).
    shot.qd[3] = 15.0 * n_side;
    shot.qd[5] = 15.0 * n_side;
    shot.ball.v_W = 14.0 * dir;
    shot.ball.p_W = f.center - 0.1 * dir;
  }
  return shot;
}

// The racket face geom's linear and angular velocity and its position at the hit step's start.
struct FaceMotion {
  Vector3d v, w, p;
};

// The world's ball after the hit step equals the impulse model applied to the vacuum flight from
// `prev` (the last state before the hit), with the face's material velocity at the contact
// point, then flight to the end of the step.
void expectImpulseModelStep(const World& world, const BallState& prev, const ContactEvent& hit,
                            const FaceMotion& face, double dt, int trial) {
  const double t_start = world.time() - dt;
  const double tau = hit.t_s - t_start;
  const Vector3d g(0, 0, -9.81);
  BallState at = prev;
  at.p_W = prev.p_W + prev.v_W * tau + 0.5 * g * tau * tau;
  at.v_W = prev.v_W + g * tau;
  // The blade's material point met at the impact was at p_contact - u tau at the step's start.
  const Vector3d p_contact = at.p_W - 0.02 * hit.n_W;
  Vector3d u = face.v + face.w.cross(p_contact - face.p);
  u = face.v + face.w.cross(p_contact - u * tau - face.p);
  const BallState out = bounce(world.ballParams(), racketSurface(), at, hit.n_W, u).state;
  const double rest = dt - tau;
  const Vector3d v_end = out.v_W + g * rest;
  const BallState end = world.ball();
  // 2% of speed and spin as the issue asks (spin floor 1 rad/s for the spin-free trial).
  EXPECT_LT((end.v_W - v_end).norm(), 0.02 * v_end.norm()) << "dt " << dt << " trial " << trial;
  EXPECT_LT((end.w_W - out.w_W).norm(), 0.02 * std::max(1.0, out.w_W.norm()));
  // Tangential velocity relative to the racket, separately.
  const Vector3d vt_model = (v_end - u) - (v_end - u).dot(hit.n_W) * hit.n_W;
  const Vector3d vt_world = (end.v_W - u) - (end.v_W - u).dot(hit.n_W) * hit.n_W;
  EXPECT_LT((vt_world - vt_model).norm(), 0.02 * std::max(0.1, vt_model.norm()));
}

TEST_F(WorldTest, RacketHitsFollowTheImpulseModelWithoutTunnelling) {
  for (double dt : {0.001, 0.002}) {
    WorldConfig config;
    config.timestep_s = dt;
    config.aerodynamics = false;
    World world(config);
    const ArmVector q0 = world.armQ(0);
    for (int trial = 0; trial < 3; ++trial) {
      world.resetHome();
      const RacketShot shot = racketShot(racketFrame(world, 0), trial);
      const BallState& s = shot.ball;
      const ArmVector& qd = shot.qd;
      const Vector3d& n_toward_ball = shot.n_toward_ball;
      world.setBall(s);
      ContactEvent hit;
      bool found = false;
      BallState prev;
      Vector3d face_w, face_v, face_p;  // face geom's angular, linear velocity and position
      for (int i = 0; i < static_cast<int>(0.05 / dt) && !found; ++i) {
        driveArm(world, 0, q0, qd, world.time());
        world.forward();
        prev = world.ball();
        mjtNum vel[6];
        const int face = world.arm(0).racket_face_geom;
        mj_objectVelocity(world.model(), world.data(), mjOBJ_GEOM, face, vel, 0);
        face_w = Vector3d(vel[0], vel[1], vel[2]);
        face_v = Vector3d(vel[3], vel[4], vel[5]);
        face_p = Eigen::Map<const Vector3d>(world.data()->geom_xpos + 3 * face);
        world.step();
        for (const ContactEvent& e : world.stepEvents()) {
          if (e.surface == Surface::kRacket) {
            hit = e;
            found = true;
          }
        }
      }
      ASSERT_TRUE(found) << "dt " << dt << " trial " << trial;
      expectImpulseModelStep(world, prev, hit, {face_v, face_w, face_p}, dt, trial);
      EXPECT_EQ(hit.arm, 0);
      const Vector3d ball_end = world.ball().p_W;
      // Racket velocity at the contact point, from the event's geometry: relative normal velocity
      // reverses with e = 0.8 (2%).
      const Vector3d v_before = hit.before.v_W;
      const Vector3d v_after = hit.after.v_W;
      const double vn_rel_before = -hit.approach_speed_mps;
      const double u_n = v_before.dot(hit.n_W) - vn_rel_before;
      const double vn_rel_after = v_after.dot(hit.n_W) - u_n;
      EXPECT_NEAR(vn_rel_after / -vn_rel_before, 0.8, 0.02 * 0.8);
      // The static racket meets the ball at its normal speed (24 m/s head-on) up to the gravity
      // turn over 0.3 m (0.05 m/s); the swinging one at ~24 m/s less the blade's rotation over 7 ms.
      if (trial < 2) {
        EXPECT_NEAR(hit.approach_speed_mps, -s.v_W.dot(n_toward_ball), 0.05);
      } else {
        EXPECT_GT(hit.approach_speed_mps, 22.0);
      }
      // No tunnelling: the ball ends on the side it came from, moving away.
      world.forward();
      const RacketFrame g = racketFrame(world, 0);
      EXPECT_GT((ball_end - g.center).dot(hit.n_W), 0.0);
      // No second hit during the next 50 ms.
      int later = 0;
      for (int i = 0; i < static_cast<int>(0.05 / dt); ++i) {
        driveArm(world, 0, q0, qd, world.time());
        world.step();
        for (const ContactEvent& e : world.stepEvents()) later += e.surface == Surface::kRacket;
      }
      EXPECT_EQ(later, 0);
    }
    EXPECT_EQ(world.warningCount(), 0);
  }
}

}  // namespace
}  // namespace ttlab::sim
