// Tests for sim/camera_clock.h.
#include "sim/camera_clock.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ttlab::sim {
namespace {

TEST(FrameClock, OneFramePerPeriodAtTheStepThatCoversIt) {
  FrameClock clock({180.0, 0.0, 0.004});
  const double dt = 0.001;
  std::vector<CameraFrame> frames;
  for (int i = 1; i <= 1000; ++i) {
    CameraFrame f;
    if (clock.due(i * dt, dt, f)) frames.push_back(f);
  }
  // 1 s at 180 Hz: frames 0..180 (t = 0 .. 1.0 s).
  ASSERT_EQ(frames.size(), 181u);
  for (size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(frames[k].index, static_cast<long>(k));
    EXPECT_NEAR(frames[k].t_s, k / 180.0, 1e-12);
    // The step that shows it ends at or after the timestamp, at most one step later.
    EXPECT_GE(frames[k].shown_s, frames[k].t_s - 1e-12);
    EXPECT_LE(frames[k].shown_s - frames[k].t_s, dt + 1e-12);
    EXPECT_NEAR(frames[k].available_s, frames[k].t_s + 0.004, 1e-12);
  }
}

TEST(LatencyQueue, ReleasesInOrderAfterTheLatency) {
  LatencyQueue<int> q;
  q.push(0.010, 1);
  q.push(0.015, 2);
  int out = 0;
  EXPECT_FALSE(q.pop(0.009, out));
  EXPECT_TRUE(q.pop(0.010, out));
  EXPECT_EQ(out, 1);
  EXPECT_FALSE(q.pop(0.012, out));
  EXPECT_TRUE(q.pop(0.020, out));
  EXPECT_EQ(out, 2);
  EXPECT_EQ(q.size(), 0u);
}

}  // namespace
}  // namespace ttlab::sim
