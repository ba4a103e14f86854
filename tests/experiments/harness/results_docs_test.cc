// Tests for experiments/harness/results_docs.h and experiments/harness/provenance.h: result
// blocks, benchmark and headline tables generated from result files, --check, provenance.json, and
// that the repository's own docs are up to date with its committed results.
#include "experiments/harness/results_docs.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "experiments/harness/atomic_file.h"
#include "experiments/harness/config_tree.h"
#include "experiments/harness/harness.h"
#include "experiments/harness/provenance.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

using testing::slurp;
using testing::TempDir;
using testing::writeText;

// A small, fast run of the interval-coverage runner, with one reference row.
const char kConfig[] = R"(experiment: interval_coverage
seed: 7
trials: 40
sweep:
  distribution: [normal, exponential]
  samples: [5, 20]
params: {mean: 1.0, sd: 2.0, probability: 0.1}
reference:
  source: "nominal coverage"
  rows:
    - {distribution: normal, covered: 0.95}
)";

// A source root with configs/cov.yaml, and its run recorded in experiments/results/cov/.
std::string makeRoot(const TempDir& dir, bool record = true) {
  std::filesystem::create_directories(dir / "configs");
  writeText(dir / "configs/cov.yaml", kConfig);
  if (record) {
    RunOptions options;
    options.config_path = dir / "configs/cov.yaml";
    options.out_dir = dir / "experiments/results/cov";
    options.progress = false;
    runRecordingProvenance(options);
  }
  return dir.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

int countPrefix(const std::string& text, const std::string& prefix) {
  int n = 0;
  for (const std::string& line : lines(text)) n += line.rfind(prefix, 0) == 0;
  return n;
}

TEST(ProvenanceTest, ContentHashIsFnv1a64) {
  // Published FNV-1a 64-bit test vectors.
  EXPECT_EQ(contentHash(""), "fnv1a64:cbf29ce484222325");
  EXPECT_EQ(contentHash("a"), "fnv1a64:af63dc4c8601ec8c");
}

TEST(ProvenanceTest, CommandLineReproducesTheOptionsAndQuotesShellText) {
  RunOptions options;
  options.config_path = "configs/table_3_1.yaml";
  options.overrides = {"trials=200", "sweep.cameras=[4, 8]"};
  options.seed = 5;
  options.out_dir = "out dir";
  options.jobs = 2;  // Not part of the command: results do not depend on it.
  EXPECT_EQ(runCommandLine(options),
            "ttlab run configs/table_3_1.yaml --set trials=200 --set 'sweep.cameras=[4, 8]' "
            "--seed 5 --out 'out dir'");
}

TEST(ProvenanceTest, IsWrittenBesideTheResultsAndKeptOutOfThem) {
  TempDir dir;
  const std::string root = makeRoot(dir);
  const std::string with = root + "/experiments/results/cov";
  const Provenance p = readProvenance(with + "/provenance.json");
  EXPECT_EQ(p.experiment, "interval_coverage");
  EXPECT_EQ(p.seed, 7u);
  EXPECT_EQ(p.trials_per_cell, 40);
  EXPECT_EQ(p.config_hash, contentHash(kConfig));
  EXPECT_EQ(p.command, "ttlab run " + root + "/configs/cov.yaml --out " + with);
  EXPECT_EQ(p.date_utc.size(), 20u) << p.date_utc;  // YYYY-MM-DDTHH:MM:SSZ
  EXPECT_GE(p.wall_s, 0.0);
  EXPECT_GE(p.cpu_s, 0.0);
  EXPECT_FALSE(p.host.empty());

  // The same run without provenance: results.csv and summary.json are byte-identical, so
  // provenance (host, date, timings) never reaches them.
  RunOptions options;
  options.config_path = root + "/configs/cov.yaml";
  options.out_dir = dir / "plain";
  options.progress = false;
  runExperimentConfig(options);
  EXPECT_FALSE(std::filesystem::exists(dir / "plain/provenance.json"));
  EXPECT_EQ(slurp(dir / "plain/results.csv"), slurp(with + "/results.csv"));
  EXPECT_EQ(slurp(dir / "plain/summary.json"), slurp(with + "/summary.json"));
}

TEST(ProvenanceTest, TtlabRunWritesItWithTheCommandThatReproducesTheRun) {
  TempDir dir;
  const std::string root = makeRoot(dir, false);
  const std::string out = dir / "run";
  const auto run = testing::runTtlab(
      "run " + root + "/configs/cov.yaml --set trials=20 --seed 3 --quiet --out " + out);
  ASSERT_EQ(run.code, 0) << run.output;
  const Provenance p = readProvenance(out + "/provenance.json");
  EXPECT_EQ(p.command,
            "ttlab run " + root + "/configs/cov.yaml --set trials=20 --seed 3 --out " + out);
  EXPECT_EQ(p.seed, 3u);
  EXPECT_EQ(p.trials_per_cell, 20);
}

TEST(ResultsDocsTest, ResultBlockShowsChosenColumnsAndRowsWithThesisAndProvenance) {
  TempDir dir;
  const std::string root = makeRoot(dir);
  const std::string text =
      "# Folder\n<!-- results:cov columns=distribution,samples,covered where=distribution:normal "
      "-->\n"
      "old text\n<!-- /results -->\ntail\n";
  std::vector<DocsBlock> blocks;
  const std::string out = regenerateDocs(root, "vision/README.md", text, &blocks);
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_EQ(blocks[0].line, 2);
  EXPECT_TRUE(blocks[0].stale);
  EXPECT_FALSE(blocks[0].placeholder);
  EXPECT_EQ(out.find("old text"), std::string::npos);
  EXPECT_NE(out.find("| distribution | samples | covered | thesis covered |"), std::string::npos)
      << out;
  EXPECT_EQ(countPrefix(out, "| normal | "), 2) << out;  // samples 5 and 20
  EXPECT_EQ(countPrefix(out, "| exponential | "), 0) << out;
  EXPECT_NE(out.find(" | 0.95 |"), std::string::npos) << out;  // thesis value beside ours
  EXPECT_NE(out.find("Made by `ttlab run "), std::string::npos) << out;
  EXPECT_NE(out.find("(seed 7, 40 trials per cell"), std::string::npos) << out;
  EXPECT_NE(out.find("(../experiments/results/cov/REPORT.md)"), std::string::npos) << out;
  EXPECT_EQ(out.substr(out.size() - 23), "<!-- /results -->\ntail\n");

  // Regenerating the generated text changes nothing.
  std::vector<DocsBlock> again;
  EXPECT_EQ(regenerateDocs(root, "vision/README.md", out, &again), out);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_FALSE(again[0].stale);
}

TEST(ResultsDocsTest, MarkersInCodeFencesAreExamplesNotBlocks) {
  TempDir dir;
  const std::string root = makeRoot(dir);
  const std::string text = "```\n<!-- results:cov -->\n<!-- /results -->\n```\n";
  std::vector<DocsBlock> blocks;
  EXPECT_EQ(regenerateDocs(root, "README.md", text, &blocks), text);
  EXPECT_TRUE(blocks.empty());
}

TEST(ResultsDocsTest, MissingResultsGiveAPlaceholderThatNamesTheCommand) {
  TempDir dir;
  const std::string root = makeRoot(dir, false);
  bool placeholder = false;
  EXPECT_EQ(renderDocsBlock(root, "README.md", "cov", "README.md:1:1", &placeholder),
            "_Not recorded yet: `ttlab run configs/cov.yaml --out experiments/results/cov`, then "
            "`ttlab docs`._\n");
  EXPECT_TRUE(placeholder);
  EXPECT_EQ(renderDocsBlock(root, "README.md", "bench/promp_bench", "README.md:1:1", &placeholder),
            "_Not recorded yet: `experiments/bench/record.sh promp_bench`, then `ttlab docs`._\n");
}

TEST(ResultsDocsTest, CheckReportsStaleFilesWithoutWritingAndUpdateFixesThem) {
  TempDir dir;
  const std::string root = makeRoot(dir);
  const std::string readme = "<!-- results:cov -->\n<!-- /results -->\n";
  writeText(dir / "README.md", readme);
  std::filesystem::create_directories(dir / "vision");
  writeText(dir / "vision/README.md", "no blocks here\n");

  const DocsRun check = updateDocs(root, true);
  ASSERT_EQ(check.changed_files, std::vector<std::string>{"README.md"});
  ASSERT_EQ(check.blocks.size(), 1u);
  EXPECT_TRUE(check.blocks[0].stale);
  EXPECT_EQ(slurp(dir / "README.md"), readme);

  const DocsRun update = updateDocs(root, false);
  EXPECT_EQ(update.changed_files, std::vector<std::string>{"README.md"});
  EXPECT_NE(slurp(dir / "README.md"), readme);
  EXPECT_TRUE(updateDocs(root, true).changed_files.empty());

  // A changed result makes the block stale again.
  std::filesystem::remove_all(dir / "experiments/results/cov");
  EXPECT_EQ(updateDocs(root, true).changed_files, std::vector<std::string>{"README.md"});
}

TEST(ResultsDocsTest, CliCheckExitsWith1WhenStaleAnd0WhenCurrent) {
  TempDir dir;
  const std::string root = makeRoot(dir);
  writeText(dir / "README.md", "<!-- results:cov -->\n<!-- /results -->\n");
  const auto stale = testing::runTtlab("docs --check --root " + root);
  EXPECT_EQ(stale.code, 1) << stale.output;
  EXPECT_NE(stale.output.find("README.md:1: results:cov is out of date"), std::string::npos)
      << stale.output;
  EXPECT_EQ(testing::runTtlab("docs --root " + root).code, 0);
  const auto current = testing::runTtlab("docs --check --root " + root);
  EXPECT_EQ(current.code, 0) << current.output;
}

TEST(ResultsDocsTest, MalformedBlocksAreErrorsNamingFileLineAndKey) {
  TempDir dir;
  const std::string root = makeRoot(dir);
  std::vector<DocsBlock> blocks;
  auto message = [&](const std::string& text) {
    try {
      regenerateDocs(root, "README.md", text, &blocks);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("x\n<!-- results:cov colums=a -->\n<!-- /results -->\n"),
            "README.md:2:1: results:cov: unknown option \"colums\" (known here: columns, config, "
            "where)");
  EXPECT_EQ(message("<!-- results:cov -->\n"),
            "README.md:1:1: results: block never closed (expected <!-- /results -->)");
  EXPECT_EQ(message("<!-- /results -->\n"),
            "README.md:1:1: results: closing marker without a block");
  EXPECT_EQ(
      message("<!-- results:../x -->\n<!-- /results -->\n"),
      "README.md:1:1: results: expected a result name (letters, digits, _ . / -), got \"../x\"");
  EXPECT_EQ(message("<!-- results:cov columns=covered,nope -->\n<!-- /results -->\n"),
            "README.md:1:1: columns: no column \"nope\" (columns: distribution, samples, trials, "
            "covered, thesis covered, interval_width, abs_error)");
}

// Google Benchmark JSON with five repetitions of BM_A (and its aggregates, which must not count
// as repetitions) and one of BM_B.
const char kBench[] = R"({
  "context": {"date": "2030-01-02T03:04:05+00:00", "host_name": "box", "num_cpus": 2,
              "command": "build/bin/x_bench --benchmark_repetitions=5", "git_commit": "0123456789abcdef",
              "cpu_model": "Some CPU"},
  "benchmarks": [
    {"name": "BM_A/35", "run_name": "BM_A/35", "run_type": "iteration", "real_time": 2.0, "cpu_time": 1.0, "time_unit": "us", "items": 10},
    {"name": "BM_A/35", "run_name": "BM_A/35", "run_type": "iteration", "real_time": 3.0, "cpu_time": 2.0, "time_unit": "us", "items": 20},
    {"name": "BM_A/35", "run_name": "BM_A/35", "run_type": "iteration", "real_time": 4.0, "cpu_time": 3.0, "time_unit": "us", "items": 30},
    {"name": "BM_A/35", "run_name": "BM_A/35", "run_type": "iteration", "real_time": 5.0, "cpu_time": 4.0, "time_unit": "us", "items": 40},
    {"name": "BM_A/35", "run_name": "BM_A/35", "run_type": "iteration", "real_time": 900.0, "cpu_time": 100.0, "time_unit": "us", "items": 50},
    {"name": "BM_A/35_median", "run_name": "BM_A/35", "run_type": "aggregate", "aggregate_name": "median", "real_time": 4.0, "cpu_time": 3.0, "time_unit": "us"},
    {"name": "BM_B", "run_name": "BM_B", "run_type": "iteration", "real_time": 7.0, "cpu_time": 6.0, "time_unit": "ms"}
  ]
})";

