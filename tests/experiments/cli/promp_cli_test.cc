// Tests for experiments/cli/promp_cli.cc: `ttlab promp train|predict|condition` run as a binary.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "core/promp/promp.h"
#include "core/promp/promp_learning.h"
#include "core/random.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

using nlohmann::json;

// 2-DoF reference ProMP (3 RBFs + linear, the CLI default basis).
ProMP reference() {
  Eigen::VectorXd mu(10);
  mu << 0.2, 0.5, -0.1, 0.3, 0.4, -0.3, 0.1, 0.2, -0.2, 0.6;
  return ProMP(BasisFunctions(), 2, mu, 0.01 * Eigen::MatrixXd::Identity(10, 10),
               1e-4 * Eigen::MatrixXd::Identity(2, 2));
}

// Demonstrations of different lengths and durations, one missing sample in demo 3.
std::string demoCsv(int demos) {
  const ProMP p = reference();
  std::ostringstream csv;
  csv.precision(17);
  csv << "demo,t,shoulder,elbow\n";
  for (int n = 0; n < demos; ++n) {
    auto rng = makeRng(5, {static_cast<std::uint64_t>(n)});
    const int t_count = 40 + 3 * n;
    const double duration = 0.4 + 0.01 * n;
    const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(t_count, 2.0, 2.0 + duration);
    const Eigen::MatrixXd y = p.sampleTrajectory(demonstrationPhase(t), rng, true);
    for (int i = 0; i < t_count; ++i) {
      csv << "d" << n << "," << t[i] << "," << y(i, 0) << ",";
      if (!(n == 3 && i == 5)) csv << y(i, 1);
      csv << "\n";
    }
  }
  return csv.str();
}

TEST(PrompCliTest, TrainPredictConditionRoundTrip) {
  testing::TempDir dir;
  testing::writeText(dir / "demos.csv", demoCsv(40));
  const testing::CommandResult train =
      testing::runTtlab("promp train --demos " + dir / "demos.csv" + " --out " +
                        dir / "model.json" + " --iterations 20");
  ASSERT_EQ(train.code, 0) << train.output;
  const json model = json::parse(testing::slurp(dir / "model.json"));
  EXPECT_EQ(model["format"], "ttlab-promp-1");
  EXPECT_EQ(model["dofs"], json({"shoulder", "elbow"}));
  EXPECT_EQ(model["basis"]["size"], 5);
  EXPECT_EQ(model["training"]["method"], "map");
  EXPECT_EQ(model["training"]["num_demos"], 40);
  EXPECT_EQ(model["training"]["log_likelihood"].size(), 21u);
  ASSERT_EQ(model["mu_w"].size(), 10u);
  ASSERT_EQ(model["Sigma_w"].size(), 10u);

  // predict: the learned mean trajectory is close to the reference (40 demos of weight sd 0.1
  // -> mean standard error ~0.02 per phase; allow 0.08).
  const testing::CommandResult predict = testing::runTtlab(
      "promp predict " + dir / "model.json" + " --z 0,0.5,1", /*with_stderr=*/false);
  ASSERT_EQ(predict.code, 0) << predict.output;
  const json pred = json::parse(predict.output);
  ASSERT_EQ(pred["z"].size(), 3u);
  ASSERT_EQ(pred["mean"].size(), 3u);
  ASSERT_EQ(pred["cov"][1].size(), 2u);
  const ProMP ref = reference();
  for (int i = 0; i < 3; ++i) {
    const Eigen::VectorXd m = ref.marginal(0.5 * i).mean;
    for (int d = 0; d < 2; ++d) EXPECT_NEAR(pred["mean"][i][d].get<double>(), m[d], 0.08);
  }

  // condition: an exact joint state at z = 0 is reproduced up to the learned noise (~1e-2).
  const testing::CommandResult cond = testing::runTtlab(
      "promp condition " + dir / "model.json" + " --z 0 --q 0.9,-0.4 --out " + dir / "start.json");
  ASSERT_EQ(cond.code, 0) << cond.output;
  const json after = json::parse(
      testing::runTtlab("promp predict " + dir / "start.json" + " --z 0", false).output);
  EXPECT_NEAR(after["mean"][0][0].get<double>(), 0.9, 0.02);
  EXPECT_NEAR(after["mean"][0][1].get<double>(), -0.4, 0.02);
  const json start = json::parse(testing::slurp(dir / "start.json"));
  ASSERT_EQ(start["conditioned_on"].size(), 1u);
  // A Gaussian target keeps more variance than the exact one.
  ASSERT_EQ(testing::runTtlab("promp condition " + dir / "model.json" +
                              " --z 0 --q 0.9,-0.4 --q-cov 0.01,0.01 --out " + dir / "soft.json")
                .code,
            0);
  const json soft =
      json::parse(testing::runTtlab("promp predict " + dir / "soft.json" + " --z 0", false).output);
  EXPECT_GT(soft["cov"][0][0][0].get<double>(), after["cov"][0][0][0].get<double>());
}

void expectRejected(const std::string& csv, const std::string& message) {
  testing::TempDir dir;
  testing::writeText(dir / "bad.csv", csv);
  const testing::CommandResult r =
      testing::runTtlab("promp train --demos " + dir / "bad.csv" + " --out " + dir / "m.json");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find(dir / "bad.csv" + message), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "m.json"));
}

TEST(PrompCliTest, MalformedCsvNamesLineAndColumnAndWritesNothing) {
  expectRejected("demo,t,q1\na,0,1\na,0.1,2,3\n", ":3: expected 3 fields, got 4");
  expectRejected("demo,t,q1\na,0,1\na,0.1,x\n", ":3:3: column 'q1': expected a number, got \"x\"");
  expectRejected("demo,t,q1\na,0,1\na,0.1,2\nb,0,1\n",
                 ":4:1: column 'demo': demo 'b' has 1 sample, expected >= 2");
  expectRejected("demo,t,q1\na,0.5,1\na,0.5,2\n",
                 ":3:2: column 't': demo 'a' has zero duration (t = 0.5 on all its rows)");
  expectRejected("demo,t,q1\na,0,1\na,0.2,2\na,0.1,2\n",
                 ":4:2: column 't': time decreases from 0.2 to 0.1 within demo 'a'");
  expectRejected("demo,time,q1\na,0,1\n", ":1:1: header must be demo,t,<dof columns>");
}

TEST(PrompCliTest, BadArgumentsAreClearErrors) {
  testing::TempDir dir;
  testing::writeText(dir / "demos.csv", demoCsv(3));
  ASSERT_EQ(testing::runTtlab("promp train --demos " + dir / "demos.csv" + " --out " +
                              dir / "m.json" + " --method lsm --rbf 2 --poly 0")
                .code,
            0);
  const testing::CommandResult q = testing::runTtlab("promp condition " + dir / "m.json" +
                                                     " --z 0.5 --q 1,2,3 --out " + dir / "c.json");
  EXPECT_NE(q.code, 0);
  EXPECT_NE(q.output.find("--q: 3 values, the model has 2 DoFs"), std::string::npos) << q.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "c.json"));
  const testing::CommandResult m = testing::runTtlab("promp train --demos " + dir / "demos.csv" +
                                                     " --out " + dir / "x.json --method bayes");
  EXPECT_NE(m.output.find("method is 'bayes'"), std::string::npos) << m.output;
  const testing::CommandResult z =
      testing::runTtlab("promp predict " + dir / "m.json" + " --z 0,abc");
  EXPECT_NE(z.output.find("--z: 'abc' is not a finite number"), std::string::npos) << z.output;
}

}  // namespace
}  // namespace ttlab::experiments
