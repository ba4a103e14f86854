// Does the geometric vision of the forecasting experiments (experiments/lab/forecast_vision.h) behave
// like the rendered vision pipeline on the same flights? The forecasting experiments' spin data
// set is geometric vision whose noise, gaps and outliers are meant to match rendered vision's
// statistics; a rendered subset shows whether the two agree.
//
//   vision_agreement  cell = one `pipeline`; trial = one 180 Hz frame of a recorded MuJoCo gun
//            flight with spin (`recorded`: a `ttlab record` folder, e.g. configs/record_spin.yaml;
//            frames from the first with z < floor_z_m on are cut, as in tracker_reliability).
//            Trial t is frame (t mod S) * frame_stride of flight first_flight + t div S, where
//            S = ceil(max_frames / frame_stride); a slot past the flight's end is an empty trial
//            (all NaN, "valid" 0), so trials = flights * S covers `flights` flights.
//   rendered:  the scene as recorded (both arms parked straight up, q = 0, as `ttlab record`
//            with park_robot; the gun at the launch point aimed along the first frame's
//            displacement corrected for gravity, within ~0.5 deg of the recorded aim), the ball
//            at the recorded position, the scene's 4 ceiling cameras rendered (OSMesa, 640x480),
//            the 5x5 unit + Algorithm 6 per image (trained in prepare() on `train_frames` rendered
//            frames from makeRng(train_seed) as table_3_1_rendered, or loaded from `classifier`),
//            then consensus.
//   rendered_region: as rendered, but each camera renders and searches only its tracked region
//            (experiments/lab/policy_vision.h's gateRegion with the tracker's defaults: noise_std_m
//            0.01, gate_chi2 16.27, and region.margin_px, region.min_px) around the gating
//            forecast of the physics forecaster for this frame, from the flight's frames 0 .. k-1
//            at 180 Hz as a tracker would hold them: the recorded positions + N(0,
//            region.history_noise_m^2) per axis, drawn from makeRng(region.history_seed, {flight,
//            frame}) so every trial sees the same history. The first bootstrap_frames (10)
//            frames of a flight are full frames (acquisition). The forecast never loses the ball
//            here, so this pipeline isolates what searching a region instead of the image
//            changes; losing and re-acquiring a track is BM_VisionEpisode's (policy_bench).
//   geometric: experiments/lab/forecast_vision.h with `vision.*` (by default the values meant for
//            the forecasting experiments' spin dataset: 1.3 px noise, detection_outlier_prob
//            0.05, detection_miss_prob 0.05, robust consensus with the play-volume gate). Its
//            per-camera reports are needed, so the runner repeats GeometricVision's steps
//            (simulateDetections, then each report lost with detection_miss_prob, then
//            consensus) and checks on every frame that the position equals
//            GeometricVision::observe from the same generator state, bit for bit (a runner
//            error otherwise).
// Both pipelines use vision.consensus, epsilon_px and gate_m for consensus; pixel_noise_px,
// detection_outlier_prob and detection_miss_prob concern the geometric one only.
//
// Per camera and frame: in view = the true centre projects inside the image (the label of
// experiments/lab/vision_rendered.h and the "visible" of vision/detection_sim.h); a report is an
// inlier if it is within outlier_px of the projected truth (and the ball is in view), else an
// outlier. hidden (rendered only) = in view but the line of sight to the centre is blocked by a
// drawn geom (table, net, arm, gun). in_region (rendered_region only) = in view and the true
// centre lies in the camera's region. 3D: a position is gross if > gross_error_cm off.
// Result row per pipeline: detection_rate = inlier reports / in-view camera-frames;
// outlier_rate = outlier reports / camera-frames (the unit of GeometricVision's detection_outlier_prob);
// inlier pixel error (distance to the projected truth): median, sd, and px_sigma_axis =
// sqrt(mean(du^2 + dv^2) / 2), the per-axis Gaussian sigma it corresponds to (what pixel_noise_px is),
// px_bias_{u,v}_px; region_miss_rate = in-view camera-frames with the ball outside the region /
// in-view camera-frames (rendered_region; full frames count as in); px_per_image = mean pixels
// rendered per camera image (rendered pipelines); reacquire: per camera, each time the ball
// becomes visible again (in view and not hidden after a frame where it was hidden or out of view,
// frames in trial order) the frames until the camera's next inlier report: reacquire_events,
// reacquire_frames_mean (over the events re-detected within the flight, in 180 Hz frames) and
// reacquire_censored (events never re-detected); position_rate = frames with a 3D position / frames; error_cm mean/sd/median
// over non-gross positions; gross_rate = gross / positions. The geometric parameters that would
// reproduce a row: fit_pixel_noise_px = px_sigma_axis, fit_detection_miss_prob = 1 - detection_rate -
// outlier_rate and fit_detection_outlier_prob = outlier_rate / (detection_rate + outlier_rate), from
// detection = (1 - p_o)(1 - p_m) and outlier = p_o (1 - p_m) when the ball is in view of every
// camera (the geometric row therefore recovers its own parameters, up to the frames with the ball
// out of some camera's view).
// 95% intervals (rates and mean errors): frames of one flight are correlated, so each is the
// cluster-robust (by flight) interval of the ratio estimator, t with flights - 1 dof, widened for
// rates to include the pooled Wilson interval (which keeps zero counts from giving [0, 0]).
// Medians and sds have none. Deterministic: rendering and detection are, the geometric draws come
// from the trial's generator.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "core/check.h"
#include "experiments/harness/experiment.h"
#include "experiments/harness/stats.h"
#include "experiments/lab/forecast_vision.h"
#include "experiments/lab/media.h"
#include "experiments/lab/policy_vision.h"
#include "experiments/lab/vision_rendered.h"
#include "core/random.h"
#include "core/ball/ball_tracker.h"
#include "core/forecast/physics_forecaster.h"
#include "sim/renderer.h"
#include "sim/world.h"
#include "vision/ball_detector.h"
#include "vision/consensus.h"
#include "vision/detection_sim.h"

