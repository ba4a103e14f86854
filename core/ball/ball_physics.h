// Table tennis ball physics: flight under gravity, air drag and Magnus lift, and the rigid impulse
// bounce model (restitution, Coulomb friction with the switch to rolling, spin update) used for the
// table, the rackets and the net. Pure Eigen; sim/ applies the same laws inside MuJoCo, and other
// modules use simulateBallFlight() to generate trajectories without a simulator.
//
// Frames and units: SI throughout (m, s, kg, rad/s). States are expressed in the world frame W of
// models/README.md: origin on the floor below the centre of the table (under the net), x across the
// table (along the net), y along the table (the two robots stand at y < 0 and y > 0), z up. The
// table's playing surface is the plane z = TableGeometry::height_m.
//
// Laws (constants and their sources in models/README.md and the README's "Simulated world"):
//   drag  F_d = -1/2 rho C_d A |v| v                      (quadratic drag, A = pi r^2)
//   lift  F_l = 1/2 rho A C_L |v|^2 (w^ x v^), C_L = C_m S (linear in the spin parameter S = r|w|/|v|)
//             = 1/2 rho C_m A r (w x v)
//   spin is constant in flight (its decay time is several seconds, a flight lasts about one).
// Bounce of a sphere (inertia I = k m r^2, k = 2/3 for the thin shell) on a surface with outward
// normal n whose material moves with velocity u at the contact point c = p - r n:
//   relative contact velocity  v_c = v - u + w x (-r n),  v_n = v_c . n < 0 (approaching)
//   normal impulse             J_n = -(1 + e) m v_n
//   tangential impulse         J_t = -min(mu J_n, m |v_t| k / (1 + k)) v_t / |v_t|
//   the second term of the min stops the contact point's slip: the ball leaves rolling.
//   v+ = v + (J_n n + J_t) / m,  w+ = w + (-r n) x J_t / I.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace ttlab {

// The ball (ITTF Laws 2.3: 40 mm diameter, 2.7 g) and the air it flies through.
struct BallParams {
  double radius_m = 0.020;
  double mass_kg = 0.0027;
  // Moment of inertia as a fraction of m r^2; 2/3 is the thin spherical shell.
  double inertia_factor = 2.0 / 3.0;
  double air_density_kg_m3 = 1.204;  // dry air at 20 C, 101.325 kPa
  double drag_coefficient = 0.47;    // smooth sphere, subcritical Reynolds numbers (1e4..2e5)
  double magnus_coefficient = 0.6;   // C_L / S, see models/README.md
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};

  double areaM2() const;
  double inertiaKgM2() const;
  // Throws std::invalid_argument naming the first non-physical value.
  void validate(const char* where) const;
};

// Ball state in the world frame: position of the centre, linear velocity, angular velocity.
struct BallState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();  // rad/s
};

// Accelerations (m/s^2) of the laws above; drag and lift exclude gravity.
Eigen::Vector3d dragAcceleration(const BallParams& ball, const Eigen::Vector3d& v_W);
Eigen::Vector3d liftAcceleration(const BallParams& ball, const Eigen::Vector3d& v_W,
                                 const Eigen::Vector3d& w_W);
// gravity + drag + lift.
Eigen::Vector3d flightAcceleration(const BallParams& ball, const Eigen::Vector3d& v_W,
                                   const Eigen::Vector3d& w_W);

// One classical Runge-Kutta 4 step of free flight (no contacts) of length dt_s > 0.
BallState flightStepRk4(const BallParams& ball, const BallState& state, double dt_s);

// One classical Runge-Kutta 4 step of length h_s of p' = v, v' = accel(v) (accel: m/s^2 of a
// velocity in m/s). The integrator of flightStepRk4, shared with the flight models fitted to
// data (core/ball/flight_fits.h) so both integrate a flight the same way.
template <typename Accel>
void rk4FlightStep(const Accel& accel, double h_s, Eigen::Vector3d* p_m, Eigen::Vector3d* v_mps) {
  const Eigen::Vector3d v1 = *v_mps, a1 = accel(v1);
  const Eigen::Vector3d v2 = v1 + 0.5 * h_s * a1, a2 = accel(v2);
  const Eigen::Vector3d v3 = v1 + 0.5 * h_s * a2, a3 = accel(v3);
  const Eigen::Vector3d v4 = v1 + h_s * a3, a4 = accel(v4);
  *p_m += h_s / 6.0 * (v1 + 2.0 * v2 + 2.0 * v3 + v4);
  *v_mps += h_s / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
}

