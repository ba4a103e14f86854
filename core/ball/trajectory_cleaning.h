// Gross-outlier removal for recorded ball flights before a model learns from them.
//
// Vision reports gross outliers as ordinary positions (core/forecast/ball_forecaster.h), and where the
// ball is out of the play volume it reports nothing but those outliers. A learner that takes
// every report as a target learns the outliers' mean there (README "Ball forecasting": the TVAE
// trained on recorded MuJoCo flights was 90 cm off 150 frames ahead, where the ball had fallen
// below the vision's gate). withoutOutliers marks such reports missing: an observation stays only
// if at least `min_neighbours` valid observations lie within `half_window_steps` frames of it and
// it is within max_residual_m * sqrt(1 + h) of the least-squares parabola through them (h the
// fit's leverage at the frame: the allowance grows where the parabola extrapolates, at a flight's
// ends). Neighbours further than `max_residual_m` from the fit of the others (deleted residual)
// leave the fit one at a time, worst first, so one outlier does not hide its neighbour. A
// parabola through +-8 frames misses a bounce's kink by ~1 cm, far below the default 10 cm.
// Units: metres, frames of the trajectory's dt.
#pragma once

#include "core/forecast/ball_forecaster.h"

namespace ttlab {

struct TrajectoryCleaningOptions {
  int half_window_steps = 8;
  int min_neighbours = 6;  // >= 3 (a parabola)
  double max_residual_m = 0.10;
};

// `trajectory` with its unconfirmed observations set to NaN; `dropped` (may be null) receives
// how many were. std::invalid_argument for options outside their ranges.
SampledTrajectory withoutOutliers(const SampledTrajectory& trajectory,
                                  const TrajectoryCleaningOptions& options = {},
                                  int* dropped = nullptr);

}  // namespace ttlab
