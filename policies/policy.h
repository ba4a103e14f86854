// What an episode loop drives: a table tennis policy as a state machine stepped by update(),
// which reads the robot and the ball observer and may send the robot a new desired trajectory.
// Call update() often (at every camera frame or control tick); it returns quickly and never
// blocks, so a simulation can advance between calls and a real robot's loop can call it alike.
// reset() starts a new ball (Algorithm 5, line 2: go back to the initial state).
#pragma once

#include <string>

#include "policies/ball_observer.h"
#include "policies/robot_interface.h"

namespace ttlab::policies {

class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string name() const = 0;
  virtual void reset(RobotInterface& robot) = 0;
  virtual void update(RobotInterface& robot, BallObserver& observer) = 0;
  // Whether later observations can still change what the policy does for this ball. False once
  // its movement is fixed (a stroke executing, or the ball given up), so a simulation may stop
  // producing frames that nobody reads.
  virtual bool observing() const { return true; }
};

}  // namespace ttlab::policies