TEST(ResultsDocsTest, BenchBlockShowsMediansOfTheRepetitionsAndTheMachine) {
  TempDir dir;
  writeText(dir / "README.md", "");
  writeFileAtomically(dir / "experiments/results/bench/x_bench.json", kBench);
  const std::string out = renderDocsBlock(dir.str(), "README.md", "bench/x_bench", "README.md:1:1");
  const std::vector<std::string> rows = lines(out);
  ASSERT_GE(rows.size(), 6u) << out;
  EXPECT_EQ(rows[0], "| benchmark | real time | CPU time | CPU time range | items |");
  // Medians of {2,3,4,5,900} and {1,2,3,4,100}: the outlier repetition moves neither.
  EXPECT_EQ(rows[2], "| `BM_A/35` | 4 us | 3 us | [1, 100] | 30 |");
  EXPECT_EQ(rows[3], "| `BM_B` | 7 ms | 6 ms | [6, 6] |  |");
  EXPECT_EQ(rows[5],
            "Medians of 5 repetitions; made by `build/bin/x_bench --benchmark_repetitions=5` at "
            "commit `0123456789ab` on box (Some CPU, 2 CPUs), 2030-01-02. Raw: "
            "[experiments/results/bench/x_bench.json](experiments/results/bench/x_bench.json).");
  const std::string only_b =
      renderDocsBlock(dir.str(), "README.md", "bench/x_bench filter=BM_B", "README.md:1:1");
  EXPECT_EQ(only_b.find("BM_A"), std::string::npos) << only_b;
  EXPECT_NE(only_b.find("`BM_B`"), std::string::npos) << only_b;
}