namespace ttlab::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kFrameDt_s = 1.0 / 180.0;
constexpr int kCameras = 4;  // the scene's ceiling cameras (models/cameras.xml)

// Trial record layout: kFlight, kFrame, kValid, then per camera kPerCamera values, then 3D.
enum Head { kFlight, kFrame, kValid, kHeadCount };
enum PerCamera { kInView, kHidden, kReported, kInlier, kOutlier, kDu, kDv, kInRegion, kPixels, kPerCamera };
enum Tail { kPosition, kError, kGross, kTailCount };
constexpr int kTailStart = kHeadCount + kCameras * kPerCamera;
constexpr int kRecordSize = kTailStart + kTailCount;

int cameraIndex(int camera, PerCamera what) { return kHeadCount + camera * kPerCamera + what; }

// A ratio sum(a) / sum(b) over flights with its cluster-robust 95% interval.
struct Ratio {
  double value = kNaN;
  Interval ci{kNaN, kNaN};
};

Ratio clusterRatio(const std::vector<double>& a, const std::vector<double>& b, bool is_rate) {
  Ratio r;
  double sa = 0.0, sb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sa += a[i];
    sb += b[i];
  }
  if (sb <= 0.0) return r;
  r.value = sa / sb;
  const int n = static_cast<int>(a.size());
  double half = kNaN;
  if (n >= 2) {
    double ss = 0.0;
    for (int i = 0; i < n; ++i) ss += (a[i] - r.value * b[i]) * (a[i] - r.value * b[i]);
    const double se = std::sqrt(ss * n / (n - 1.0)) / sb;
    half = studentTQuantile(0.95, n - 1.0) * se;
  }
  r.ci = {r.value - half, r.value + half};
  if (is_rate) {
    const Interval w = wilsonInterval(std::llround(sa), std::llround(sb));
    r.ci.lo = std::max(0.0, std::isfinite(half) ? std::min(r.ci.lo, w.lo) : w.lo);
    r.ci.hi = std::min(1.0, std::isfinite(half) ? std::max(r.ci.hi, w.hi) : w.hi);
  }
  return r;
}

