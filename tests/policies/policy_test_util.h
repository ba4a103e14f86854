// Shared test doubles for the policies tests: a robot that tracks its desired trajectory
// perfectly, a ball observer replaying a simulated flight at 180 Hz, and teacher demonstrations
// computed without a simulator.
#pragma once

#include <cmath>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <random>
#include <vector>

#include "core/forecast/ball_forecaster.h"
#include "core/ball/ball_physics.h"
#include "core/promp/promp_learning.h"
#include "policies/ball_observer.h"
#include "policies/robot_interface.h"
#include "policies/teacher_policy.h"

namespace ttlab::policies::testing_util {

// Perfect tracking: the measured state is the desired one at the current time.
class MockRobot final : public RobotInterface {
 public:
  explicit MockRobot(const RobotJoints& q0) : trajectory_(JointTrajectory::hold(0.0, q0)) {}
  double time() const override { return t_s_; }
  RobotState state() const override {
    const JointSample s = trajectory_.at(t_s_);
    return {t_s_, s.q_rad, s.qd_radps};
  }
  void sendTrajectory(const JointTrajectory& trajectory) override {
    trajectory_ = trajectory;
    sent_.push_back(trajectory);
  }
  void advance(double dt_s) { t_s_ += dt_s; }
  const std::vector<JointTrajectory>& sent() const { return sent_; }

 private:
  double t_s_ = 0.0;
  JointTrajectory trajectory_;
  std::vector<JointTrajectory> sent_;
};

// A ball launched at launch_s, seen at 180 Hz with Gaussian noise, every `drop_every`-th frame
// missing (NaN); poll() releases the frames whose time has come on the robot's clock.
class MockObserver final : public BallObserver {
 public:
  MockObserver(const RobotInterface& robot, const BallState& launch, double launch_s,
               double noise_m, std::uint64_t seed, int drop_every = 7)
      : robot_(robot) {
    FlightOptions flight;
    flight.duration_s = 1.2;
    flight_ = simulateBallFlight(BallParams{}, TableGeometry{}, tableSurface(), launch, flight);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, noise_m);
    for (std::size_t k = 0; k < flight_.samples.size(); ++k) {
      BallObservation o;
      o.t_s = launch_s + flight_.samples[k].t_s;
      if (drop_every <= 0 || k % drop_every != static_cast<std::size_t>(drop_every - 1)) {
        o.p_WBall_m = flight_.samples[k].state.p_W +
                      Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      }
      frames_.push_back(o);
    }
    launch_s_ = launch_s;
  }
  int poll(std::vector<BallObservation>* out) override {
    int n = 0;
    while (next_ < frames_.size() && frames_[next_].t_s <= robot_.time()) {
      out->push_back(frames_[next_++]);
      ++n;
    }
    return n;
  }
  // True ball position at robot time t (linear between the 180 Hz samples).
  Eigen::Vector3d truth(double t_s) const {
    const double u = (t_s - launch_s_) * 180.0;
    const int k = std::clamp(static_cast<int>(u), 0, static_cast<int>(flight_.samples.size()) - 2);
    const double f = u - k;
    return (1 - f) * flight_.samples[k].state.p_W + f * flight_.samples[k + 1].state.p_W;
  }

 private:
  const RobotInterface& robot_;
  Flight flight_;
  std::vector<BallObservation> frames_;
  std::size_t next_ = 0;
  double launch_s_ = 0.0;
};

// A forecaster whose error is known: the true flight of a MockObserver, shifted by a bias that
// shrinks as 1/n with the number n of valid observations, with covariance (sd0 12/n)^2 I. Early
// plans are wrong by bias0 and later ones right, which is what re-planning exists for.
class MockForecaster final : public BallForecaster {
 public:
  MockForecaster(const MockObserver& truth, const Eigen::Vector3d& bias0_m, double sd0_m)
      : truth_(truth), bias0_m_(bias0_m), sd0_m_(sd0_m) {}
  std::string name() const override { return "mock"; }
  BallForecast forecast(std::span<const BallObservation> observations, const ForecastGrid& grid,
                        int num_samples, std::mt19937_64& rng) const override {
    int n = 0;
    for (const BallObservation& o : observations) n += o.valid();
    if (n < 3) throw std::invalid_argument("MockForecaster: too few observations");
    const double scale = 12.0 / n;
    BallForecast f;
    for (int k = 0; k < grid.num_steps; ++k) {
      f.t_s.push_back(grid.time(k));
      f.mean_WBall_m.push_back(truth_.truth(grid.time(k)) + scale * bias0_m_);
      f.cov_WBall_m2.push_back(std::pow(scale * sd0_m_, 2) * Eigen::Matrix3d::Identity());
    }
    return f;
  }

 private:
  const MockObserver& truth_;
  Eigen::Vector3d bias0_m_;
  double sd0_m_;
};

// The gun of the tests: from the far end towards the arm at y < 0, with a little spread.
inline BallState testLaunch(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  BallState b;
  b.p_W = Eigen::Vector3d(0.0, 1.6, 1.0);
  b.v_W = Eigen::Vector3d(0.05 * n(rng), -6.2 + 0.1 * n(rng), 1.5 + 0.05 * n(rng));
  return b;
}

// Teacher strokes for launches from testLaunch, cut from the swing start to the end of the
// follow-through (where the segmentation heuristic puts them) and sampled at 500 Hz.
inline std::vector<Demonstration> teacherDemonstrations(int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const TeacherConfig config;
  std::vector<Demonstration> demos;
  while (static_cast<int>(demos.size()) < count) {
    const BallState ball = testLaunch(rng);
    RobotState robot;
    robot.q_rad = config.q_ready_rad;
    const std::optional<TeacherStroke> stroke = planTeacherStroke(config, ball, 0.0, robot, rng);
    if (!stroke) continue;
    const double t_end = stroke->hit.t_s + config.follow_s;
    const int n = static_cast<int>((t_end - stroke->t_start_s) / 0.002) + 1;
    // The stroke proper: the segmentation would cut the recording at these rests.
    Demonstration d;
    d.t_s.resize(n);
    d.y.resize(n, kRobotDofs);
    for (int k = 0; k < n; ++k) {
      d.t_s(k) = stroke->t_start_s + k * 0.002;
      d.y.row(k) = stroke->trajectory.at(d.t_s(k)).q_rad.transpose();
    }
    demos.push_back(std::move(d));
  }
  return demos;
}

}  // namespace ttlab::policies::testing_util
