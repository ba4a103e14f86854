// The ball-observer interface policies read the ball from: time-stamped 3D ball positions as the
// vision system (or a test's script) produces them. Frames and units: p_WBall in the world frame
// W, metres; t_s on the robot's clock (simulation time in sim). A frame in which vision saw
// nothing is an observation with NaN position (core/forecast/ball_forecaster.h's BallObservation), so
// "missing" is ordinary input, as are outliers.
#pragma once

#include <vector>

#include "core/forecast/ball_forecaster.h"

namespace ttlab::policies {

class BallObserver {
 public:
  virtual ~BallObserver() = default;
  // Appends the observations that became available since the previous call (time-ordered,
  // non-decreasing t_s) to *out and returns how many were appended.
  virtual int poll(std::vector<BallObservation>* out) = 0;
};

}  // namespace ttlab::policies