// Bounce parameters of one surface. Defaults per surface are in tableSurface() etc.
struct SurfaceParams {
  double restitution = 0.0;  // e in [0, 1], ratio of normal separation to approach speed
  double friction = 0.0;     // Coulomb mu >= 0 (impulse ratio while sliding)
};
SurfaceParams tableSurface();   // e = 0.876 (ITTF 2.1.3 bounce test), mu = 0.25
SurfaceParams racketSurface();  // e = 0.80, mu = 0.50 (inverted rubber)
SurfaceParams netSurface();     // e = 0.10, mu = 0.50 (slack fabric: absorbs the ball)

struct BounceResult {
  BallState state;
  bool rolling = false;  // friction was enough to stop the contact point's slip
  bool applied = false;  // false if the ball was not approaching the surface (state unchanged)
};

// Rigid impulse bounce at the instant of impact. n_W: unit outward surface normal at the contact
// (from the surface towards the ball centre); u_W: velocity of the surface material at the contact
// point (zero for the table; racket linear velocity + its angular velocity x lever arm).
BounceResult bounce(const BallParams& ball, const SurfaceParams& surface, const BallState& before,
                    const Eigen::Vector3d& n_W, const Eigen::Vector3d& u_W = Eigen::Vector3d::Zero());

// ITTF table (Laws 2.1, 2.2) in the world frame above: playing surface centred on the z axis.
struct TableGeometry {
  double length_m = 2.74;        // along y
  double width_m = 1.525;        // along x
  double height_m = 0.76;        // playing surface above the floor
  double net_height_m = 0.1525;  // top of the net above the playing surface
  double net_overhang_m = 0.1525;  // net extends this far beyond each side line (posts)

  // True if (x, y) lies on the playing surface.
  bool onTable(double x_m, double y_m) const;
};

struct FlightOptions {
  double duration_s = 2.0;           // simulate t in [0, duration_s]
  double sample_dt_s = 1.0 / 180.0;  // output period (the cameras' 180 Hz)
  double max_integration_dt_s = 1e-3;  // RK4 step; rounded down to divide sample_dt_s evenly
  bool collide_net = true;           // bounce off the net (netSurface) when it is in the way
  bool stop_at_floor = true;         // end the flight when the ball reaches the floor (z = r)
  // A table bounce with an approach speed below this ends the flight ("at rest"); avoids the
  // infinite bounce sequence of e < 1 within a finite time.
  double rest_speed_mps = 0.05;
};

struct FlightSample {
  double t_s = 0.0;
  BallState state;
  bool table_bounce = false;  // a table bounce happened in (previous sample, this sample]
  bool net_hit = false;       // a net contact happened in (previous sample, this sample]
};

struct Flight {
  std::vector<FlightSample> samples;  // samples[k].t_s = k * sample_dt_s
  std::vector<double> table_bounce_times_s;  // exact impact times
  std::vector<Eigen::Vector3d> table_bounce_points_W;  // ball centre at each impact
  bool hit_net = false;
  bool reached_floor = false;  // ended early at the floor
  bool came_to_rest = false;   // ended early at rest on the table
};

// Free flight from `initial` (at t = 0) with table bounces (and net contacts), sampled at
// sample_dt_s. Impacts are located to ~1e-9 s within each integration step by bisection on RK4,
// and the bounce is applied at that instant. The flight ends at duration_s, at the floor, or at rest.
Flight simulateBallFlight(const BallParams& ball, const TableGeometry& table,
                          const SurfaceParams& table_surface, const BallState& initial,
                          const FlightOptions& options = {});

}  // namespace ttlab
