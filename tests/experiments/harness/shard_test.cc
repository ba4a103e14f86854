// Tests for experiments/harness/shard.h and the sharded runs of harness.h: the split covers every
// trial once and balances, merged shards are byte-identical to a single run for any shard count and
// arrival order, missing and damaged shards are named, merging twice is harmless, a shard rerun
// reuses its finished pieces, and prepare()'s values survive --resume and merges.
#include "experiments/harness/shard.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <random>

#include "experiments/harness/atomic_file.h"
#include "experiments/harness/experiment.h"
#include "experiments/harness/harness.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

namespace fs = std::filesystem;
using testing::slurp;
using testing::TempDir;

std::atomic<int> g_trials{0};
std::atomic<int> g_prepares{0};
std::atomic<bool> g_cancel{false};
std::atomic<int> g_cancel_after{-1};

// prepare() draws an offset from its stream; trials add it to a uniform draw, and aggregate()
// reports the offset as a column of its own: a cell aggregated without its prepared values (or
// with another shard's) shows it.
class PreparedOffset final : public Experiment {
 public:
  explicit PreparedOffset(const Params& p) : scale_(p.number("scale", 1.0)) {}
  std::vector<MetricSpec> metrics() const override {
    return {{"value", MetricSpec::Kind::kMean}, {"positive", MetricSpec::Kind::kRate}};
  }
  void prepare(std::mt19937_64& rng) override {
    ++g_prepares;
    offset_ = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
  }
  PreparedValues preparedValues() const override { return {{"offset", offset_}}; }
  void restorePrepared(const PreparedValues& values) override {
    offset_ = values.empty() ? -100.0 : values[0].second;
  }
  TrialRecord runTrial(std::int64_t, std::mt19937_64& rng) const override {
    const double v = offset_ + scale_ * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    if (++g_trials >= g_cancel_after && g_cancel_after >= 0) g_cancel = true;
    return {v, v > 0 ? 1.0 : 0.0};
  }
  std::vector<ResultRow> aggregate(const std::vector<TrialRecord>& trials) const override {
    std::vector<ResultRow> rows = Experiment::aggregate(trials);
    rows.front().add("offset", offset_);
    return rows;
  }

 private:
  double scale_;
  double offset_ = -100.0;  // unprepared
};

TTLAB_REGISTER_EXPERIMENT("test_prepared_offset", "Shard test runner",
                          [](const Params& p) { return std::make_unique<PreparedOffset>(p); });

const char kConfig[] = R"(experiment: test_prepared_offset
seed: 5
trials: 13
sweep:
  scale: [1, 2, 3]
reference:
  source: "made up"
  rows:
    - {scale: 2, value: 1.0}
)";

RunOptions options(const std::string& out) {
  RunOptions o;
  o.config_path = "shard_test.yaml";
  o.config_text = kConfig;
  o.out_dir = out;
  o.jobs = 2;
  o.progress = false;
  return o;
}

void runShard(const std::string& out, int index, int count, bool resume = false) {
  RunOptions o = options(out);
  o.shard = ShardSpec{index, count};
  o.resume = resume;
  runExperimentConfig(o);
}

const std::vector<std::string> kCompared = {"results.csv",
                                            "trials.csv",
                                            "summary.json",
                                            "config.yaml",
                                            "REPORT.md",
                                            "cells/cell_00000.json",
                                            "cells/cell_00001.json",
                                            "cells/cell_00002.json"};

TEST(ShardTest, PiecesCoverEveryTrialOnceAndSlicesDifferByAtMostOne) {
  for (int cells : {1, 3, 7}) {
    for (std::int64_t trials : {1, 5, 40}) {
      for (int n = 1; n <= 9; ++n) {
        std::vector<int> seen(static_cast<std::size_t>(cells * trials), 0);
        std::int64_t smallest = cells * trials, largest = 0;
        for (int i = 0; i < n; ++i) {
          std::int64_t size = 0;
          for (const WorkPiece& p : shardPieces(cells, trials, {i, n})) {
            ASSERT_LT(p.first_trial, p.end_trial);
            for (std::int64_t t = p.first_trial; t < p.end_trial; ++t) ++seen[p.cell * trials + t];
            size += p.end_trial - p.first_trial;
          }
          smallest = std::min(smallest, size);
          largest = std::max(largest, size);
        }
        EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), cells * trials)
            << cells << " cells, " << trials << " trials, " << n << " shards";
        EXPECT_LE(largest - smallest, 1);
      }
    }
  }
}

TEST(ShardTest, ParsesIOfNAndRejectsEverythingElse) {
  const auto s = parseShardSpec("2/5");
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->index, 2);
  EXPECT_EQ(s->count, 5);
  EXPECT_EQ(shardFolderName(*s), "2-of-5");
  for (const char* bad : {"5/5", "-1/5", "1/0", "1", "/5", "1/", "a/5", "1/5/6", "1/9999999"}) {
    EXPECT_FALSE(parseShardSpec(bad).has_value()) << bad;
  }
}

