// Tests for policies/segmentation.h.
#include "policies/segmentation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "policies/teacher_policy.h"

namespace ttlab::policies {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A ball that approaches along -y at 4 m/s, is hit at t = 0.5 s and leaves at 3 m/s, with
// 1 cm noise and every fifth frame missing.
void ballRecording(std::vector<double>* t, std::vector<Eigen::Vector3d>* p) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int k = 0; k <= 180; ++k) {
    const double tk = k / 180.0;
    const double y = tk < 0.5 ? -4.0 * tk : -2.0 + 3.0 * (tk - 0.5);
    t->push_back(tk);
    if (k % 5 == 4) {
      p->push_back(Eigen::Vector3d::Constant(kNaN));
    } else {
      p->push_back(Eigen::Vector3d(noise(rng), y + noise(rng), 1.0 + noise(rng)));
    }
  }
}

TEST(DetectHitTime, FindsTheDirectionChange) {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  ballRecording(&t, &p);
  const std::optional<double> hit = detectHitTime(t, p);
  ASSERT_TRUE(hit.has_value());
  // Within two camera frames (one may be missing next to the hit, noise moves the peak).
  EXPECT_NEAR(*hit, 0.5, 2.0 / 180.0);
  // An isolated outlier 1 m towards the robot before the hit does not fake a turn.
  p[40] = p[40] + Eigen::Vector3d(0.0, -1.0, 0.0);
  const std::optional<double> with_outlier = detectHitTime(t, p);
  ASSERT_TRUE(with_outlier.has_value());
  EXPECT_NEAR(*with_outlier, 0.5, 2.0 / 180.0);
}

TEST(DetectHitTime, NoChangeNoHit) {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k < 100; ++k) {
    t.push_back(k / 180.0);
    p.push_back(Eigen::Vector3d(0.0, -4.0 * k / 180.0, 1.0));
  }
  EXPECT_FALSE(detectHitTime(t, p).has_value());
  EXPECT_THAT([&] { detectHitTime(t, {}); },
              testing::ThrowsMessage<std::invalid_argument>(
                  "detectHitTime: t_s has 100 entries and p_WBall_m 0, expected equal sizes"));
}

TEST(SegmentStroke, FindsTheStrokeOfATeacherTrajectoryWithRestAroundIt) {
  // Rest, then the teacher's quintic stroke (swing 0.4 s, follow-through 0.25 s, back 0.6 s),
  // then rest again; velocities with 0.005 rad/s sensor noise.
  const double dt = 0.002;
  RobotJoints q_ready, q_hit, qd_hit;
  q_ready << 0.0, 0.95, 0.0, 2.0, 0.0, 0.65, 0.0;
  q_hit << 0.4, 0.8, -0.2, 1.6, 0.1, 0.4, 0.0;
  qd_hit << 2.5, -0.5, -0.8, -1.5, 0.3, 0.0, 0.0;
  JointSample ready;
  ready.q_rad = q_ready;
  const double t_start = 1.0, t_hit = 1.4;
  const JointTrajectory stroke =
      strokeTrajectory(ready, t_start, q_hit, qd_hit, t_hit, 0.25, q_ready, 0.6, dt);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.005);
  std::vector<double> t;
  std::vector<RobotJoints> qd;
  for (double tk = 0.0; tk < 4.0; tk += dt) {
    t.push_back(tk);
    RobotJoints v = stroke.at(tk).qd_radps;
    if (tk < t_start) v.setZero();
    for (int j = 0; j < kRobotDofs; ++j) v(j) += noise(rng);
    qd.push_back(v);
  }
  const std::optional<StrokeSegment> seg = segmentStroke(t, qd, t_hit, 0.03);
  ASSERT_TRUE(seg.has_value());
  EXPECT_EQ(seg->joint, 0);  // the fastest joint at the hit
  // The noise-free trajectory's last time before the hit and first time after it where |qd| is
  // below the 0.03 rad/s rest threshold: the quintic leaves rest slowly (|qd| ~ t^2), so this
  // is some tens of ms after t_start, and before the end of the follow-through.
  double begin_true = 0.0, end_true = 0.0;
  for (double tk = t_start; tk < t_hit; tk += 1e-4) {
    if (stroke.at(tk).qd_radps.norm() <= 0.03) begin_true = tk;
  }
  for (double tk = t_hit + 0.25; tk > t_hit; tk -= 1e-4) {
    if (stroke.at(tk).qd_radps.norm() <= 0.03) end_true = tk;
  }
  EXPECT_GT(begin_true, t_start);
  EXPECT_LT(begin_true, t_start + 0.08);
  EXPECT_LT(end_true, t_hit + 0.25);
  EXPECT_GT(end_true, t_hit + 0.17);
  // 0.005 rad/s noise per joint (0.013 in norm) against a threshold of 0.03 moves the detected
  // ends by a few samples.
  EXPECT_NEAR(seg->t_begin_s, begin_true, 0.012);
  EXPECT_NEAR(seg->t_end_s, end_true, 0.012);
  EXPECT_LT(seg->t_begin_s, t_hit);
  EXPECT_GT(seg->t_end_s, t_hit);
}

TEST(SegmentStroke, CutOffRecordingIsDiscarded) {
  std::vector<double> t;
  std::vector<RobotJoints> qd;
  for (int k = 0; k < 100; ++k) {
    t.push_back(k * 0.01);
    qd.push_back(RobotJoints::Constant(1.0 + k * 0.01));  // moving throughout, no crossing
  }
  EXPECT_FALSE(segmentStroke(t, qd, 0.5).has_value());
  EXPECT_FALSE(segmentStroke(t, qd, 5.0).has_value());  // hit outside the recording
}

}  // namespace
}  // namespace ttlab::policies
