#include "policies/robot_interface.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace ttlab::policies {

JointTrajectory::JointTrajectory(double t0_s, double dt_s) : t0_s_(t0_s), dt_s_(dt_s) {
  TTLAB_CHECK(std::isfinite(t0_s), "JointTrajectory", "t0_s is ", t0_s, ", expected finite");
  TTLAB_CHECK(dt_s > 0.0 && std::isfinite(dt_s), "JointTrajectory", "dt_s is ", dt_s,
              ", expected > 0");
}

void JointTrajectory::append(const JointSample& sample) {
  TTLAB_CHECK(sample.q_rad.allFinite() && sample.qd_radps.allFinite() &&
                  sample.qdd_radps2.allFinite(),
              "JointTrajectory::append", "sample ", samples_.size(), " has non-finite entries");
  samples_.push_back(sample);
}

JointTrajectory JointTrajectory::hold(double t0_s, const RobotJoints& q_rad) {
  JointTrajectory trajectory(t0_s, 0.002);
  JointSample sample;
  sample.q_rad = q_rad;
  trajectory.append(sample);
  return trajectory;
}

double JointTrajectory::endTime() const {
  TTLAB_CHECK(!samples_.empty(), "JointTrajectory::endTime", "the trajectory is empty");
  return t0_s_ + (size() - 1) * dt_s_;
}

JointSample JointTrajectory::at(double t_s) const {
  TTLAB_CHECK(!samples_.empty(), "JointTrajectory::at", "the trajectory is empty");
  if (t_s <= t0_s_) return samples_.front();
  const double u = (t_s - t0_s_) / dt_s_;
  const int k = static_cast<int>(std::floor(u));
  if (k >= size() - 1) {
    JointSample last;
    last.q_rad = samples_.back().q_rad;
    return last;
  }
  const JointSample& a = samples_[k];
  const JointSample& b = samples_[k + 1];
  const double s = u - k;
  // Cubic Hermite basis on s in [0, 1]; velocities scale by dt.
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1;
  const double d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  JointSample out;
  out.q_rad = h00 * a.q_rad + h10 * dt_s_ * a.qd_radps + h01 * b.q_rad + h11 * dt_s_ * b.qd_radps;
  out.qd_radps = (d00 * a.q_rad + d01 * b.q_rad) / dt_s_ + d10 * a.qd_radps + d11 * b.qd_radps;
  out.qdd_radps2 = (1.0 - s) * a.qdd_radps2 + s * b.qdd_radps2;
  return out;
}

}  // namespace ttlab::policies
