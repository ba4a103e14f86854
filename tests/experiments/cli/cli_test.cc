// Tests for the `ttlab` binary's run/validate commands (experiments/cli/): exit codes, messages,
// and the embedded default config.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

TEST(CliTest, ValidateAcceptsTheShippedConfigsAndRejectsBadOnesWithExitCode2) {
  const std::string configs = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/";
  const testing::CommandResult ok =
      testing::runTtlab("validate " + configs + "interval_coverage.yaml");
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_NE(ok.output.find("ok (experiment interval_coverage, 9 cells x 4000 trials)"),
            std::string::npos)
      << ok.output;

  testing::TempDir dir;
  testing::writeText(dir / "bad.yaml", "experiment: interval_coverage\nparams:\n  sd: abc\n");
  const testing::CommandResult bad = testing::runTtlab("validate " + dir / "bad.yaml");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.output, "ttlab: error: " + dir / "bad.yaml" +
                            ":3:7: params.sd: expected a number >= 0, got \"abc\"\n");
}

TEST(CliTest, WithoutAConfigTheEmbeddedDefaultIsUsed) {
  const testing::CommandResult r = testing::runTtlab("validate");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("configs/quickstart.yaml: ok (experiment "), std::string::npos) << r.output;
}

TEST(CliTest, RunHonoursSetAndWritesTheReport) {
  testing::TempDir dir;
  const std::string config = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/interval_coverage.yaml";
  const testing::CommandResult r =
      testing::runTtlab("run " + config + " --out " + dir.str() + " --quiet --set trials=20 -j 2");
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string resolved = testing::slurp(dir / "config.yaml");
  EXPECT_NE(resolved.find("trials: 20"), std::string::npos) << resolved;
  EXPECT_NE(testing::slurp(dir / "REPORT.md").find("| distribution |"), std::string::npos);
}

TEST(CliTest, UsageErrorsExitWith2) {
  EXPECT_EQ(testing::runTtlab("run").code, 2);  // --out is required
  EXPECT_EQ(testing::runTtlab("nosuchcommand").code, 2);
  const testing::CommandResult help = testing::runTtlab("run --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.output.find("--resume"), std::string::npos);
}

}  // namespace
}  // namespace ttlab::experiments