class VisionAgreement final : public Experiment {
 public:
  explicit VisionAgreement(const Params& p) {
    const std::string pipeline = p.choice("pipeline", {"rendered", "rendered_region", "geometric"});
    rendered_ = pipeline != "geometric";
    regions_ = pipeline == "rendered_region";
    const Params region = p.section("region");
    region_margin_px_ = region.number("margin_px", 6.0, 0.0, 1000.0);
    region_min_px_ = static_cast<int>(region.integer("min_px", 24, 1, 100000));
    history_noise_m_ = region.number("history_noise_m", 0.005, 0.0, 1.0);
    history_seed_ = static_cast<std::uint64_t>(region.integer("history_seed", 1, 0));
    recorded_path_ = p.path("recorded");
    floor_z_m_ = p.number("floor_z_m", 0.1, -10.0, 10.0);
    first_flight_ = static_cast<int>(p.integer("first_flight", 0, 0, 10000000));
    max_frames_ = static_cast<int>(p.integer("max_frames", 270, 1, 100000));
    frame_stride_ = static_cast<int>(p.integer("frame_stride", 1, 1, 100000));
    outlier_px_ = p.number("outlier_px", 10.0, 1e-6);
    gross_m_ = 0.01 * p.number("gross_error_cm", 10.0, 1e-6);
    vision_ = readGeometricVisionConfig(p.section("vision"));
    if (!vision_.rig_path.empty()) {
      p.fail("vision", "vision.rig is not allowed: both pipelines see the scene's 4 cameras");
    }
    classifier_path_ = p.has("classifier") ? p.path("classifier") : "";
    train_frames_ = static_cast<int>(p.integer("train_frames", 40, 1, 100000));
    train_seed_ = static_cast<std::uint64_t>(p.integer("train_seed", 1, 0));
    detector_options_ = readDetectorOptions(p.section("detector"));
    options_.method = vision_.consensus;
    options_.epsilon_px = vision_.epsilon_px;
    options_.workspace_W = vision_.gate_W;
  }

  std::vector<MetricSpec> metrics() const override {
    std::vector<MetricSpec> m = {{"flight"}, {"frame"}, {"valid"}};
    const char* names[kPerCamera] = {"in_view", "hidden", "reported", "inlier",   "outlier",
                                     "du_px",   "dv_px",  "in_region", "pixels"};
    for (int c = 0; c < kCameras; ++c) {
      for (const char* name : names) m.push_back({"cam" + std::to_string(c) + "_" + name});
    }
    m.push_back({"position"});
    m.push_back({"error_cm"});
    m.push_back({"gross"});
    return m;
  }

  void prepare(std::mt19937_64&) override {
    flights_ = readRecordedFlights(recorded_path_, floor_z_m_);
    geometric_ = std::make_unique<GeometricVision>(vision_);
    if (rendered_) {
      if (!classifier_path_.empty()) {
        classifier_ = vision::BallClassifier::loadText(classifier_path_);
      } else {
        std::mt19937_64 rng = makeRng(train_seed_, {0});
        classifier_ = trainOnRenderedFrames(train_frames_, rng);
      }
      rig_ = RenderedLab().rig();  // as the renderer sees it (read back from the compiled MJCF)
    } else {
      rig_ = geometric_->rig();
    }
    TTLAB_CHECK(static_cast<int>(rig_.cameras.size()) == kCameras, "vision_agreement",
                "the rig has ", rig_.cameras.size(), " cameras, expected ", kCameras);
    model_ = std::make_unique<vision::ConsensusModel>(rig_);
  }

