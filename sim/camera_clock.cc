#include "sim/camera_clock.h"

#include <cmath>

#include "core/check.h"

namespace ttlab::sim {

FrameClock::FrameClock(const CameraTiming& timing) : timing_(timing) {
  TTLAB_CHECK(std::isfinite(timing.rate_hz) && timing.rate_hz > 0.0, "FrameClock", "rate_hz is ",
              timing.rate_hz, ", expected > 0");
  TTLAB_CHECK(std::isfinite(timing.latency_s) && timing.latency_s >= 0.0, "FrameClock",
              "latency_s is ", timing.latency_s, ", expected >= 0");
  TTLAB_CHECK(std::isfinite(timing.phase_s) && timing.phase_s >= 0.0, "FrameClock", "phase_s is ",
              timing.phase_s, ", expected >= 0");
}

void FrameClock::reset() { next_ = 0; }

bool FrameClock::due(double t_end_s, double dt_s, CameraFrame& frame) {
  TTLAB_CHECK(dt_s < 1.0 / timing_.rate_hz, "FrameClock::due", "step of ", dt_s,
              " s is not shorter than the frame period ", 1.0 / timing_.rate_hz, " s");
  const double t_k = timing_.phase_s + static_cast<double>(next_) / timing_.rate_hz;
  // A tiny tolerance so a frame due exactly at a step end (t_k == t_end in exact arithmetic)
  // is not pushed to the next step by rounding.
  if (t_k > t_end_s + 1e-12) return false;
  frame.index = next_;
  frame.t_s = t_k;
  frame.shown_s = t_end_s;
  frame.available_s = t_k + timing_.latency_s;
  ++next_;
  return true;
}

}  // namespace ttlab::sim
