// Tests for experiments/lab/input_files.h and the other data-file parsers, on numerically hostile
// input: a single or tiny or identical demonstrations, NaN / Inf / huge values, singular,
// indefinite or non-symmetric covariances, zero-length and one-frame flights. Each gets a clear
// error naming the file (and line:column) or a documented behaviour with finite results.
#include "experiments/lab/input_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "experiments/harness/atomic_file.h"
#include "experiments/lab/forecast_data.h"
#include "experiments/lab/forecast_vision.h"
#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

using ::testing::HasSubstr;

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

// One demo of a smooth two-DoF movement, `n` samples over 1 s, shifted by `offset`.
std::string demoRows(const std::string& label, int n, double offset) {
  std::string rows;
  for (int i = 0; i < n; ++i) {
    const double t = n == 1 ? 0.0 : static_cast<double>(i) / (n - 1);
    rows += label + "," + std::to_string(t) + "," + std::to_string(std::sin(3 * t) + offset) +
            "," + std::to_string(t * t - offset) + "\n";
  }
  return rows;
}

// Learns a ProMP (MAP, the CLI's default) and checks what every consumer relies on: finite
// parameters and positive semi-definite covariances (eigenvalues >= -1e-9 of the largest, the
// round-off of the learning's sums).
ProMP learnChecked(const DemoSet& set) {
  const BasisFunctions basis({.num_rbf = 5, .rbf_width = 0.2, .poly_degree = 1});
  const ProMP p = learnProMP(basis, set.demos);
  EXPECT_TRUE(p.meanWeights().allFinite());
  EXPECT_TRUE(p.weightCov().allFinite());
  const Eigen::VectorXd eig =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p.weightCov()).eigenvalues();
  EXPECT_GE(eig.minCoeff(), -1e-9 * std::max(1.0, eig.maxCoeff()));
  for (double z : {0.0, 0.5, 1.0}) {
    const Gaussian g = p.marginal(z);
    EXPECT_TRUE(g.mean.allFinite() && g.cov.allFinite()) << "z = " << z;
  }
  return p;
}

TEST(DegenerateDemonstrationsTest, ASingleDemonstrationLearnsAFiniteModel) {
  const DemoSet set = parseDemonstrations("demo,t,q1,q2\n" + demoRows("a", 20, 0.0), "d.csv");
  ASSERT_EQ(set.demos.size(), 1u);
  learnChecked(set);
}

TEST(DegenerateDemonstrationsTest, TwoSampleDemosLearnAndOneSampleDemosAreRefused) {
  const DemoSet set = parseDemonstrations(
      "demo,t,q1,q2\n" + demoRows("a", 2, 0.0) + demoRows("b", 2, 0.1), "d.csv");
  learnChecked(set);
  EXPECT_THAT(errorOf([] { parseDemonstrations("demo,t,q1,q2\na,0,1,2\n", "d.csv"); }),
              HasSubstr("d.csv:2:1: column 'demo': demo 'a' has 1 sample, expected >= 2"));
}

TEST(DegenerateDemonstrationsTest, IdenticalDemonstrationsLearnAFiniteModel) {
  const DemoSet set = parseDemonstrations(
      "demo,t,q1,q2\n" + demoRows("a", 30, 0.0) + demoRows("b", 30, 0.0) + demoRows("c", 30, 0.0),
      "d.csv");
  learnChecked(set);
}

