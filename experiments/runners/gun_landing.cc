// `experiment: gun_landing`: where the ball gun's balls go in the MuJoCo world. Each trial is one
// geometry-only episode (sim/episode.h): a launch drawn from the gun's distributions towards robot
// a, which holds its home posture (or is parked), judged to the end. Metrics: the balls' first
// table contact on the served half (the gun's purpose), net contacts, racket contacts of the
// static home racket, and the first bounce's distance from the net. The trial's rng draws the
// launch, so results are identical for any --jobs.
// Params: timestep_s, posture (home | park), speed_mps, topspin_radps, sidespin_radps (uniform
// half widths of the spins), max_duration_s.
#include <cmath>
#include <limits>
#include <memory>

#include "experiments/harness/experiment.h"
#include "sim/episode.h"

namespace ttlab::experiments {
namespace {

class GunLanding final : public Experiment {
 public:
  explicit GunLanding(const Params& p) {
    config_.world.timestep_s = p.number("timestep_s", 0.002, 1e-4, 0.005);
    config_.park_robot = p.choice("posture", {"home", "park"}, std::string("home")) == "park";
    // The gun's ranges are sim/ball_gun.h's defaults; only these three are varied here.
    const sim::BallGunConfig gun;
    config_.gun.speed_mps = sim::Distribution::uniform(
        p.number("speed_mps", gun.speed_mps.mean, 0.5, 30.0), gun.speed_mps.spread);
    config_.gun.topspin_radps = sim::Distribution::uniform(
        0.0, p.number("topspin_radps", gun.topspin_radps.spread, 0.0, 1000.0));
    config_.gun.sidespin_radps = sim::Distribution::uniform(
        0.0, p.number("sidespin_radps", gun.sidespin_radps.spread, 0.0, 1000.0));
    config_.max_duration_s = p.number("max_duration_s", 2.0, 0.1, 10.0);
  }

  std::vector<MetricSpec> metrics() const override {
    return {{"landed_rate", MetricSpec::Kind::kRate},
            {"net_rate", MetricSpec::Kind::kRate},
            {"racket_rate", MetricSpec::Kind::kRate},
            {"dangerous_rate", MetricSpec::Kind::kRate},
            {"first_bounce_y_m", MetricSpec::Kind::kMean}};
  }

  TrialRecord runTrial(std::int64_t, std::mt19937_64& rng) const override {
    // A World per trial keeps trials independent and thread-safe (loading costs ~ one episode).
    sim::Episode episode(config_);
    episode.reset(rng);
    bool first = true, landed = false, net = false;
    double first_y = std::numeric_limits<double>::quiet_NaN();
    while (episode.step()) {
      for (const sim::ContactEvent& e : episode.world().stepEvents()) {
        net = net || e.surface == sim::Surface::kNet;
        if (e.surface == sim::Surface::kTable && first) {
          first = false;
          first_y = e.p_WBall.y();
          landed = e.p_WBall.y() < 0.0;
        }
      }
    }
    const sim::EpisodeOutcome& o = episode.judge().outcome();
    return {landed ? 1.0 : 0.0, net ? 1.0 : 0.0, o.hit ? 1.0 : 0.0, o.dangerous() ? 1.0 : 0.0, first_y};
  }

 private:
  sim::EpisodeConfig config_;
};

TTLAB_REGISTER_EXPERIMENT("gun_landing",
                          "Ball gun launches in the MuJoCo world: landing on the served half, net and racket contacts",
                          [](const Params& p) { return std::make_unique<GunLanding>(p); });

}  // namespace
}  // namespace ttlab::experiments
