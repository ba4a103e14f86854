#include "vision/synthetic_images.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/check.h"

namespace ttlab::vision {

namespace {

// The ball as a shaded sphere over `img`, anti-aliased by 4x4 supersampling of each pixel's
// coverage.
void drawShadedBall(const BallLabel& ball, double light, cv::Mat* img) {
  const int w = img->cols, h = img->rows;
  const int r0 = std::max(0, static_cast<int>(ball.v_px - ball.radius_px - 1));
  const int r1 = std::min(h - 1, static_cast<int>(ball.v_px + ball.radius_px + 1));
  const int c0 = std::max(0, static_cast<int>(ball.u_px - ball.radius_px - 1));
  const int c1 = std::min(w - 1, static_cast<int>(ball.u_px + ball.radius_px + 1));
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      int inside = 0;
      for (int sy = 0; sy < 4; ++sy) {
        for (int sx = 0; sx < 4; ++sx) {
          const double du = c - 0.375 + 0.25 * sx - ball.u_px;
          const double dv = r - 0.375 + 0.25 * sy - ball.v_px;
          inside += du * du + dv * dv <= ball.radius_px * ball.radius_px;
        }
      }
      if (inside == 0) continue;
      const double a = inside / 16.0;
      const double shade = light * (0.85 - 0.25 * (r - ball.v_px) / ball.radius_px);
      cv::Vec3b& px = img->at<cv::Vec3b>(r, c);
      const double ball_rgb[3] = {255.0 * shade, 140.0 * shade, 26.0 * shade};
      for (int ch = 0; ch < 3; ++ch) {
        px[ch] = cv::saturate_cast<std::uint8_t>(a * std::min(255.0, ball_rgb[ch]) + (1 - a) * px[ch]);
      }
    }
  }
}

}  // namespace

LabelledImage synthesizeBallImage(const SyntheticImageOptions& o, std::mt19937_64& rng) {
  TTLAB_CHECK(o.width_px >= 16 && o.height_px >= 16, "synthesizeBallImage", "image is ",
              o.width_px, "x", o.height_px, ", expected at least 16x16");
  TTLAB_CHECK(o.min_radius_px > 0 && o.max_radius_px >= o.min_radius_px, "synthesizeBallImage",
              "expected 0 < min_radius_px <= max_radius_px");
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int w = o.width_px, h = o.height_px;
  LabelledImage out;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(89, 89, 97));  // floor
  // Table: a blue quadrilateral with white border and centre lines.
  const double tx = w * (0.15 + 0.2 * unit(rng)), ty = h * (0.2 + 0.2 * unit(rng));
  const double tw = w * (0.4 + 0.3 * unit(rng)), th = h * (0.3 + 0.3 * unit(rng));
  const double skew = w * 0.1 * (unit(rng) - 0.5);
  std::vector<cv::Point> table = {cv::Point(tx + skew, ty), cv::Point(tx + tw + skew, ty),
                                  cv::Point(tx + tw, ty + th), cv::Point(tx, ty + th)};
  cv::fillConvexPoly(img, table, cv::Scalar(13, 51, 115), cv::LINE_AA);
  cv::polylines(img, table, true, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  cv::line(img, (table[0] + table[1]) / 2, (table[2] + table[3]) / 2, cv::Scalar(255, 255, 255),
           1, cv::LINE_AA);
  // Arm-like bars and distractors.
  const cv::Scalar colours[] = {{217, 217, 222}, {250, 250, 250}, {224, 172, 140},
                                {200, 150, 120}, {200, 40, 40},   {230, 210, 60},
                                {30, 30, 30},    {120, 80, 50},   {240, 200, 170}};
  for (int k = 0; k < o.distractors; ++k) {
    const cv::Scalar c = colours[static_cast<int>(unit(rng) * 9) % 9];
    const cv::Point p(static_cast<int>(unit(rng) * w), static_cast<int>(unit(rng) * h));
    const double kind = unit(rng);
    if (kind < 0.4) {
      const cv::Point q(p.x + static_cast<int>((unit(rng) - 0.5) * w * 0.4),
                        p.y + static_cast<int>((unit(rng) - 0.5) * h * 0.4));
      cv::line(img, p, q, c, 3 + static_cast<int>(unit(rng) * 12), cv::LINE_AA);
    } else if (kind < 0.75) {
      cv::circle(img, p, 3 + static_cast<int>(unit(rng) * 25), c, cv::FILLED, cv::LINE_AA);
    } else {
      cv::rectangle(img, p,
                    p + cv::Point(5 + static_cast<int>(unit(rng) * 60),
                                  5 + static_cast<int>(unit(rng) * 60)),
                    c, cv::FILLED);
    }
  }
  if (unit(rng) < o.ball_probability) {
    BallLabel ball;
    ball.radius_px = o.min_radius_px + unit(rng) * (o.max_radius_px - o.min_radius_px);
    ball.u_px = ball.radius_px + unit(rng) * (w - 1 - 2 * ball.radius_px);
    ball.v_px = ball.radius_px + unit(rng) * (h - 1 - 2 * ball.radius_px);
    // Shaded sphere: brightness falls from 1.1 at the top to 0.6 at the bottom.
    const double light = 0.85 + 0.3 * unit(rng);
    drawShadedBall(ball, light, &img);
    out.balls.push_back(ball);
  }
  if (o.noise_px > 0) {
    cv::Mat noise(h, w, CV_16SC3);
    std::normal_distribution<double> n(0.0, o.noise_px);
    for (int r = 0; r < h; ++r) {
      cv::Vec3s* row = noise.ptr<cv::Vec3s>(r);
      for (int c = 0; c < w; ++c) {
        row[c] = cv::Vec3s(static_cast<short>(std::lround(n(rng))), static_cast<short>(std::lround(n(rng))),
                           static_cast<short>(std::lround(n(rng))));
      }
    }
    cv::Mat sum;
    cv::add(img, noise, sum, cv::noArray(), CV_16SC3);
    sum.convertTo(img, CV_8UC3);
  }
  out.rgb = img;
  return out;
}

}  // namespace ttlab::vision