  TrialRecord runTrial(std::int64_t trial, std::mt19937_64& rng) const override {
    const std::int64_t slots = (max_frames_ + frame_stride_ - 1) / frame_stride_;
    const std::int64_t flight = first_flight_ + trial / slots;
    const std::int64_t frame = (trial % slots) * frame_stride_;
    TTLAB_CHECK(flight < static_cast<std::int64_t>(flights_.size()), "vision_agreement", "trial ",
                trial, " needs flight ", flight, " but ", recorded_path_, " has ",
                flights_.size(), " (set trials <= flights * ", slots, ")");
    TrialRecord r(kRecordSize, kNaN);
    r[kFlight] = static_cast<double>(flight);
    r[kFrame] = static_cast<double>(frame);
    const std::vector<Eigen::Vector3d>& path = flights_[static_cast<std::size_t>(flight)];
    if (frame >= static_cast<std::int64_t>(path.size())) {
      r[kValid] = 0.0;
      return r;
    }
    r[kValid] = 1.0;
    const Eigen::Vector3d& p_W = path[static_cast<std::size_t>(frame)];

    thread_local std::vector<vision::Observation> obs;
    obs.clear();
    const std::mt19937_64 rng_before = rng;  // for the check against GeometricVision below
    if (rendered_) {
      renderAndDetect(path, flight, frame, p_W, &r, &obs);
    } else {
      simulate(p_W, rng, &obs);
    }
    for (int c = 0; c < kCameras; ++c) {
      const auto uv = rig_.cameras[c].project(p_W);
      const bool in_view = uv && rig_.cameras[c].isInImage(*uv);
      r[cameraIndex(c, kInView)] = in_view;
      r[cameraIndex(c, kReported)] = 0.0;
      for (const vision::Observation& o : obs) {
        if (o.camera != c) continue;
        const double du = in_view ? o.u_px - uv->x() : kNaN, dv = in_view ? o.v_px - uv->y() : kNaN;
        const bool inlier = in_view && std::hypot(du, dv) <= outlier_px_;
        r[cameraIndex(c, kReported)] = 1.0;
        r[cameraIndex(c, kInlier)] = inlier;
        r[cameraIndex(c, kOutlier)] = !inlier;
        r[cameraIndex(c, kDu)] = inlier ? du : kNaN;
        r[cameraIndex(c, kDv)] = inlier ? dv : kNaN;
      }
    }

    thread_local vision::ConsensusWorkspace workspace;
    thread_local vision::ConsensusResult result;
    vision::consensusTriangulate(*model_, obs, options_, &workspace, &result);
    r[kTailStart + kPosition] = result.found;
    if (result.found) {
      const double e_m = (result.p_W - p_W).norm();
      r[kTailStart + kError] = 100.0 * e_m;
      r[kTailStart + kGross] = e_m > gross_m_;
    }
    if (!rendered_) {
      // The repeated steps must be GeometricVision's (see the top of this file).
      std::mt19937_64 same_draws = rng_before;
      const Eigen::Vector3d expected = geometric_->observe(p_W, same_draws);
      const bool same = result.found ? expected == result.p_W : !expected.allFinite();
      TTLAB_CHECK(same, "vision_agreement", "frame ", frame, " of flight ", flight,
                  ": the geometric steps diverge from GeometricVision::observe");
    }
    return r;
  }

  std::vector<ResultRow> aggregate(const std::vector<TrialRecord>& trials) const override {
    const AgreementSums sums = sumPerFlight(trials);
    const std::map<int, std::vector<double>>& per_flight = sums.per_flight;
    const std::vector<double>& radial_px = sums.radial_px;
    const std::vector<double>& du_px = sums.du_px;
    const std::vector<double>& dv_px = sums.dv_px;
    const std::vector<double>& error_cm = sums.error_cm;
    auto column = [&](Sum k) {
      std::vector<double> v;
      for (const auto& [flight, s] : per_flight) v.push_back(s[k]);
      return v;
    };
    auto total = [&](Sum k) {
      double x = 0.0;
      for (double v : column(k)) x += v;
      return x;
    };
    ResultRow row;
    auto addRatio = [&](const std::string& name, Sum num, Sum den, bool is_rate) {
      const Ratio q = clusterRatio(column(num), column(den), is_rate);
      row.add(name, q.value);
      row.add(name + "_ci95_lo", q.ci.lo);
      row.add(name + "_ci95_hi", q.ci.hi);
      return q.value;
    };
    auto orNaN = [](const std::vector<double>& v, double (*f)(const std::vector<double>&)) {
      return v.size() >= 2 ? f(v) : kNaN;
    };
    auto medianOf = [](const std::vector<double>& v) { return v.empty() ? kNaN : median(v); };

    row.add("pipeline", std::string(regions_ ? "rendered_region" : rendered_ ? "rendered" : "geometric"));
    row.add("flights", static_cast<double>(per_flight.size()));
    row.add("frames", total(sFrames));
    row.add("in_view_rate", total(sInView) / total(sCameraFrames));
    row.add("hidden_rate", rendered_ ? total(sHidden) / total(sInView) : kNaN);
    const double detection = addRatio("detection_rate", sInlier, sInView, true);
    const double outlier = addRatio("outlier_rate", sOutlier, sCameraFrames, true);
    row.add("px_error_median", medianOf(radial_px));
    row.add("px_error_sd", orNaN(radial_px, stddev));
    double sq = 0.0;
    for (std::size_t i = 0; i < du_px.size(); ++i) sq += du_px[i] * du_px[i] + dv_px[i] * dv_px[i];
    const double sigma_axis = du_px.empty() ? kNaN : std::sqrt(sq / (2.0 * du_px.size()));
    row.add("px_sigma_axis", sigma_axis);
    row.add("px_bias_u_px", du_px.empty() ? kNaN : mean(du_px));
    row.add("px_bias_v_px", dv_px.empty() ? kNaN : mean(dv_px));
    if (regions_) {
      addRatio("region_miss_rate", sRegionMiss, sInView, true);
    } else {
      for (const char* suffix : {"", "_ci95_lo", "_ci95_hi"}) row.add(std::string("region_miss_rate") + suffix, kNaN);
    }
    row.add("px_per_image", rendered_ ? total(sPixels) / total(sCameraFrames) : kNaN);
    const Reacquisition re = reacquisition(trials);
    row.add("reacquire_events", static_cast<double>(re.events));
    row.add("reacquire_frames_mean", re.detected > 0 ? re.frames_sum / re.detected : kNaN);
    row.add("reacquire_censored", static_cast<double>(re.events - re.detected));
    addRatio("position_rate", sPositions, sFrames, true);
    addRatio("error_cm", sErrorSum, sNonGross, false);
    row.add("error_std_cm", orNaN(error_cm, stddev));
    row.add("error_median_cm", medianOf(error_cm));
    addRatio("gross_rate", sGross, sPositions, true);
    row.add("fit_pixel_noise_px", sigma_axis);
    row.add("fit_detection_miss_prob", 1.0 - detection - outlier);
    row.add("fit_detection_outlier_prob", outlier / (detection + outlier));
    return {row};
  }

