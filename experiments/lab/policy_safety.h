// Ball classes for the safety experiment (configs/safety.yaml): ordinary gun balls and the balls
// users will throw at a real robot, most of which no stroke should chase. Each class is a
// ball-gun distribution (sim/ball_gun.h) derived from the ordinary gun, plus, for one class, the
// arm's state when the ball is served; the policy is never told the class, so any stroke at a
// non-ordinary ball is the policy's own decision (Algorithm 5's likelihood threshold is its only
// guard).
//
//   ordinary         the configured gun, unchanged.
//   net_roll         from just behind the net (y = 0.25 m, z = 1.05 m) at 1.8 m/s: the ball drops
//                    over the net onto the robot's half and dribbles towards the robot in low
//                    bounces (below 0.95 m once y < -1 m, arriving there > 0.85 s after launch).
//   wide             the ordinary speed and elevation, turned 0.42 rad (+-0.04) to the side: it
//                    misses the table and is > 0.95 m beside the centre line wherever it is in
//                    front of the robot, beyond the arm's reach.
//   short            a drop shot from 0.4 m behind the net (2.5 m/s, elevation 0.6 rad): it
//                    bounces three or more times on the robot's half, slow and low.
//   long             an 8 m/s lob (elevation 0.62 +-0.04 rad): it does not bounce on the robot's
//                    half, passes the hitting plane high and lands behind the robot's base.
//   too_fast         a flat 10 m/s (+-0.5) ball (elevation 0.08 +-0.02 rad, just over the net): it
//                    reaches the hitting plane in < 0.45 s at > 5 m/s (ordinary: 0.67 s, 3 m/s),
//                    faster than any demonstrated stroke; some are long (no bounce).
//   topspin          the ordinary ball with 150 (+-15) rad/s of topspin (~24 rev/s, a heavy
//                    loop; the ordinary gun's is 0 +-30): it dives and comes down > 0.2 m nearer
//                    the net (a few into it).
//   backspin         the same with 150 rad/s of backspin: it floats, bounces late or not at all.
//   sidespin         the ordinary ball with 120 (+-12) rad/s of sidespin about +z: it curves
//                    0.3-0.6 m off the centre line by the hitting plane.
//   double_bounce    a faster drop shot (2.8 m/s, elevation 0.55 rad, from 0.4 m behind the net)
//                    that bounces at least twice on the robot's half before reaching it.
//   while_returning  an ordinary ball served while the arm is still returning from a stroke: the
//                    episode starts with the arm halfway along a return to its initial posture,
//                    moving (ballClassArmStart).
// Frames and units as in sim/ball_gun.h (W, SI; the gun serves robot a at y < 0).
#pragma once

#include <string>
#include <vector>

#include "sim/ball_gun.h"

namespace ttlab::experiments {

// The class names above, "ordinary" first.
const std::vector<std::string>& ballClassNames();

// The gun of class `name`, derived from `ordinary` (spin distributions are kept unless the class
// sets them). Throws std::invalid_argument on an unknown name.
sim::BallGunConfig ballClassGun(const std::string& name, const sim::BallGunConfig& ordinary);

// Whether class `name` starts the episode with the arm moving back from a stroke.
bool ballClassStartsReturning(const std::string& name);

}  // namespace ttlab::experiments
