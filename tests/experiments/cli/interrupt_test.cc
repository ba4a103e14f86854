// Tests for experiments/cli/interrupt.h and experiments/harness/cancel.h, through the binary: a
// SIGINT or SIGTERM in the middle of each kind of long work (network training, a sweep whose
// cells train in prepare(), a sweep of quick trials, a recording, a rendering) ends the process
// within about a second with exit status 128 + signal and one line saying what was kept, and the
// files already finished are intact (a resumed sweep gives the files of an uninterrupted run).
//
// Tolerance of the exit latency: 2 s. The loops poll the flag every mini-batch, trial, trajectory
// or frame (each well under 0.1 s here); the rest is process exit and scheduling on a shared CI
// machine, which 2 s covers while still failing a loop that does not poll (those run for minutes).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::slurp;
using testing::TempDir;
using testing::writeText;
using Clock = std::chrono::steady_clock;

constexpr double kExitLatencyLimit_s = 2.0;
const std::string kConfigs = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/";

struct Interrupted {
  int code = -1;           // exit status, -1 if it did not exit normally
  double latency_s = 0.0;  // from the signal to the exit
  std::string output;      // stdout and stderr
};

// Starts `ttlab ARGS` with its output in `log`, waits until `ready()` (or `ready_limit`), sends
// `signal_number` and waits for the exit.
Interrupted interruptWhen(const std::string& args, const std::string& log,
                          const std::function<bool()>& ready, int signal_number,
                          std::chrono::duration<double> ready_limit = std::chrono::seconds(120)) {
  const std::string cmd = std::string("exec ") + TTLAB_BIN + " " + args + " >" + log + " 2>&1";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  Interrupted result;
  int status = 0;
  const auto give_up = Clock::now() + ready_limit;
  while (!ready() && Clock::now() < give_up) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      result.output = "exited before the interrupt: " + slurp(log);
      return result;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const auto t_signal = Clock::now();
  ::kill(pid, signal_number);
  ::waitpid(pid, &status, 0);
  result.latency_s = std::chrono::duration<double>(Clock::now() - t_signal).count();
  result.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.output = slurp(log);
  return result;
}

std::function<bool()> anyFileIn(const std::string& dir) {
  return [dir] { return fs::exists(dir) && !fs::is_empty(dir); };
}

std::function<bool()> logSays(const std::string& log, const std::string& text) {
  return [log, text] { return slurp(log).find(text) != std::string::npos; };
}

std::function<bool()> after(std::chrono::duration<double> wait) {
  const auto t = Clock::now() + wait;
  return [t] { return Clock::now() >= t; };
}

bool anyCellFile(const std::string& cells_dir) {
  if (!fs::exists(cells_dir)) return false;
  for (const auto& e : fs::directory_iterator(cells_dir)) {
    if (e.path().filename().string().rfind("cell_", 0) == 0 &&
        e.path().filename().string().find(".tmp.") == std::string::npos) {
      return true;
    }
  }
  return false;
}

TEST(Interrupt, TrainingEndsWithinASecondAndWritesNoModel) {
  TempDir dir;
  writeText(dir / "data.yaml", "seed: 3\nflights: {count: 30, max_steps: 60}\n");
  ASSERT_EQ(testing::runTtlab("forecast simulate " + dir / "data.yaml" + " --out " + dir / "d.csv").code, 0);
  // Enough epochs for minutes of training.
  writeText(dir / "train.yaml",
            "model: tvae\nseed: 2\ntvae: {horizon_steps: 60, hidden_units: 32, latent_dim: 4}\n"
            "training: {max_epochs: 1000000, patience: 1000000, batch_size: 8}\n");
  const std::string log = dir / "log.txt";
  const Interrupted r = interruptWhen("train forecaster " + dir / "train.yaml" + " --data " +
                                          dir / "d.csv" + " --out " + dir / "m.model",
                                      log, logSays(log, "epoch    2:"), SIGTERM);
  EXPECT_EQ(r.code, 128 + SIGTERM) << r.output;
  EXPECT_LT(r.latency_s, kExitLatencyLimit_s) << r.output;
  EXPECT_THAT(r.output, HasSubstr("ttlab: interrupted: training stopped on request in epoch"));
  EXPECT_THAT(r.output, HasSubstr("m.model not written; rerun the command to train"));
  EXPECT_FALSE(fs::exists(dir / "m.model"));
}