 private:
  // Per-flight sums (clusters), in flight order, and the pooled inlier pixel offsets and
  // non-gross errors.
  enum Sum {
    sFrames, sCameraFrames, sInView, sHidden, sInlier, sOutlier, sPositions, sGross,
    sNonGross, sErrorSum, sRegionMiss, sPixels, sCount
  };
  struct Reacquisition {
    int events = 0;    // a camera's view of the ball came back
    int detected = 0;  // ... and the camera reported an inlier before the flight's end
    double frames_sum = 0.0;
  };

  // Per flight and camera, in frame order (see the top of this file).
  static Reacquisition reacquisition(const std::vector<TrialRecord>& trials) {
    std::vector<const TrialRecord*> order;
    for (const TrialRecord& t : trials) {
      if (t[kValid] == 1.0) order.push_back(&t);
    }
    std::sort(order.begin(), order.end(), [](const TrialRecord* a, const TrialRecord* b) {
      return std::make_pair((*a)[kFlight], (*a)[kFrame]) < std::make_pair((*b)[kFlight], (*b)[kFrame]);
    });
    Reacquisition out;
    for (int c = 0; c < kCameras; ++c) {
      double flight = kNaN, since_frame = kNaN;
      bool was_visible = true;  // the first frame of a flight starts no event
      for (const TrialRecord* t : order) {
        const TrialRecord& r = *t;
        if (r[kFlight] != flight) {
          flight = r[kFlight];
          since_frame = kNaN;
          was_visible = true;
        }
        const bool visible = r[cameraIndex(c, kInView)] == 1.0 && r[cameraIndex(c, kHidden)] != 1.0;
        if (visible && !was_visible && !std::isfinite(since_frame)) {
          ++out.events;
          since_frame = r[kFrame];
        }
        if (std::isfinite(since_frame) && r[cameraIndex(c, kInlier)] == 1.0) {
          ++out.detected;
          out.frames_sum += r[kFrame] - since_frame;
          since_frame = kNaN;
        }
        was_visible = visible;
      }
    }
    return out;
  }
  struct AgreementSums {
    std::map<int, std::vector<double>> per_flight;  // flight -> Sum-indexed sums
    std::vector<double> radial_px, du_px, dv_px, error_cm;
  };

