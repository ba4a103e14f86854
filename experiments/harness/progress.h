// Progress of a run on stderr: a redrawn bar (cells, trials done, rate, ETA) when stderr is a
// terminal, one line per finished cell otherwise. Thread-safe.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace ttlab::experiments {

class Progress {
 public:
  Progress(int cells_total, int cells_already_done, std::int64_t trials_total, bool enabled);
  void trialDone();
  void cellDone(int cell_index, const std::string& label);
  void finish();

 private:
  void draw();

  std::mutex mutex_;
  int cells_total_;
  int cells_done_;
  std::int64_t trials_total_;
  std::int64_t trials_done_ = 0;
  bool enabled_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace ttlab::experiments