TEST(ShardTest, MergeIsByteIdenticalToOneRunForOneToSevenShardsInAnyOrder) {
  TempDir single;
  runExperimentConfig(options(single.str()));
  std::mt19937_64 rng(11);
  for (int n = 1; n <= 7; ++n) {
    TempDir sharded;
    std::vector<int> order(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    for (int i : order) runShard(sharded.str(), i, n);
    EXPECT_FALSE(fs::exists(sharded / "results.csv")) << "a shard wrote outside its folder";
    mergeShardedRun(sharded.str());
    for (const std::string& f : kCompared) {
      EXPECT_EQ(slurp(single / f), slurp(sharded / f)) << f << " with " << n << " shards";
    }
    EXPECT_TRUE(fs::exists(sharded / "provenance.json"));
    EXPECT_EQ(slurp(sharded / "summary.json").find("host"), std::string::npos);
  }
  // The offset column is prepare()'s: a merge that lost it would show the unprepared -100.
  EXPECT_EQ(slurp(single / "results.csv").find("-100"), std::string::npos);
}

TEST(ShardTest, AMissingOrDamagedShardIsNamedAndMergingTwiceIsHarmless) {
  TempDir dir;
  runShard(dir.str(), 0, 3);
  runShard(dir.str(), 2, 3);
  try {
    mergeShardedRun(dir.str());
    FAIL() << "expected a failure";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("shard 1/3: missing (no " + dir.str() +
                                         "/shards/1-of-3/plan.json)"),
              std::string::npos)
        << e.what();
  }
  runShard(dir.str(), 1, 3);
  // Shard 1 of 3 holds trials 13..25 of the 39: exactly cell 1, so its piece is the whole cell.
  const std::string piece = dir / "shards/1-of-3/cells/cell_00001.json";
  ASSERT_TRUE(fs::exists(piece));
  testing::writeText(piece, "{\"fingerprint\": \"trunc");
  try {
    mergeShardedRun(dir.str());
    FAIL() << "expected a failure";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("shard 1/3: " + piece + " is damaged"), std::string::npos)
        << e.what();
  }
  runShard(dir.str(), 1, 3, /*resume=*/true);
  mergeShardedRun(dir.str());
  const std::string first = slurp(dir / "results.csv") + slurp(dir / "trials.csv");
  mergeShardedRun(dir.str());
  EXPECT_EQ(first, slurp(dir / "results.csv") + slurp(dir / "trials.csv"));
}

TEST(ShardTest, ShardsOfTwoSplitsAreRefused) {
  TempDir dir;
  runShard(dir.str(), 0, 2);
  runShard(dir.str(), 1, 2);
  runShard(dir.str(), 0, 3);
  try {
    mergeShardedRun(dir.str());
    FAIL() << "expected a failure";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("shards of different splits"), std::string::npos)
        << e.what();
  }
}

TEST(ShardTest, AShardRerunAfterAnInterruptionReusesItsFinishedPieces) {
  TempDir single;
  runExperimentConfig(options(single.str()));
  TempDir dir;
  // Shard 0 of 2 holds trials 0..18 of the 39: all of cell 0 and 6 trials of cell 1.
  g_trials = 0;
  g_cancel = false;
  g_cancel_after = 14;
  RunOptions o = options(dir.str());
  o.jobs = 1;
  o.shard = ShardSpec{0, 2};
  o.cancel = &g_cancel;
  const RunSummary first = runExperimentConfig(o);
  g_cancel_after = -1;
  EXPECT_TRUE(first.cancelled);
  EXPECT_EQ(first.cells_run, 1);
  EXPECT_FALSE(fs::exists(dir / "shards/0-of-2/provenance.json"));
  g_trials = 0;
  o.resume = true;
  o.cancel = nullptr;
  const RunSummary second = runExperimentConfig(o);
  EXPECT_EQ(second.cells_resumed, 1);
  EXPECT_EQ(g_trials, 6);
  EXPECT_TRUE(fs::exists(dir / "shards/0-of-2/provenance.json"));
  runShard(dir.str(), 1, 2);
  mergeShardedRun(dir.str());
  for (const std::string& f : kCompared) EXPECT_EQ(slurp(single / f), slurp(dir / f)) << f;
}

TEST(ShardTest, ResumedCellsKeepTheirPreparedValues) {
  TempDir full;
  runExperimentConfig(options(full.str()));
  TempDir dir;
  g_trials = 0;
  g_cancel = false;
  g_cancel_after = 20;  // cell 0 finishes, cell 1 does not
  RunOptions o = options(dir.str());
  o.jobs = 1;
  o.cancel = &g_cancel;
  EXPECT_TRUE(runExperimentConfig(o).cancelled);
  g_cancel_after = -1;
  g_prepares = 0;
  o.cancel = nullptr;
  o.resume = true;
  EXPECT_EQ(runExperimentConfig(o).cells_resumed, 1);
  EXPECT_EQ(g_prepares, 2);  // cell 0 is restored, not prepared again
  EXPECT_EQ(slurp(full / "results.csv"), slurp(dir / "results.csv"));
}

TEST(ShardTest, TemporariesOfAKilledWriterAreRemovedAndOthersKept) {
  TempDir dir;
  fs::create_directories(dir / "cells");
  // pid 2^22 + 1 is above Linux's pid_max limit, so no live process owns it.
  testing::writeText(dir / "results.csv.tmp.4194305", "partial");
  testing::writeText(dir / "cells/cell_00000.json.tmp.4194305", "partial");
  testing::writeText(dir / "notes.txt", "mine");
  runExperimentConfig(options(dir.str()));
  EXPECT_FALSE(fs::exists(dir / "results.csv.tmp.4194305"));
  EXPECT_FALSE(fs::exists(dir / "cells/cell_00000.json.tmp.4194305"));
  EXPECT_EQ(slurp(dir / "notes.txt"), "mine");
}

}  // namespace
}  // namespace ttlab::experiments