  static AgreementSums sumPerFlight(const std::vector<TrialRecord>& trials) {
    AgreementSums out;
    for (const TrialRecord& t : trials) {
      if (t[kValid] != 1.0) continue;
      std::vector<double>& s = out.per_flight[static_cast<int>(t[kFlight])];
      s.resize(sCount, 0.0);
      s[sFrames] += 1;
      for (int c = 0; c < kCameras; ++c) {
        s[sCameraFrames] += 1;
        const bool in_view = t[cameraIndex(c, kInView)] == 1.0;
        s[sInView] += in_view;
        s[sHidden] += in_view && t[cameraIndex(c, kHidden)] == 1.0;
        s[sRegionMiss] += in_view && t[cameraIndex(c, kInRegion)] == 0.0;
        if (std::isfinite(t[cameraIndex(c, kPixels)])) s[sPixels] += t[cameraIndex(c, kPixels)];
        if (t[cameraIndex(c, kReported)] == 1.0) {
          s[sInlier] += t[cameraIndex(c, kInlier)];
          s[sOutlier] += t[cameraIndex(c, kOutlier)];
          if (t[cameraIndex(c, kInlier)] == 1.0) {
            const double du = t[cameraIndex(c, kDu)], dv = t[cameraIndex(c, kDv)];
            out.du_px.push_back(du);
            out.dv_px.push_back(dv);
            out.radial_px.push_back(std::hypot(du, dv));
          }
        }
      }
      if (t[kTailStart + kPosition] == 1.0) {
        s[sPositions] += 1;
        if (t[kTailStart + kGross] == 1.0) {
          s[sGross] += 1;
        } else {
          s[sNonGross] += 1;
          s[sErrorSum] += t[kTailStart + kError];
          out.error_cm.push_back(t[kTailStart + kError]);
        }
      }
    }
    return out;
  }

  // The tracked regions of frame `frame` (see the top of this file).
  void trackedRegions(const std::vector<Eigen::Vector3d>& path, std::int64_t flight,
                      std::int64_t frame, double ball_radius_m,
                      std::vector<sim::PixelRect>* regions) const {
    thread_local std::vector<BallObservation> history;
    history.clear();
    for (std::int64_t j = 0; j < frame; ++j) {
      BallObservation o;
      o.t_s = static_cast<double>(j) * kFrameDt_s;
      o.p_WBall_m = path[static_cast<std::size_t>(j)];
      if (history_noise_m_ > 0.0) {
        std::mt19937_64 g = makeRng(history_seed_, {static_cast<std::uint64_t>(flight),
                                                    static_cast<std::uint64_t>(j)});
        std::normal_distribution<double> n(0.0, history_noise_m_);
        for (int k = 0; k < 3; ++k) o.p_WBall_m[k] += n(g);
      }
      history.push_back(o);
    }
    std::mt19937_64 unused(0);  // the physics forecast draws nothing without samples
    const BallForecast f = forecaster_.forecast(
        history, ForecastGrid{static_cast<double>(frame) * kFrameDt_s, 1.0, 1}, 0, unused);
    const Eigen::Matrix3d S = f.cov_WBall_m2[0] + tracker_.noise_std_m * tracker_.noise_std_m *
                                                      Eigen::Matrix3d::Identity();
    regions->resize(kCameras);
    for (int c = 0; c < kCameras; ++c) {
      (*regions)[c] = gateRegion(rig_.cameras[c], f.mean_WBall_m[0], S, tracker_.gate_chi2,
                                 ball_radius_m, region_margin_px_, region_min_px_);
    }
  }

