// Camera timing: which simulation steps show a camera frame, the time each frame shows, and when
// its observation reaches the policy (vision latency). The pixels are the renderer's business
// (sim/renderer.h); this is only the clock.
//
// Frame k is due at t_k = phase_s + k / rate_hz (the cameras are hardware-triggered together, as
// in thesis section 1.1). A physics step of length dt covering t_k, i.e. t_step_end - dt < t_k <=
// t_step_end, shows frame k: `shown_s` is that step's end time (the state the renderer draws),
// `t_s` = t_k is the frame's timestamp, and ground truth can be interpolated to it exactly
// (World::ballAt). The frame's observation becomes available at t_k + latency_s.
#pragma once

#include <cstddef>
#include <deque>
#include <utility>

namespace ttlab::sim {

struct CameraTiming {
  double rate_hz = 180.0;   // thesis: 4 cameras at 180 Hz
  double phase_s = 0.0;     // time of frame 0
  double latency_s = 0.0;   // capture-to-observation latency of the vision pipeline
};

struct CameraFrame {
  long index = 0;
  double t_s = 0.0;          // timestamp: the instant the frame captures
  double shown_s = 0.0;      // simulation time of the state the renderer draws (step end)
  double available_s = 0.0;  // t_s + latency
};

class FrameClock {
 public:
  explicit FrameClock(const CameraTiming& timing = {});
  void reset();
  // After a step that ended at t_end_s with length dt_s: true and the frame if one was due in
  // (t_end_s - dt_s, t_end_s]. At most one frame per step (dt < frame period is checked).
  bool due(double t_end_s, double dt_s, CameraFrame& frame);
  const CameraTiming& timing() const { return timing_; }

 private:
  CameraTiming timing_;
  long next_ = 0;
};

// Holds observations until their availability time (the vision latency).
template <typename T>
class LatencyQueue {
 public:
  void push(double available_s, T value) { items_.emplace_back(available_s, std::move(value)); }
  // Pops the oldest item available at now_s into `out`; false if none is.
  bool pop(double now_s, T& out) {
    if (items_.empty() || items_.front().first > now_s) return false;
    out = std::move(items_.front().second);
    items_.pop_front();
    return true;
  }
  void clear() { items_.clear(); }
  std::size_t size() const { return items_.size(); }

 private:
  std::deque<std::pair<double, T>> items_;
};

}  // namespace ttlab::sim
