// Tests for `ttlab run --shard`, `ttlab record --shard`, `ttlab merge` (experiments/cli/
// run_command.cc, world_cli.cc) and `ttlab slurm --dry-run` (slurm_cli.cc), through the binary:
// merged shards are byte-identical to one run, and the shard option is checked.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

namespace fs = std::filesystem;
using testing::runTtlab;
using testing::slurp;
using testing::TempDir;

const std::string kTable31 = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/table_3_1.yaml";
// Table 3.1 cut to 4 cells of 150 trials (a second or so).
const std::string kSmall =
    " --set trials=150 --set 'sweep.cameras=[4, 8]' --set 'sweep.detection_outlier_prob=[0.1]' ";

TEST(ShardCli, ShardsWriteOnlyTheirFolderAndMergeToTheSingleRunFiles) {
  TempDir dir;
  ASSERT_EQ(runTtlab("run " + kTable31 + kSmall + "--out " + (dir / "one") + " -q").code, 0);
  for (int i : {2, 0, 1}) {
    const auto r = runTtlab("run " + kTable31 + kSmall + "--out " + (dir / "three") + " --shard " +
                            std::to_string(i) + "/3 -q");
    ASSERT_EQ(r.code, 0) << r.output;
  }
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir / "three")) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "shards");
  }
  EXPECT_EQ(entries, 1);
  const auto merged = runTtlab("merge " + (dir / "three") + " -q");
  ASSERT_EQ(merged.code, 0) << merged.output;
  EXPECT_NE(merged.output.find("Merged 3 shards"), std::string::npos) << merged.output;
  for (const char* f : {"results.csv", "trials.csv", "summary.json", "config.yaml", "REPORT.md",
                        "error.png", "failure.png", "gross.png"}) {
    ASSERT_TRUE(fs::exists(dir / ("one/" + std::string(f)))) << f;
    EXPECT_EQ(slurp(dir / ("one/" + std::string(f))), slurp(dir / ("three/" + std::string(f))))
        << f;
  }
}

TEST(ShardCli, BadShardArgumentsAndAnIncompleteMergeAreNamed) {
  TempDir dir;
  auto r = runTtlab("run " + kTable31 + kSmall + "--out " + (dir / "x") + " --shard 3/3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("expected I/N with 0 <= I < N"), std::string::npos) << r.output;
  ASSERT_EQ(runTtlab("run " + kTable31 + kSmall + "--out " + (dir / "x") + " --shard 1/2 -q").code,
            0);
  r = runTtlab("merge " + (dir / "x"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("shard 0/2: missing (no " + (dir / "x") + "/shards/0-of-2/plan.json)"),
            std::string::npos)
      << r.output;
}

TEST(ShardCli, ARecordingInShardsMergesToTheRowsOfOneRecording) {
  TempDir dir;
  testing::writeText(dir / "record.yaml",
                     "seed: 3\ntrajectories: 7\nduration_s: 1.0\n"
                     "gun: {speed_mps: {mean: 6.0, uniform: 0.3}}\n"
                     "vision: {enabled: true, detection_outlier_prob: 0.05}\n");
  ASSERT_EQ(runTtlab("record " + (dir / "record.yaml") + " --out " + (dir / "one")).code, 0);
  for (int i : {3, 1, 0, 2}) {
    const auto r = runTtlab("record " + (dir / "record.yaml") + " --out " + (dir / "four") +
                            " --shard " + std::to_string(i) + "/4");
    ASSERT_EQ(r.code, 0) << r.output;
  }
  const auto merged = runTtlab("merge " + (dir / "four"));
  ASSERT_EQ(merged.code, 0) << merged.output;
  for (const char* f : {"trajectories.csv", "launches.csv", "metadata.json"}) {
    EXPECT_EQ(slurp(dir / ("one/" + std::string(f))), slurp(dir / ("four/" + std::string(f)))) << f;
  }
  EXPECT_GT(slurp(dir / "one/trajectories.csv").size(), 1000u);
}

TEST(SlurmCli, DryRunPrintsTheArrayAndMergeScripts) {
  TempDir dir;
  const auto r =
      runTtlab("slurm " + kTable31 + kSmall + "--out " + (dir / "run") +
               " --shards 4 --partition short --time 00:20:00 --cpus-per-task 2"
               " --mem 2G --sbatch-arg=--qos=low --ttlab /opt/ttlab/bin/ttlab --dry-run");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const std::string& line :
       {std::string("#SBATCH --array=0-3\nset -euo pipefail"),
        std::string("#SBATCH --partition=short"), std::string("#SBATCH --time=00:20:00"),
        std::string("#SBATCH --cpus-per-task=2"), std::string("#SBATCH --mem=2G"),
        std::string("#SBATCH --qos=low"),
        "exec '/opt/ttlab/bin/ttlab' run '" + kTable31 + "' --out '" + (dir / "run") +
            "' --shard \"$shard\" --jobs \"${SLURM_CPUS_PER_TASK:-1}\" --resume --quiet",
        "exec '/opt/ttlab/bin/ttlab' merge '" + (dir / "run") + "' --quiet"}) {
    EXPECT_NE(r.output.find(line), std::string::npos) << line << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "run")) << "a dry run writes nothing";
  // A config mistake is found before anything is submitted.
  const auto bad = runTtlab("slurm " + kTable31 + " --set params.pixel_noise_px=-1 --out " +
                            (dir / "run") + " --shards 4 --dry-run");
  EXPECT_EQ(bad.code, 2) << bad.output;
  // So is a folder holding shards of another split, which the merge job would refuse.
  fs::create_directories(dir / "old/shards/0-of-3");
  const auto other =
      runTtlab("slurm " + kTable31 + " --out " + (dir / "old") + " --shards 4 --dry-run");
  EXPECT_EQ(other.code, 2) << other.output;
  EXPECT_NE(other.output.find(dir / "old/shards/0-of-3 is of another split than --shards 4"),
            std::string::npos)
      << other.output;
}

}  // namespace
}  // namespace ttlab::experiments