  // The scene as recorded, rendered (whole or tracked regions), and the detector's report per
  // camera; marks hidden views and whether the ball lies in the camera's region.
  void renderAndDetect(const std::vector<Eigen::Vector3d>& path, std::int64_t flight,
                       std::int64_t frame, const Eigen::Vector3d& p_W, TrialRecord* r,
                       std::vector<vision::Observation>* obs) const {
    thread_local std::unique_ptr<RenderedLab> lab;
    thread_local std::vector<sim::CameraImage> frames;
    thread_local std::vector<sim::PixelRect> regions;
    if (!lab) lab = std::make_unique<RenderedLab>();
    sim::World& world = lab->world();
    world.resetHome();
    for (int arm = 0; arm < 2; ++arm) world.setArmState(arm, sim::ArmVector::Zero(), sim::ArmVector::Zero());
    // The launch direction: first displacement plus the drop gravity caused in one frame.
    Eigen::Vector3d aim = path.size() >= 2 ? Eigen::Vector3d(path[1] - path[0])
                                           : Eigen::Vector3d::UnitY();
    aim.z() += 0.5 * 9.81 * kFrameDt_s * kFrameDt_s;
    world.setGunPose(path[0], Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), aim));
    BallState ball;
    ball.p_W = p_W;
    world.setBall(ball);
    world.forward();
    const bool use_regions = regions_ && frame >= tracker_.bootstrap_frames;
    if (use_regions) {
      trackedRegions(path, flight, frame, world.ballParams().radius_m, &regions);
      lab->renderer().renderRegions(world.data(), regions, frames);
    } else {
      lab->renderer().render(world.data(), frames);
    }

    const mjModel* m = world.model();
    const mjtByte drawn_groups[mjNGROUP] = {1, 1, 1, 0, 0, 0};  // what the renderer shows
    const int ball_body = m->geom_bodyid[world.ballGeom()];
    vision::BallDetector detector(classifier_, detector_options_);
    for (int c = 0; c < kCameras; ++c) {
      const sim::PixelRect& at = frames[c].region;
      const auto uv = rig_.cameras[c].project(p_W);
      if (uv && rig_.cameras[c].isInImage(*uv)) {
        const Eigen::Vector3d c_W = rig_.cameras[c].centre_W();
        const Eigen::Vector3d ray_W = p_W - c_W;
        int geom = -1;
        mj_ray(m, world.data(), c_W.data(), ray_W.data(), drawn_groups, 1, -1, &geom);
        (*r)[cameraIndex(c, kHidden)] = geom >= 0 && m->geom_bodyid[geom] != ball_body;
        if (regions_) {
          // Pixel centres are at integer coordinates (vision/camera.h).
          (*r)[cameraIndex(c, kInRegion)] =
              uv->x() >= at.left_px - 0.5 && uv->x() < at.left_px + at.width_px - 0.5 &&
              uv->y() >= at.top_px - 0.5 && uv->y() < at.top_px + at.height_px - 0.5;
        }
      }
      const sim::RgbImage& im = frames[c].image;
      (*r)[cameraIndex(c, kPixels)] = static_cast<double>(im.width_px) * im.height_px;
      if (im.rgb.empty()) continue;
      const cv::Mat view(im.height_px, im.width_px, CV_8UC3, const_cast<std::uint8_t*>(im.rgb.data()));
      if (const auto found = detector.detect(view)) {
        obs->push_back({c, found->u_px + at.left_px, found->v_px + at.top_px});
      }
    }
  }

  // GeometricVision::observe's steps up to consensus, keeping the reports.
  void simulate(const Eigen::Vector3d& p_W, std::mt19937_64& rng,
                std::vector<vision::Observation>* obs) const {
    thread_local vision::SimulatedDetections detections;
    vision::simulateDetections(rig_, p_W, {vision_.pixel_noise_px, vision_.detection_outlier_prob}, rng,
                               &detections);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (const vision::Observation& o : detections.observations) {
      if (unit(rng) >= vision_.detection_miss_prob) obs->push_back(o);
    }
  }

  bool rendered_ = true;
  bool regions_ = false;
  double region_margin_px_ = 6.0;
  int region_min_px_ = 24;
  double history_noise_m_ = 0.005;
  std::uint64_t history_seed_ = 1;
  BallTrackerConfig tracker_;  // the tracker's defaults: its gate sizes the regions
  PhysicsForecaster forecaster_;
  std::string recorded_path_;
  double floor_z_m_ = 0.1;
  int first_flight_ = 0;
  int max_frames_ = 270;
  int frame_stride_ = 1;
  double outlier_px_ = 10.0;
  double gross_m_ = 0.1;
  GeometricVisionConfig vision_;
  vision::ConsensusOptions options_;
  std::string classifier_path_;
  int train_frames_ = 40;
  std::uint64_t train_seed_ = 1;
  vision::DetectorOptions detector_options_;

  std::vector<std::vector<Eigen::Vector3d>> flights_;
  std::unique_ptr<GeometricVision> geometric_;
  vision::BallClassifier classifier_;
  vision::CameraRig rig_;
  std::unique_ptr<vision::ConsensusModel> model_;
};

std::unique_ptr<Experiment> makeVisionAgreement(const Params& p) {
  return std::make_unique<VisionAgreement>(p);
}

TTLAB_REGISTER_EXPERIMENT("vision_agreement",
                          "Rendered vs geometric vision on recorded spin flights: per-camera "
                          "detection, pixel noise, outliers, 3D positions",
                          makeVisionAgreement);

}  // namespace
}  // namespace ttlab::experiments