TEST(DegenerateDemonstrationsTest, NanIsMissingInfAndHugeValuesAreRefused) {
  const DemoSet set = parseDemonstrations("demo,t,q1\na,0,1\na,0.5,nan\na,1,\n", "d.csv");
  EXPECT_TRUE(std::isnan(set.demos[0].y(1, 0)));
  EXPECT_TRUE(std::isnan(set.demos[0].y(2, 0)));
  EXPECT_THAT(errorOf([] { parseDemonstrations("demo,t,q1\na,0,1\na,1,inf\n", "d.csv"); }),
              HasSubstr("d.csv:3:3: column 'q1': expected a number"));
  EXPECT_THAT(errorOf([] { parseDemonstrations("demo,t,q1\na,0,1\na,1,1e300\n", "d.csv"); }),
              HasSubstr("d.csv:3:3: column 'q1': |value| 1e+300 is above 1e100"));
  EXPECT_THAT(errorOf([] { parseDemonstrations("demo,t,q1\na,0,1\na,1e200,1\n", "d.csv"); }),
              HasSubstr("d.csv:3:2: column 't'"));
  EXPECT_THAT(errorOf([] { parseDemonstrations("demo,t,q1\na,nan,1\na,1,1\n", "d.csv"); }),
              HasSubstr("d.csv:2:2: column 't': expected a number"));
  EXPECT_THAT(errorOf([] { parseDemonstrations("demo,t,q1\n", "d.csv"); }),
              HasSubstr("d.csv: no demonstration rows"));
}

// A model JSON with a 1-RBF, no-polynomial basis and one DoF: Sigma_w is 1 x 1.
std::string prompJson(const std::string& sigma_w, const std::string& sigma_y,
                      const std::string& num_rbf = "2", const std::string& mu = "[0, 0]") {
  return R"({"format": "ttlab-promp-1", "basis": {"num_rbf": )" + num_rbf +
         R"(, "rbf_width": 0.3, "poly_degree": -1}, "dofs": ["q1"], "mu_w": )" + mu +
         R"(, "Sigma_w": )" + sigma_w + R"(, "Sigma_y": )" + sigma_y + "}";
}

TEST(DegenerateModelFileTest, CovariancesMustBeSymmetricAndSemiDefinite) {
  // Singular (rank 1) but positive semi-definite: a valid model with finite predictions.
  const PrompModel singular = parsePrompModel(prompJson("[[1, 1], [1, 1]]", "[[0.01]]"), "m.json");
  const Gaussian g = singular.promp->marginal(0.5);
  EXPECT_TRUE(g.mean.allFinite() && g.cov.allFinite());
  EXPECT_GE(g.cov(0, 0), 0.0);
  EXPECT_THAT(errorOf([] { parsePrompModel(prompJson("[[1, 0.5], [0, 1]]", "[[0.01]]"), "m.json"); }),
              HasSubstr("m.json: 'Sigma_w' is not symmetric"));
  EXPECT_THAT(errorOf([] { parsePrompModel(prompJson("[[1, 2], [2, 1]]", "[[0.01]]"), "m.json"); }),
              HasSubstr("m.json: 'Sigma_w' is not positive semi-definite"));
  EXPECT_THAT(errorOf([] { parsePrompModel(prompJson("[[1, 0], [0, 1]]", "[[0]]"), "m.json"); }),
              HasSubstr("m.json: invalid model: "));
  EXPECT_THAT(errorOf([] { parsePrompModel(prompJson("[[1, 0], [0, 1e999]]", "[[1]]"), "m.json"); }),
              HasSubstr("m.json: "));
}

TEST(DegenerateModelFileTest, SizesMustBeSmallIntegers) {
  EXPECT_THAT(errorOf([] { parsePrompModel(prompJson("[]", "[[1]]", "1e300", "[]"), "m.json"); }),
              HasSubstr("m.json: 'num_rbf' must be an integer in [0, 10000]"));
  EXPECT_THAT(errorOf([] { parsePrompModel(prompJson("[]", "[[1]]", "2.5", "[]"), "m.json"); }),
              HasSubstr("m.json: 'num_rbf' must be an integer"));
  EXPECT_THAT(errorOf([] { parsePrompModel(prompJson("[]", "[[1]]", "2", "[0, \"x\"]"), "m.json"); }),
              HasSubstr("m.json: 'mu_w' must hold finite numbers"));
  EXPECT_THAT(errorOf([] { parsePrompModel("[1, 2]", "m.json"); }),
              HasSubstr("m.json: model has no 'format'"));
}

std::string flightRows(const std::string& obs_x) {
  return "flight,frame,t_s,obs_x_m,obs_y_m,obs_z_m,true_x_m,true_y_m,true_z_m\n"
         "0,0,0," + obs_x + ",0,1,0,0,1\n";
}