TEST(ResultsDocsTest, HeadlineRowsTakeOursFromTheReportAndTheThesisFromTheConfig) {
  TempDir dir;
  const std::string root = makeRoot(dir);
  writeText(dir / "experiments/results/headline.yaml",
            "rows:\n"
            "  - {artefact: \"Coverage, n = 5\", result: cov, config: configs/cov.yaml,\n"
            "     row: {distribution: normal, samples: 5}, column: covered}\n"
            "  - {artefact: \"Not run yet\", result: later, config: configs/cov.yaml,\n"
            "     row: {distribution: normal}, column: covered}\n");
  const std::string out = renderDocsBlock(root, "README.md", "headline", "README.md:1:1");
  const std::vector<std::string> rows = lines(out);
  ASSERT_EQ(rows.size(), 4u) << out;
  EXPECT_EQ(rows[0], "| thesis artefact | thesis | ours (95% interval) | full result |");
  // Ours is the report's own cell for (normal, 5): its value and interval.
  const std::string report = slurp(dir / "experiments/results/cov/REPORT.md");
  const std::size_t at = report.find("| normal | 5 | 40 | ");
  ASSERT_NE(at, std::string::npos) << report;
  const std::size_t start = at + std::string("| normal | 5 | 40 | ").size();
  const std::string ours = report.substr(start, report.find(" |", start) - start);
  EXPECT_NE(ours.find(" ["), std::string::npos) << ours;
  EXPECT_EQ(rows[2],
            "| Coverage, n = 5 | 0.95 | " + ours + " | [cov](experiments/results/cov/REPORT.md) |");
  EXPECT_EQ(rows[3], "| Not run yet | 0.95 | not recorded yet | — |");

  writeText(dir / "experiments/results/headline.yaml",
            "rows:\n  - {artefact: a, result: cov, config: configs/cov.yaml, row: {}, column: x, "
            "unit: cm}\n");
  try {
    renderDocsBlock(root, "README.md", "headline", "README.md:1:1");
    FAIL() << "an unknown key is an error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rows[0].unit: unknown key"), std::string::npos)
        << e.what();
  }
}

