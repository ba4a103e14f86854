// Config keys that were renamed: a config that still uses an old key is refused with an error at
// that key naming the new one, so old configs fail loudly instead of being read with a default.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "experiments/harness/params.h"

namespace ttlab::experiments {

struct RenamedKey {
  std::string_view old_key;
  std::string_view new_key;
};

// Throws ConfigError "<old> was renamed: use <new>" at the first old key present in `p`.
inline void refuseRenamedKeys(const Params& p, std::span<const RenamedKey> renamed) {
  for (const RenamedKey& r : renamed) {
    if (p.has(r.old_key)) {
      p.fail(r.old_key, std::string(r.old_key) + " was renamed: use " + std::string(r.new_key));
    }
  }
}

// The vision keys shared by every config section that simulates detections and runs consensus.
inline constexpr RenamedKey kRenamedVisionKeys[] = {
    {"noise_px", "pixel_noise_px"},
    {"outlier_prob", "detection_outlier_prob"},
    {"miss_prob", "detection_miss_prob"},
    {"method", "consensus"},
};

}  // namespace ttlab::experiments
