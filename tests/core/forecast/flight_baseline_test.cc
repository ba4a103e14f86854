// Tests for core/forecast/flight_baseline.h.
#include "core/forecast/flight_baseline.h"

#include <gtest/gtest.h>

#include <vector>

namespace ttlab {
namespace {

using Eigen::Vector3d;
constexpr double kDt = 1.0 / 180.0;
constexpr int kT = 200;
const Vector3d kGravity(0, 0, -9.81);

// A vacuum flight p(t) = p0 + v0 t + g t^2 / 2 at step k.
Vector3d vacuum(int k) {
  const double t = k * kDt;
  return Vector3d(0.1, -1.6, 1.0) + t * Vector3d(0.3, 5.0, 1.5) + 0.5 * t * t * kGravity;
}

FlightBaselineModel parabolaModel() {
  FlightBaselineModel m;
  m.horizon_steps = kT;
  m.dt_s = kDt;
  const double span_s = kT * kDt;
  m.half_accel_m = 0.5 * span_s * span_s * kGravity;
  // Not the identity, so a unit mix-up shows.
  m.scaling.offset_m = Vector3d(0.0, 0.0, 1.0);
  m.scaling.scale_m = Vector3d(0.5, 1.5, 0.3);
  return m;
}

std::vector<TimedPoint> points(int first, int last) {
  std::vector<TimedPoint> pts;
  for (int k = first; k <= last; ++k) pts.push_back({k, vacuum(k)});
  return pts;
}

// Exact data, exact model: the extrapolation is exact to rounding (1e-9 m).
TEST(FlightBaseline, ExtrapolatesAParabolaUnderItsAccelerationExactly) {
  const FlightBaselineModel m = parabolaModel();
  const FlightBaseline b = fitFlightBaseline(points(0, 39), m);
  EXPECT_TRUE(b.fitted);
  EXPECT_EQ(b.anchor, 39);
  for (int k = 40; k < kT; k += 10) {
    EXPECT_LT((m.scaling.toMetres(b.at(k, kT)) - vacuum(k)).norm(), 1e-9) << "step " << k;
  }
  // The correction's gain: 1 m/s of r per second since the anchor, in normalised units.
  EXPECT_LT((b.gain(49, kDt, m.scaling) - 10 * kDt * m.scaling.scale_m.cwiseInverse()).norm(),
            1e-12);
}

TEST(FlightBaseline, DropsAnOutlierAndFallsBackToTheMeanOfFewPoints) {
  const FlightBaselineModel m = parabolaModel();
  std::vector<TimedPoint> pts = points(0, 39);
  pts[30].p_m += Vector3d(0.0, 0.0, 0.5);
  const FlightBaseline b = fitFlightBaseline(pts, m);
  EXPECT_LT((m.scaling.toMetres(b.at(100, kT)) - vacuum(100)).norm(), 1e-9);
  // Four points: their mean (after the fixed term), no slope.
  const FlightBaseline few = fitFlightBaseline(points(36, 39), m);
  EXPECT_EQ(few.c1, Vector3d::Zero());
  EXPECT_TRUE(fitFlightBaseline({}, m).at(5, kT).isZero());
  EXPECT_FALSE(fitFlightBaseline({}, m).fitted);
}

TEST(FlightBaseline, BouncesOffThePlaneWithItsRestitution) {
  FlightBaselineModel m = parabolaModel();
  const BouncePlaneModel plane{0.78, Vector3d(1.0, 1.0, -0.8)};
  m.bounce = &plane;
  const FlightBaseline b = fitFlightBaseline(points(0, 29), m);
  ASSERT_TRUE(b.bounces);
  // The true bounce of the vacuum parabola at z = 0.78: p(t) after the contact at t_b is
  // p_b + v+ (t - t_b) + g (t - t_b)^2 / 2, v+ = e .* v-.
  const double vz = 1.5, z0 = 1.0 - 0.78;
  const double t_b = (vz + std::sqrt(vz * vz + 2 * 9.81 * z0)) / 9.81;
  EXPECT_NEAR((b.anchor + b.tau_b * kT) * kDt, t_b, 1e-9);  // tau counts from the anchor
  const Vector3d v_minus = Vector3d(0.3, 5.0, 1.5) + t_b * kGravity;
  const Vector3d v_plus = v_minus.cwiseProduct(plane.restitution);
  for (int k = 120; k < kT; k += 20) {
    const double s = k * kDt - t_b;
    const Vector3d truth = vacuum(0) + t_b * Vector3d(0.3, 5.0, 1.5) + 0.5 * t_b * t_b * kGravity +
                           s * v_plus + 0.5 * s * s * kGravity;
    EXPECT_LT((m.scaling.toMetres(b.at(k, kT)) - truth).norm(), 1e-9) << "step " << k;
  }
  // Three points at the plane: the ball has reached it, no bounce is predicted.
  std::vector<TimedPoint> low = points(0, 29);
  for (int i = 0; i < 3; ++i) low[i].p_m.z() = 0.78;
  EXPECT_FALSE(fitFlightBaseline(low, m).bounces);
}

TEST(FlightBaseline, FollowsADragFlight) {
  FlightBaselineModel m = parabolaModel();
  const DragFlightModel drag{-9.81, 0.13};
  m.drag = &drag;
  std::vector<TimedPoint> pts;
  Vector3d p(0.1, -1.6, 1.0), v(0.3, 5.0, 1.5);
  std::vector<Vector3d> truth;
  for (int k = 0; k < kT; ++k) {
    truth.push_back(p);
    if (k < 30) pts.push_back({k, p});
    drag.step(kDt, &p, &v);
  }
  const FlightBaseline b = fitFlightBaseline(pts, m);
  ASSERT_EQ(b.path.size(), static_cast<std::size_t>(kT - 29));
  // The velocity at the anchor comes from a line fit on the drag's terms to third order, not
  // from the flight itself: 3.6 mm measured after 0.94 s of noise-free flight, so 1 cm (a
  // margin of ~3).
  EXPECT_LT((m.scaling.toMetres(b.at(kT - 1, kT)) - truth.back()).norm(), 0.01);
}

}  // namespace
}  // namespace ttlab