TEST(ResultsDocsTest, HeadlineBenchRowsTakeTheMedianCpuTimeInMilliseconds) {
  TempDir dir;
  const std::string root = makeRoot(dir, /*record=*/false);
  writeFileAtomically(dir / "experiments/results/bench/x_bench.json", kBench);
  writeText(dir / "experiments/results/headline.yaml",
            "rows:\n"
            "  - {artefact: \"A at 35\", bench: x_bench, benchmark: BM_A/35, config: configs/cov.yaml,\n"
            "     row: {distribution: normal, samples: 5}, column: covered}\n"
            "  - {artefact: \"Not recorded\", bench: y_bench, benchmark: BM_A, config: configs/cov.yaml,\n"
            "     row: {distribution: normal, samples: 5}, column: covered}\n");
  const std::vector<std::string> rows =
      lines(renderDocsBlock(root, "README.md", "headline", "README.md:1:1"));
  ASSERT_EQ(rows.size(), 4u);
  // CPU times {1, 2, 3, 4, 100} us: median 3 us = 0.003 ms, range 0.001 to 0.1 ms.
  EXPECT_EQ(rows[2],
            "| A at 35 | 0.95 | 0.003 CPU, range [0.001, 0.1] | "
            "[x_bench](experiments/results/bench/x_bench.json) |");
  EXPECT_EQ(rows[3], "| Not recorded | 0.95 | not recorded yet | — |");
  writeText(dir / "experiments/results/headline.yaml",
            "rows:\n  - {artefact: a, bench: x_bench, benchmark: BM_C, config: configs/cov.yaml,\n"
            "     row: {}, column: covered}\n");
  try {
    renderDocsBlock(root, "README.md", "headline", "README.md:1:1");
    FAIL() << "a benchmark missing from the file is an error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "benchmark: experiments/results/bench/x_bench.json has no benchmark \"BM_C\""),
              std::string::npos)
        << e.what();
  }
}

// The repository's docs match its committed results: a result table typed or edited by hand, or
// a result folder changed without `ttlab docs`, fails here.
TEST(ResultsDocsTest, RepositoryDocsAreUpToDate) {
  const auto result =
      testing::runTtlab(std::string("docs --check --root ") + TTLAB_TEST_SOURCE_DIR);
  EXPECT_EQ(result.code, 0) << result.output;
}

}  // namespace
}  // namespace ttlab::experiments