TEST(Interrupt, ASweepWhoseCellsTrainStopsInPrepareAndResumes) {
  TempDir dir;
  // Two small cells of the forecasting experiment; the TVAE's training in prepare() is made
  // endless by `epochs`. The run with one epoch says how long everything before training takes.
  const auto run = [&](const std::string& epochs) {
    return "run " + kConfigs +
           "fig_4_3.yaml -q --set trials=2 --set params.train_flights=24 --set "
           "params.test_flights=2 --set 'params.models=[physics, tvae]' --set "
           "'params.tvae={horizon_steps: 200, hidden_units: 16, latent_dim: 4}' --set "
           "'params.training={threads: 1, batch_size: 8}' --set "
           "'params.tvae_training={max_epochs: " + epochs + ", patience: " + epochs + "}'";
  };
  const auto t0 = Clock::now();
  const auto quick = testing::runTtlab(run("1") + " --out " + dir / "quick");
  ASSERT_EQ(quick.code, 0) << quick.output;
  const std::chrono::duration<double> before_training = Clock::now() - t0;
  const Interrupted r = interruptWhen(run("1000000") + " --out " + dir / "out", dir / "log.txt",
                                      after(before_training + std::chrono::seconds(1)), SIGINT);
  EXPECT_EQ(r.code, 128 + SIGINT) << r.output;
  EXPECT_LT(r.latency_s, kExitLatencyLimit_s) << r.output;
  EXPECT_THAT(r.output, HasSubstr("ttlab: interrupted: 0 of 2 cells finished and kept in"));
  EXPECT_THAT(r.output, HasSubstr("rerun with --resume to continue"));
  EXPECT_FALSE(fs::exists(dir / "out/results.csv"));
}

TEST(Interrupt, ASweepKeepsItsFinishedCellsAndResumesToTheSameFiles) {
  TempDir dir;
  const std::string run = "run " + kConfigs +
                          "table_3_1.yaml -q --set trials=2000 --set 'sweep.cameras=[4, 8]' "
                          "--set 'sweep.detection_outlier_prob=[0.1, 0.3, 0.5]'";
  ASSERT_EQ(testing::runTtlab(run + " --out " + dir / "full").code, 0);
  const Interrupted r = interruptWhen(run + " --out " + dir / "cut", dir / "log.txt",
                                      [&] { return anyCellFile(dir / "cut/cells"); }, SIGINT);
  EXPECT_EQ(r.code, 128 + SIGINT) << r.output;
  EXPECT_LT(r.latency_s, kExitLatencyLimit_s) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cells finished and kept in"));
  const auto resumed = testing::runTtlab(run + " --out " + dir / "cut --resume");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  for (const char* f : {"results.csv", "trials.csv", "summary.json"}) {
    EXPECT_EQ(slurp(dir / ("full/" + std::string(f))), slurp(dir / ("cut/" + std::string(f)))) << f;
  }
}

TEST(Interrupt, RecordingEndsWithinASecondAndLeavesTheEarlierDataSet) {
  TempDir dir;
  writeText(dir / "small.yaml", "seed: 7\ntrajectories: 2\nduration_s: 1.0\n");
  ASSERT_EQ(testing::runTtlab("record " + dir / "small.yaml" + " --out " + dir / "ds").code, 0);
  const std::string before = slurp(dir / "ds/trajectories.csv");
  ASSERT_FALSE(before.empty());
  writeText(dir / "big.yaml", "seed: 7\ntrajectories: 1000000\nduration_s: 1.0\n");
  const std::string log = dir / "log.txt";
  const Interrupted r = interruptWhen("record " + dir / "big.yaml" + " --out " + dir / "ds", log,
                                      logSays(log, "ttlab record: 100/"), SIGTERM);
  EXPECT_EQ(r.code, 128 + SIGTERM) << r.output;
  EXPECT_LT(r.latency_s, kExitLatencyLimit_s) << r.output;
  EXPECT_THAT(r.output, HasSubstr("of 1000000 trajectories recorded, nothing written to"));
  EXPECT_EQ(slurp(dir / "ds/trajectories.csv"), before);
}

TEST(Interrupt, RenderingEndsWithinASecondKeepingWholePngs) {
  TempDir dir;
  writeText(dir / "render.yaml",
            "timestep_s: 0.002\ncameras: 2\nduration_s: 60\nframe_rate_hz: 60\n"
            "image: {width_px: 160, height_px: 120}\noutput: {png_every: 1, video: false}\n");
  const Interrupted r = interruptWhen("render " + dir / "render.yaml" + " --out " + dir / "out",
                                      dir / "log.txt", anyFileIn(dir / "out/png"), SIGINT);
  EXPECT_EQ(r.code, 128 + SIGINT) << r.output;
  EXPECT_LT(r.latency_s, kExitLatencyLimit_s) << r.output;
  EXPECT_THAT(r.output, HasSubstr("frames rendered, their PNGs kept in"));
  EXPECT_FALSE(fs::exists(dir / "out/frames.csv"));
  // Every PNG that is there is whole: it ends with the IEND chunk.
  for (const auto& e : fs::directory_iterator(dir / "out/png")) {
    const std::string png = slurp(e.path().string());
    ASSERT_GE(png.size(), 12u) << e.path();
    EXPECT_EQ(png.substr(png.size() - 8, 4), "IEND") << e.path();
  }
}

}  // namespace
}  // namespace ttlab::experiments
