// Tests for `ttlab slurm` (experiments/cli/slurm_cli.cc) on a real one-node Slurm cluster started
// by tests/experiments/slurm/cluster.sh (needs root, slurm-wlm and munge; skipped otherwise): a
// 4-shard run through sbatch merges to the files of a local run, and a shard cancelled mid-run with
// scancel is re-queued by --resubmit-failed and completes to the same files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

namespace fs = std::filesystem;
using testing::runTtlab;
using testing::slurp;
using testing::TempDir;

const std::string kScript =
    std::string(TTLAB_TEST_SOURCE_DIR) + "/tests/experiments/slurm/cluster.sh";
const std::string kConfig = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_3_1.yaml";
const std::vector<std::string> kCompared = {"results.csv", "trials.csv", "summary.json",
                                            "config.yaml", "REPORT.md"};

// `command`'s output (stdout and stderr) and exit code.
testing::CommandResult shell(const std::string& command) {
  std::string output;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  char buffer[4096];
  while (pipe != nullptr && std::fgets(buffer, sizeof(buffer), pipe) != nullptr) output += buffer;
  const int status = pipe != nullptr ? ::pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

class SlurmTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (::geteuid() != 0 || shell("command -v slurmctld slurmd munged sbatch").code != 0) return;
    state_ =
        new std::string(fs::temp_directory_path() / ("ttlab_slurm_" + std::to_string(::getpid())));
    const auto r = shell(kScript + " start " + *state_ + " " + std::to_string(::getpid()));
    if (r.code != 0) {
      ADD_FAILURE() << "cluster.sh start failed:\n" << r.output;
      return;
    }
    ::setenv("SLURM_CONF", (*state_ + "/slurm.conf").c_str(), 1);
    up_ = true;
  }
  static void TearDownTestSuite() {
    if (state_ != nullptr) shell(kScript + " stop " + *state_);
    delete state_;
    state_ = nullptr;
  }
  void SetUp() override {
    if (!up_) GTEST_SKIP() << "needs root, slurm-wlm and munge";
  }

  // JobState of `job` from scontrol ("" once unknown).
  static std::string jobState(const std::string& job) {
    const auto r = shell("scontrol show job -o " + job);
    const std::size_t at = r.output.find("JobState=");
    if (at == std::string::npos) return "";
    return r.output.substr(at + 9, r.output.find(' ', at) - at - 9);
  }

  // Waits until `job` leaves the queue; returns its final state.
  static std::string waitFor(const std::string& job, double seconds) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    std::string state;
    while (std::chrono::steady_clock::now() < deadline) {
      state = jobState(job);
      if (state != "PENDING" && state != "RUNNING" && state != "CONFIGURING" &&
          state != "COMPLETING") {
        return state;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
    return "TIMEOUT(" + state + ")";
  }

  static nlohmann::json jobs(const std::string& out) {
    return nlohmann::json::parse(slurp(out + "/slurm/jobs.json"));
  }

  static inline std::string* state_ = nullptr;
  static inline bool up_ = false;
};

TEST_F(SlurmTest, FourShardsThroughSbatchMergeToTheFilesOfALocalRun) {
  TempDir dir;
  const std::string small = " --set trials=300 --set 'sweep.cameras=[4, 8]' ";
  ASSERT_EQ(runTtlab("run " + kConfig + small + "--out " + (dir / "local") + " -q").code, 0);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r =
      runTtlab("slurm " + kConfig + small + "--out " + (dir / "cluster") + " --shards 4");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("squeue -j "), std::string::npos) << r.output;
  const std::string merge = jobs(dir / "cluster")["merge_job"];
  EXPECT_EQ(waitFor(merge, 600), "COMPLETED") << slurp(dir / "cluster/slurm/logs/merge.out");
  std::printf("slurm: 4 shards and the merge in %.1f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  for (const std::string& f : kCompared) {
    EXPECT_EQ(slurp(dir / ("local/" + f)), slurp(dir / ("cluster/" + f))) << f;
  }
  EXPECT_GT(slurp(dir / "cluster/results.csv").size(), 100u);
}

TEST_F(SlurmTest, AShardCancelledMidRunIsResubmittedAndCompletesTheSameFiles) {
  TempDir dir;
  // Every shard runs for about 5 s (30,000 trials of 0.17 ms each on one core), so the cancel,
  // 0.5 s after the task starts, lands mid-run.
  const std::string slow = " --set trials=60000 --set 'sweep.cameras=[8, 15]' ";
  ASSERT_EQ(runTtlab("run " + kConfig + slow + "--out " + (dir / "local") + " -q --jobs 2").code,
            0);
  const std::string out = dir / "cluster";
  ASSERT_EQ(runTtlab("slurm " + kConfig + slow + "--out " + out + " --shards 4").code, 0);
  const std::string array = jobs(out)["array_job"];
  const std::string first_merge = jobs(out)["merge_job"];
  // Cancel task 1 once it runs.
  std::string state;
  for (int i = 0; i < 600 && state != "RUNNING"; ++i) {
    state = jobState(array + "_1");
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(state, "RUNNING");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(shell("scancel " + array + "_1").code, 0);
  for (int task : {0, 1, 2, 3}) waitFor(array + "_" + std::to_string(task), 600);
  EXPECT_NE(waitFor(first_merge, 60), "COMPLETED") << "the merge ran without shard 1";
  EXPECT_FALSE(fs::exists(out + "/shards/1-of-4/provenance.json"));
  EXPECT_FALSE(fs::exists(out + "/results.csv"));

  const auto again =
      runTtlab("slurm " + kConfig + slow + "--out " + out + " --shards 4 --resubmit-failed");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(jobs(out)["shards"], nlohmann::json::array({1})) << again.output;
  EXPECT_EQ(waitFor(jobs(out)["merge_job"], 600), "COMPLETED")
      << slurp(out + "/slurm/logs/merge.out");
  for (const std::string& f : kCompared) {
    EXPECT_EQ(slurp(dir / ("local/" + f)), slurp(out + "/" + f)) << f;
  }
}

}  // namespace
}  // namespace ttlab::experiments
