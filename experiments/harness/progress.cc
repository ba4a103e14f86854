#include "experiments/harness/progress.h"

#include <unistd.h>

#include <cstdio>

namespace ttlab::experiments {

namespace {
std::string formatDuration(double seconds) {
  char buffer[32];
  if (seconds < 60) {
    std::snprintf(buffer, sizeof(buffer), "%.0fs", seconds);
  } else if (seconds < 3600) {
    std::snprintf(buffer, sizeof(buffer), "%dm%02ds", static_cast<int>(seconds) / 60,
                  static_cast<int>(seconds) % 60);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%dh%02dm", static_cast<int>(seconds) / 3600,
                  (static_cast<int>(seconds) / 60) % 60);
  }
  return buffer;
}
}  // namespace

Progress::Progress(int cells_total, int cells_already_done, std::int64_t trials_total,
                   bool enabled)
    : cells_total_(cells_total),
      cells_done_(cells_already_done),
      trials_total_(trials_total),
      enabled_(enabled),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {
  if (enabled_ && cells_already_done > 0) {
    std::fprintf(stderr, "resuming: %d of %d cells already finished\n", cells_already_done,
                 cells_total);
  }
}

void Progress::trialDone() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++trials_done_;
  const auto now = std::chrono::steady_clock::now();
  if (enabled_ && terminal_ && now - last_draw_ > std::chrono::milliseconds(100)) {
    last_draw_ = now;
    draw();
  }
}

void Progress::draw() {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(trials_done_) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(trials_total_ - trials_done_) / rate : 0.0;
  constexpr int kWidth = 30;
  const int filled = trials_total_ > 0 ? static_cast<int>(kWidth * trials_done_ / trials_total_) : kWidth;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "\r[%s] cell %d/%d  trials %lld/%lld  %.1f/s  ETA %s   ", bar.c_str(),
               cells_done_, cells_total_, static_cast<long long>(trials_done_),
               static_cast<long long>(trials_total_), rate, formatDuration(eta).c_str());
  std::fflush(stderr);
}

void Progress::cellDone(int cell_index, const std::string& label) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++cells_done_;
  if (!enabled_) return;
  if (terminal_) {
    draw();
    return;
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "cell %d/%d done (#%d%s%s), %lld/%lld trials, %s elapsed\n", cells_done_,
               cells_total_, cell_index, label.empty() ? "" : ": ", label.c_str(),
               static_cast<long long>(trials_done_), static_cast<long long>(trials_total_),
               formatDuration(elapsed).c_str());
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (enabled_ && terminal_) std::fprintf(stderr, "\n");
}

}  // namespace ttlab::experiments
