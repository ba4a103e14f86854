#include "policies/segmentation.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace ttlab::policies {

std::optional<double> detectHitTime(const std::vector<double>& t_s,
                                    const std::vector<Eigen::Vector3d>& p_WBall_m,
                                    const HitDetectionOptions& options) {
  TTLAB_CHECK(t_s.size() == p_WBall_m.size(), "detectHitTime", "t_s has ", t_s.size(),
              " entries and p_WBall_m ", p_WBall_m.size(), ", expected equal sizes");
  TTLAB_CHECK(options.window_frames >= 1, "detectHitTime", "window_frames is ",
              options.window_frames, ", expected >= 1");
  const Eigen::Vector3d dir = options.toward_robot_W.normalized();
  std::vector<double> s, t;
  for (std::size_t k = 0; k < t_s.size(); ++k) {
    if (!p_WBall_m[k].allFinite()) continue;
    s.push_back(dir.dot(p_WBall_m[k]));
    t.push_back(t_s[k]);
  }
  const int n = static_cast<int>(s.size());
  // Running median of 5 (shorter at the ends).
  std::vector<double> med(n);
  for (int k = 0; k < n; ++k) {
    const int lo = std::max(0, k - 2), hi = std::min(n - 1, k + 2);
    std::vector<double> window(s.begin() + lo, s.begin() + hi + 1);
    std::nth_element(window.begin(), window.begin() + window.size() / 2, window.end());
    med[k] = window[window.size() / 2];
  }
  const int w = options.window_frames;
  for (int k = w; k + w < n; ++k) {
    bool peak = true;
    for (int j = k - w; j <= k + w && peak; ++j) peak = med[j] <= med[k];
    if (!peak) continue;
    if (med[k] - med[k - w] >= options.min_travel_m && med[k] - med[k + w] >= options.min_travel_m) {
      return t[k];
    }
  }
  return std::nullopt;
}

std::optional<StrokeSegment> segmentStroke(const std::vector<double>& t_s,
                                           const std::vector<RobotJoints>& qd_radps,
                                           double t_hit_s, double rest_speed_radps) {
  TTLAB_CHECK(t_s.size() == qd_radps.size(), "segmentStroke", "t_s has ", t_s.size(),
              " entries and qd_radps ", qd_radps.size(), ", expected equal sizes");
  TTLAB_CHECK(rest_speed_radps >= 0.0, "segmentStroke", "rest_speed_radps is ",
              rest_speed_radps, ", expected >= 0");
  const int n = static_cast<int>(t_s.size());
  if (n < 3 || !(t_hit_s > t_s.front() && t_hit_s < t_s.back())) return std::nullopt;
  int hit = 0;
  while (hit + 1 < n && t_s[hit + 1] <= t_hit_s) ++hit;
  int joint = 0;
  qd_radps[hit].cwiseAbs().maxCoeff(&joint);
  auto resting = [&](int k) { return qd_radps[k].norm() <= rest_speed_radps; };
  int begin = -1;
  for (int k = hit - 1; k >= 0; --k) {
    if (resting(k)) {
      begin = k;
      break;
    }
  }
  int end = -1;
  for (int k = hit + 1; k < n; ++k) {
    if (resting(k)) {
      end = k;
      break;
    }
  }
  if (begin < 0 || end < 0) return std::nullopt;
  return StrokeSegment{begin, end, t_s[begin], t_s[end], joint};
}

}  // namespace ttlab::policies