TEST(DegenerateFlightsTest, OneFrameFlightsLoadAndBadNumbersAreRefused) {
  const FlightDataSet one = parseFlightCsv(flightRows("0.5"), "f.csv");
  ASSERT_EQ(one.observed.size(), 1u);
  EXPECT_EQ(one.observed[0].size(), 1);
  // An empty field is a missed observation (NaN in memory, by design).
  EXPECT_TRUE(std::isnan(parseFlightCsv(flightRows(""), "f.csv").observed[0].p_WBall_m[0].x()));
  EXPECT_THAT(errorOf([] { parseFlightCsv(flightRows("inf"), "f.csv"); }),
              HasSubstr("f.csv:2:4: column 'obs_x_m': expected a number"));
  EXPECT_THAT(errorOf([] { parseFlightCsv(flightRows("nan"), "f.csv"); }), HasSubstr("f.csv:2:4"));
  EXPECT_THAT(
      errorOf([] {
        parseFlightCsv("flight,frame,t_s,obs_x_m,obs_y_m,obs_z_m,true_x_m,true_y_m,true_z_m\n"
                       "1e300,0,0,0,0,0,0,0,0\n", "f.csv");
      }),
      HasSubstr("f.csv:2:1: column 'flight': expected a whole number in [0, 1e9]"));
  EXPECT_THAT(errorOf([] {
                parseFlightCsv(
                    "flight,frame,t_s,obs_x_m,obs_y_m,obs_z_m,true_x_m,true_y_m,true_z_m\n",
                    "f.csv");
              }),
              HasSubstr("f.csv: no flights"));
}

TEST(DegenerateFlightsTest, RecordedDataSetsOfNoOrOneFrameFlights) {
  testing::TempDir dir;
  const std::string header = "trajectory,frame,t_s,x_m,y_m,z_m,net_hit\n";
  writeFileAtomically(dir / "trajectories.csv", header);
  const std::string empty = errorOf([&] { readRecordedFlights(dir.str(), 0.0); });
  EXPECT_THAT(empty, HasSubstr(dir / "trajectories.csv"));
  writeFileAtomically(dir / "trajectories.csv", header + "0,0,0,0.1,0.2,1.0,0\n");
  const auto one = readRecordedFlights(dir.str(), 0.0);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].size(), 1u);
  EXPECT_TRUE(one[0][0].allFinite());
  writeFileAtomically(dir / "trajectories.csv", header + "0,0,0,inf,0.2,1.0,0\n");
  EXPECT_THAT(errorOf([&] { readRecordedFlights(dir.str(), 0.0); }),
              HasSubstr(dir / "trajectories.csv:2: field 4: expected a number"));
}

TEST(DegenerateDetectionsTest, NonFiniteOrHugeFieldsAreRefused) {
  const vision::CameraRig rig = vision::makeCeilingRing(
      2, Eigen::Vector3d::Zero(), 2.5, 3.0, {0, -1.3, 1.1}, vision::Intrinsics::fromFovy(0.9, 640, 480));
  const std::string cam = rig.cameras[0].name();
  EXPECT_EQ(parseDetections("frame,camera,u,v\n3," + cam + ",10,20\n", "o.csv", rig).at(3).size(), 1u);
  EXPECT_THAT(errorOf([&] { parseDetections("frame,camera,u,v\n3," + cam + ",inf,20\n", "o.csv", rig); }),
              HasSubstr("o.csv:2:3: column 'u': expected a number"));
  EXPECT_THAT(errorOf([&] { parseDetections("frame,camera,u,v\n1e300," + cam + ",1,2\n", "o.csv", rig); }),
              HasSubstr("o.csv:2: column 'frame': expected an integer >= 0"));
  EXPECT_THAT(errorOf([&] { parseDetections("frame,camera,u,v\n1,nobody,1,2\n", "o.csv", rig); }),
              HasSubstr("o.csv:2: column 'camera': unknown camera \"nobody\""));
}

}  // namespace
}  // namespace ttlab::experiments
