// Tests for core/ball/ball_physics.h.
#include "core/ball/ball_physics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ttlab {
namespace {

using Eigen::Vector3d;

BallParams vacuumBall() {
  BallParams ball;
  ball.air_density_kg_m3 = 0.0;
  return ball;
}

TEST(BallPhysics, DragAndLiftMatchTheFormulasByHand) {
  const BallParams ball;
  const Vector3d v(3.0, -4.0, 0.0);  // |v| = 5
  const Vector3d w(0.0, 0.0, 100.0);
  const double area = std::numbers::pi * 0.02 * 0.02;
  // F_d = 1/2 rho C_d A |v| v, divided by m.
  const Vector3d drag_expected = -0.5 * 1.204 * 0.47 * area * 5.0 * v / 0.0027;
  // F_l = 1/2 rho C_m A r (w x v) = 1/2 rho C_m A r * (400, 300, 0).
  const Vector3d lift_expected = 0.5 * 1.204 * 0.6 * area * 0.02 * Vector3d(400.0, 300.0, 0.0) / 0.0027;
  // Same arithmetic in a different order: agreement to rounding (1e-12 relative).
  EXPECT_LT((dragAcceleration(ball, v) - drag_expected).norm(), 1e-12 * drag_expected.norm());
  EXPECT_LT((liftAcceleration(ball, v, w) - lift_expected).norm(), 1e-12 * lift_expected.norm());
  // A magnitude a reader can check: drag at 5 m/s is about 3.3 m/s^2, a third of gravity.
  EXPECT_NEAR(dragAcceleration(ball, v).norm(), 3.29, 0.01);
  EXPECT_LT((flightAcceleration(ball, v, w) -
             (ball.gravity_W + drag_expected + lift_expected)).norm(), 1e-12);
}

TEST(BallPhysics, Rk4IsExactForAParabolaInVacuum) {
  const BallParams ball = vacuumBall();
  BallState s;
  s.p_W = Vector3d(0.1, -1.2, 1.0);
  s.v_W = Vector3d(0.5, 4.0, 2.0);
  const double dt = 0.01;
  BallState x = s;
  for (int i = 0; i < 100; ++i) x = flightStepRk4(ball, x, dt);
  const double t = 1.0;
  const Vector3d p_expected = s.p_W + s.v_W * t + 0.5 * ball.gravity_W * t * t;
  // RK4 integrates quadratics exactly; only rounding remains (1e-12 m over 100 steps).
  EXPECT_LT((x.p_W - p_expected).norm(), 1e-12);
  EXPECT_LT((x.v_W - (s.v_W + ball.gravity_W * t)).norm(), 1e-12);
}

TEST(BallPhysics, Rk4MatchesTheAnalyticDragOnlySolution) {
  // Without gravity and spin, v(t) = v0 / (1 + k v0 t), x(t) = ln(1 + k v0 t) / k.
  BallParams ball;
  ball.gravity_W.setZero();
  const double k = 0.5 * ball.air_density_kg_m3 * ball.drag_coefficient * ball.areaM2() / ball.mass_kg;
  BallState x;
  x.v_W = Vector3d(0.0, 10.0, 0.0);
  for (int i = 0; i < 1000; ++i) x = flightStepRk4(ball, x, 1e-3);
  const double v0 = 10.0;
  // RK4 global error is O(dt^4): ~1e-12 at dt = 1 ms; 1e-9 leaves margin for rounding.
  EXPECT_NEAR(x.v_W.y(), v0 / (1.0 + k * v0), 1e-9);
  EXPECT_NEAR(x.p_W.y(), std::log(1.0 + k * v0) / k, 1e-9);
}

TEST(BallPhysics, NormalBounceRestitutionIsExact) {
  const BallParams ball;
  BallState in;
  in.v_W = Vector3d(0.0, 0.0, -3.0);
  const BounceResult out = bounce(ball, tableSurface(), in, Vector3d::UnitZ());
  ASSERT_TRUE(out.applied);
  EXPECT_NEAR(out.state.v_W.z(), 0.876 * 3.0, 1e-12);
  EXPECT_NEAR(out.state.v_W.head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(out.state.w_W.norm(), 0.0, 1e-12);
}

TEST(BallPhysics, SteepSlidingBounceLosesMuTimesNormalImpulse) {
  // Fast tangential slip, slow approach: friction saturates (sliding throughout).
  const BallParams ball;
  const SurfaceParams table = tableSurface();
  BallState in;
  in.v_W = Vector3d(0.0, 6.0, -1.0);
  const BounceResult out = bounce(ball, table, in, Vector3d::UnitZ());
  EXPECT_FALSE(out.rolling);
  const double dv_t = table.friction * (1.0 + table.restitution) * 1.0;
  EXPECT_NEAR(out.state.v_W.y(), 6.0 - dv_t, 1e-12);
  // The friction impulse -J y at contact (0, 0, -r) spins the ball about -x (topspin for +y motion).
  const double dw = ball.radius_m * ball.mass_kg * dv_t / ball.inertiaKgM2();
  EXPECT_NEAR(out.state.w_W.x(), -dw, 1e-9);
  EXPECT_NEAR(out.state.v_W.z(), table.restitution * 1.0, 1e-12);
}

TEST(BallPhysics, RollingBounceLeavesWithoutSlipAndKeepsAngularMomentumAboutContact) {
  // High friction: the contact point stops slipping. Friction acts through the contact point,
  // so angular momentum about it (tangential part) is conserved: I w + m r_c x v, r_c = (0,0,-r).
  const BallParams ball;
  SurfaceParams sticky{0.8, 5.0};
  BallState in;
  in.v_W = Vector3d(1.5, 4.0, -2.0);
  in.w_W = Vector3d(30.0, -80.0, 10.0);
  const BounceResult out = bounce(ball, sticky, in, Vector3d::UnitZ());
  ASSERT_TRUE(out.rolling);
  const Vector3d r_c(0.0, 0.0, -ball.radius_m);
  const Vector3d slip = out.state.v_W + out.state.w_W.cross(r_c);
  EXPECT_NEAR(slip.head<2>().norm(), 0.0, 1e-12);
  auto l_contact = [&](const BallState& s) {
    // About the contact point c = p + r_c: L = I w + m (p - c) x v = I w - m r_c x v.
    return Vector3d(ball.inertiaKgM2() * s.w_W - ball.mass_kg * r_c.cross(s.v_W));
  };
  const Vector3d before = l_contact(in);
  const Vector3d after = l_contact(out.state);
  EXPECT_NEAR(after.x(), before.x(), 1e-15);
  EXPECT_NEAR(after.y(), before.y(), 1e-15);
  // Spin about the normal is untouched.
  EXPECT_NEAR(out.state.w_W.z(), 10.0, 1e-12);
}

TEST(BallPhysics, BounceNeverCreatesEnergyAndIsGalileanInvariant) {
  const BallParams ball;
  for (const SurfaceParams& surface : {tableSurface(), racketSurface(), netSurface()}) {
    BallState in;
    in.v_W = Vector3d(-2.0, 7.0, -4.0);
    in.w_W = Vector3d(150.0, 20.0, -40.0);
    const Vector3d n = Vector3d(0.3, -0.2, 1.0).normalized();
    const BounceResult out = bounce(ball, surface, in, n);
    auto energy = [&](const BallState& s) {
      return 0.5 * ball.mass_kg * s.v_W.squaredNorm() + 0.5 * ball.inertiaKgM2() * s.w_W.squaredNorm();
    };
    EXPECT_LE(energy(out.state), energy(in) + 1e-15);
    // Same impact seen from a frame moving with the surface velocity u.
    const Vector3d u(5.0, -3.0, 1.0);
    BallState moving = in;
    moving.v_W += u;
    const BounceResult out_moving = bounce(ball, surface, moving, n, u);
    EXPECT_LT((out_moving.state.v_W - u - out.state.v_W).norm(), 1e-12);
    EXPECT_LT((out_moving.state.w_W - out.state.w_W).norm(), 1e-9);
  }
}

TEST(BallPhysics, SeparatingBallIsLeftAlone) {
  const BallParams ball;
  BallState in;
  in.v_W = Vector3d(1.0, 0.0, 0.5);
  const BounceResult out = bounce(ball, tableSurface(), in, Vector3d::UnitZ());
  EXPECT_FALSE(out.applied);
  EXPECT_EQ(out.state.v_W, in.v_W);
}

TEST(BallPhysics, BadInputsAreNamed) {
  const BallParams ball;
  BallState in;
  EXPECT_THAT([&] { bounce(ball, tableSurface(), in, Vector3d(0.0, 0.0, 2.0)); },
              testing::ThrowsMessage<std::invalid_argument>(
                  "bounce: n_W has norm 2, expected a unit vector"));
  EXPECT_THAT([&] { bounce(ball, SurfaceParams{1.5, 0.1}, in, Vector3d::UnitZ()); },
              testing::ThrowsMessage<std::invalid_argument>(
                  "bounce: restitution is 1.5, expected in [0, 1]"));
  EXPECT_THAT([&] { flightStepRk4(ball, in, 0.0); },
              testing::ThrowsMessage<std::invalid_argument>("flightStepRk4: dt_s is 0, expected > 0"));
  BallParams bad;
  bad.mass_kg = -1.0;
  EXPECT_THAT([&] { simulateBallFlight(bad, TableGeometry{}, tableSurface(), in); },
              testing::ThrowsMessage<std::invalid_argument>(
                  "simulateBallFlight: ball mass_kg is -1, expected > 0"));
}

TEST(BallPhysics, DropOnTableReproducesTheIttfBounceTest) {
  // ITTF Law 2.1.3: dropped from 30 cm, a ball bounces about 23 cm. In vacuum the rebound height
  // is e^2 * 0.30 m exactly, and the impact time is sqrt(2 h / g).
  const BallParams ball = vacuumBall();
  const TableGeometry table;
  BallState s;
  s.p_W = Vector3d(0.2, 0.5, table.height_m + ball.radius_m + 0.30);
  FlightOptions options;
  options.duration_s = 0.9;
  const Flight flight = simulateBallFlight(ball, table, tableSurface(), s, options);
  ASSERT_GE(flight.table_bounce_times_s.size(), 1u);
  // Bisection to 1e-3 s / 2^40; the tolerance 1e-9 s is far above that and far below a sample.
  EXPECT_NEAR(flight.table_bounce_times_s[0], std::sqrt(2.0 * 0.30 / 9.81), 1e-9);
  double apex_m = 0.0;
  for (const FlightSample& sample : flight.samples) {
    if (sample.t_s > flight.table_bounce_times_s[0]) {
      apex_m = std::max(apex_m, sample.state.p_W.z() - table.height_m - ball.radius_m);
    }
  }
  // Sampled at 180 Hz the apex is missed by at most g (dt/2)^2 / 2 = 4e-5 m.
  EXPECT_NEAR(apex_m, 0.876 * 0.876 * 0.30, 1e-4);
  EXPECT_NEAR(apex_m, 0.23, 0.005);
  // Exactly one flagged sample per bounce.
  int flagged = 0;
  for (const FlightSample& sample : flight.samples) flagged += sample.table_bounce ? 1 : 0;
  EXPECT_EQ(flagged, static_cast<int>(flight.table_bounce_times_s.size()));
}

TEST(BallPhysics, ServeAcrossTheTableBouncesOnTheFarHalfAndReachesTheFloor) {
  const BallParams ball;
  const TableGeometry table;
  BallState s;
  s.p_W = Vector3d(0.0, -1.6, 1.05);
  s.v_W = Vector3d(0.1, 5.0, 2.0);
  s.w_W = Vector3d(-60.0, 0.0, 0.0);  // topspin for +y flight: lift points down
  FlightOptions options;
  options.duration_s = 3.0;
  const Flight flight = simulateBallFlight(ball, table, tableSurface(), s, options);
  ASSERT_EQ(flight.table_bounce_times_s.size(), 1u);
  EXPECT_GT(flight.table_bounce_points_W[0].y(), 0.0);
  EXPECT_TRUE(table.onTable(flight.table_bounce_points_W[0].x(), flight.table_bounce_points_W[0].y()));
  EXPECT_FALSE(flight.hit_net);
  EXPECT_TRUE(flight.reached_floor);
  // Samples lie on the 180 Hz grid (to rounding of k * dt).
  for (size_t k = 0; k < flight.samples.size(); ++k) {
    EXPECT_NEAR(flight.samples[k].t_s, k / 180.0, 1e-12);
  }
  // Topspin lands shorter than the same serve without spin.
  BallState flat = s;
  flat.w_W.setZero();
  const Flight no_spin = simulateBallFlight(ball, table, tableSurface(), flat, options);
  ASSERT_FALSE(no_spin.table_bounce_points_W.empty());
  EXPECT_LT(flight.table_bounce_points_W[0].y(), no_spin.table_bounce_points_W[0].y() - 0.05);
}

TEST(BallPhysics, LowBallHitsTheNetAndDropsOnItsOwnSide) {
  const BallParams ball;
  const TableGeometry table;
  BallState s;
  s.p_W = Vector3d(0.0, -0.6, table.height_m + 0.08);
  s.v_W = Vector3d(0.0, 6.0, 0.0);
  FlightOptions options;
  options.duration_s = 1.0;
  const Flight flight = simulateBallFlight(ball, table, tableSurface(), s, options);
  EXPECT_TRUE(flight.hit_net);
  for (const FlightSample& sample : flight.samples) EXPECT_LT(sample.state.p_W.y(), 0.0);
}

}  // namespace
}  // namespace ttlab
