// Tests for core/ball/flight_fits.h.
#include "core/ball/flight_fits.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/ball/ball_physics.h"

namespace ttlab {
namespace {

using Eigen::Vector3d;
constexpr double kDt = 1.0 / 180.0;

// Noise-free flights of `ball` from a few launches towards the table, sampled at 180 Hz.
std::vector<SampledTrajectory> flights(const BallParams& ball, int steps) {
  std::vector<SampledTrajectory> out;
  for (int i = 0; i < 8; ++i) {
    BallState s;
    s.p_W = {-0.2 + 0.05 * i, -1.6, 1.0 + 0.02 * i};
    s.v_W = {0.1 * (i - 4), 4.6 + 0.1 * i, 1.0 + 0.05 * i};
    FlightOptions options;
    options.duration_s = (steps - 1) * kDt;
    options.stop_at_floor = false;
    const Flight f = simulateBallFlight(ball, TableGeometry{}, tableSurface(), s, options);
    SampledTrajectory t;
    for (const auto& sample : f.samples) t.p_WBall_m.push_back(sample.state.p_W);
    out.push_back(t);
  }
  return out;
}

BallParams vacuumBall() {
  BallParams ball;
  ball.air_density_kg_m3 = 0.0;
  return ball;
}

double dragPerMetre(const BallParams& ball) {
  return ball.air_density_kg_m3 * ball.drag_coefficient * ball.areaM2() / (2 * ball.mass_kg);
}

TEST(FlightFits, DragFlightModelIntegratesLikeBallPhysics) {
  BallParams ball;
  ball.magnus_coefficient = 0.0;
  const DragFlightModel model{ball.gravity_W.z(), dragPerMetre(ball)};
  BallState s;
  s.v_W = {0.5, 5.0, 2.0};
  Vector3d p = s.p_W, v = s.v_W;
  for (int k = 0; k < 180; ++k) {
    s = flightStepRk4(ball, s, kDt);
    model.step(kDt, &p, &v);
  }
  // One integrator; the accelerations differ only in the order of their terms: rounding, 1e-12.
  EXPECT_LT((p - s.p_W).norm(), 1e-12);
  EXPECT_LT((v - s.v_W).norm(), 1e-12);
}

TEST(FlightFits, VacuumFlightsGiveGravityAndTheTableBounce) {
  const std::vector<SampledTrajectory> data = flights(vacuumBall(), 150);
  // Parabolas fit a vacuum flight exactly: rounding only (1e-9 m/s^2).
  const Vector3d a = medianFlightAcceleration(data);
  EXPECT_LT((a - Vector3d(0, 0, -9.81)).norm(), 1e-9);
  // Lines under the exact acceleration meet at the contact: the plane is the table top plus the
  // ball radius and the normal ratio is the table's restitution (tableSurface), to the rounding
  // of the fits (1e-6).
  const BouncePlaneModel bounce = medianBounce(data, a, "test");
  EXPECT_NEAR(bounce.plane_z_m, TableGeometry{}.height_m + BallParams{}.radius_m, 1e-6);
  EXPECT_NEAR(bounce.restitution.z(), -tableSurface().restitution, 1e-6);
  // Friction slows the ball along its path (y) at the contact.
  EXPECT_LT(bounce.restitution.y(), 1.0);
  EXPECT_GT(bounce.restitution.y(), 0.5);
}

TEST(FlightFits, DragIsFittedFromFlightsInAir) {
  BallParams ball;
  ball.magnus_coefficient = 0.0;
  // 80 frames: the flights end before they reach the table.
  const DragFlightModel m = fitDragFlightModel(flights(ball, 80), "test");
  // A 30-frame parabola's acceleration is the flight's mean acceleration over its 1/6 s, taken
  // for the one at the block's middle velocity: 1% on g and 5% on k allow for that.
  EXPECT_NEAR(m.gravity_mps2, ball.gravity_W.z(), 0.01 * 9.81);
  EXPECT_NEAR(m.drag_per_m, dragPerMetre(ball), 0.05 * dragPerMetre(ball));
}

TEST(FlightFits, FlightsWithoutTheNeededFeaturesAreErrorsNamingTheCaller) {
  // A ball rising steadily has no local minimum of z.
  SampledTrajectory rising;
  for (int k = 0; k < 100; ++k) rising.p_WBall_m.push_back(Vector3d(0, 0, 1 + 0.01 * k));
  const std::vector<SampledTrajectory> data{rising};
  EXPECT_THAT([&] { medianBounce(data, Vector3d(0, 0, -9.81), "Caller"); },
              testing::ThrowsMessage<std::invalid_argument>(testing::AllOf(
                  testing::HasSubstr("Caller"), testing::HasSubstr("no bounce found"))));
  SampledTrajectory short_flight;
  short_flight.p_WBall_m.assign(20, Vector3d(0, 0, 1));
  const std::vector<SampledTrajectory> few{short_flight};
  EXPECT_THAT([&] { fitDragFlightModel(few, "Caller"); },
              testing::ThrowsMessage<std::invalid_argument>(testing::AllOf(
                  testing::HasSubstr("Caller"), testing::HasSubstr("expected at least 2"))));
  // No qualifying parabola block: the zero acceleration.
  EXPECT_EQ(medianFlightAcceleration(few), Vector3d::Zero());
}

}  // namespace
}  // namespace ttlab
