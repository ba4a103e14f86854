// CLI subcommands of the ball tracker (thesis chapter 3).
//
// `ttlab vision triangulate --rig RIG.yaml --obs OBS.csv --out OUT.csv [--epsilon PX]
//                           [--consensus alg7|robust] [--gate XMIN YMIN ZMIN XMAX YMAX ZMAX]`
//   OBS.csv: header with columns frame,camera,u,v (others ignored); one row per detection:
//   frame an integer >= 0, camera a name from the rig, u and v finite pixels. A camera at most
//   once per frame. OUT.csv: frame,x,y,z,support,reproj_px, one row per input frame in ascending
//   order; x,y,z (m, world) and reproj_px (RMS over the supporters) empty when no position was
//   found (fewer than two consistent cameras), support 0. Bad rows are errors naming
//   OBS.csv:line.
//
// `ttlab train detector --out CLASSIFIER.txt [--source synthetic|rendered] [--train N] [--test N]
//                       [--seed S]`
//   Trains the 5x5 logistic unit (vision/ball_classifier.h) by Newton's method on labelled
//   images: synthetic lab images (vision/synthetic_images.h; N images), or the MuJoCo world's
//   4 ceiling cameras rendering a ball at random positions over the table (N frames x 4 images;
//   labels are the projected centre and radius, experiments/lab/vision_rendered.h). Prints the loss per iteration and a
//   held-out report (pixel precision/recall at p = 0.5; detection rate, false detections and
//   centroid error of the whole detector), and saves the classifier.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/random.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/config_tree.h"
#include "experiments/harness/csv.h"
#include "experiments/cli/subcommand.h"
#include "experiments/lab/input_files.h"
#include "experiments/lab/vision_rendered.h"
#include "vision/ball_classifier.h"
#include "vision/ball_detector.h"
#include "vision/consensus.h"
#include "vision/rig_yaml.h"
#include "vision/synthetic_images.h"

namespace ttlab::experiments {
namespace {

struct TriangulateArgs {
  std::string rig;
  std::string obs;
  std::string out;
  double epsilon_px = 4.0;
  std::string consensus = "alg7";
  std::string old_method;  // --method, refused: configs call the choice `consensus`
  std::vector<double> gate;
};

int triangulateCommand(const TriangulateArgs& args) {
  if (!args.old_method.empty()) {
    throw ConfigError({"--method", 0, 0}, "--method", "--method was renamed: use --consensus");
  }
  const vision::CameraRig rig = vision::readRigYaml(args.rig);
  const DetectionFrames frames = parseDetections(readFile(args.obs), args.obs, rig);

  vision::ConsensusOptions options;
  options.method = vision::parseConsensusMethod(args.consensus);
  options.epsilon_px = args.epsilon_px;
  if (!args.gate.empty()) {
    if (args.gate.size() != 6) {
      throw ConfigError({"--gate", 0, 0}, "--gate", "expected 6 numbers: XMIN YMIN ZMIN XMAX YMAX ZMAX");
    }
    options.workspace_W = Eigen::AlignedBox3d(Eigen::Vector3d(args.gate[0], args.gate[1], args.gate[2]),
                                              Eigen::Vector3d(args.gate[3], args.gate[4], args.gate[5]));
  }
  const vision::ConsensusModel model(rig);
  vision::ConsensusWorkspace workspace(static_cast<int>(rig.cameras.size()));
  vision::ConsensusResult result;
  CsvWriter out;
  out.header({"frame", "x", "y", "z", "support", "reproj_px"});
  int found = 0;
  for (const auto& [frame, obs] : frames) {
    vision::consensusTriangulate(model, obs, options, &workspace, &result);
    found += result.found;
    out.row({std::to_string(frame), formatNumber(result.p_W.x()), formatNumber(result.p_W.y()),
             formatNumber(result.p_W.z()), std::to_string(result.support),
             formatNumber(result.reproj_px)});
  }
  writeFileAtomically(args.out, out.str());
  std::printf("ttlab vision triangulate: %d of %zu frames with a position (%s, epsilon %g px) -> %s\n",
              found, frames.size(), args.consensus.c_str(), args.epsilon_px, args.out.c_str());
  return 0;
}

struct TrainArgs {
  std::string out;
  std::string source = "synthetic";
  int train = 100;
  int test = 50;
  std::uint64_t seed = 1;
};

int trainCommand(const TrainArgs& args) {
  std::mt19937_64 rng = makeRng(args.seed, {0});
  std::mt19937_64 test_rng = makeRng(args.seed, {1});
  const vision::SyntheticImageOptions image_options;
  std::vector<vision::LabelledImage> train, test;
  if (args.source == "rendered") {
    RenderedLab lab;
    // Over the table and both robots' reach: where the tracker must find the ball.
    const Eigen::AlignedBox3d region(Eigen::Vector3d(-0.8, -1.8, 0.8), Eigen::Vector3d(0.8, 1.8, 1.6));
    train = renderLabelledImages(lab, args.train, region, rng);
    test = renderLabelledImages(lab, args.test, region, test_rng);
  } else {
    for (int i = 0; i < args.train; ++i) train.push_back(vision::synthesizeBallImage(image_options, rng));
    for (int i = 0; i < args.test; ++i) test.push_back(vision::synthesizeBallImage(image_options, test_rng));
  }
  const vision::TrainingOptions options;
  vision::TrainingReport report;
  const vision::BallClassifier classifier = vision::trainBallClassifier(train, options, rng, &report);
  std::printf("training: %zu images (%s, %dx%d), %d positive and %d negative pixels\n",
              train.size(), args.source.c_str(), train[0].rgb.cols, train[0].rgb.rows,
              report.positives, report.negatives);
  for (std::size_t i = 0; i < report.loss.size(); ++i) {
    std::printf("  iteration %zu: cross-entropy %.6g\n", i, report.loss[i]);
  }
  const vision::PixelMetrics pixels = vision::evaluatePixels(classifier, test, 0.5, options);
  vision::BallDetector detector(classifier);
  int with_ball = 0, detected = 0, false_detections = 0;
  double error_sum = 0.0, error_max = 0.0;
  for (const auto& im : test) {
    const auto region = detector.detect(im.rgb);
    if (im.balls.empty()) {
      false_detections += region.has_value();
      continue;
    }
    ++with_ball;
    if (!region) continue;
    const double e = std::hypot(region->u_px - im.balls[0].u_px, region->v_px - im.balls[0].v_px);
    if (e > 2.0 * im.balls[0].radius_px) {
      ++false_detections;  // found something, but not the ball
      continue;
    }
    ++detected;
    error_sum += e;
    error_max = std::max(error_max, e);
  }
  std::printf("held out (%zu images): pixel precision %.4f recall %.4f at p = 0.5\n", test.size(),
              pixels.precision, pixels.recall);
  std::printf("  detector: %d of %d balls found, %d false detections, centroid error mean %.3f px max %.3f px\n",
              detected, with_ball, false_detections, detected > 0 ? error_sum / detected : NAN,
              error_max);
  writeFileAtomically(args.out, classifier.toText());
  std::printf("saved %s\n", args.out.c_str());
  return 0;
}

const bool kGroups = registerSubcommandGroup("vision", "Ball tracking: triangulation of detections") &&
                     registerSubcommandGroup("train", "Train models");

TTLAB_REGISTER_SUBCOMMAND(
    "vision triangulate",
    "3D ball positions from per-camera detections by consensus (thesis Algorithm 7)",
    [](CLI::App& app) {
      auto args = std::make_shared<TriangulateArgs>();
      app.add_option("--rig", args->rig, "Camera rig (YAML, vision/rig_yaml.h)")->required();
      app.add_option("--obs", args->obs, "Detections: CSV with frame,camera,u,v")->required();
      app.add_option("--out", args->out, "Output CSV: frame,x,y,z,support,reproj_px")->required();
      app.add_option("--epsilon", args->epsilon_px, "Support threshold on reprojection error (px)")
          ->check(CLI::PositiveNumber);
      app.add_option("--consensus", args->consensus, "alg7 (the thesis) or robust (ours)")
          ->check(CLI::IsMember({"alg7", "robust"}));
      app.add_option("--method", args->old_method, "renamed: --consensus")->group("");
      app.add_option("--gate", args->gate,
                     "robust: the volume a ball can be in, XMIN YMIN ZMIN XMAX YMAX ZMAX (m)")
          ->expected(6);
      return [args] { return triangulateCommand(*args); };
    });

TTLAB_REGISTER_SUBCOMMAND(
    "train detector",
    "Train the 5x5 logistic ball classifier (thesis section 3.2.1) on labelled images",
    [](CLI::App& app) {
      auto args = std::make_shared<TrainArgs>();
      app.add_option("--out", args->out, "Classifier file to write")->required();
      app.add_option("--source", args->source, "synthetic (drawn) or rendered (MuJoCo cameras)")
          ->check(CLI::IsMember({"synthetic", "rendered"}));
      app.add_option("--train", args->train, "Training images (rendered: frames of 4 images)")
          ->check(CLI::Range(1, 100000));
      app.add_option("--test", args->test, "Held-out images (rendered: frames)")
          ->check(CLI::Range(1, 100000));
      app.add_option("--seed", args->seed, "Seed of the image and sampling streams");
      return [args] { return trainCommand(*args); };
    });

}  // namespace
}  // namespace ttlab::experiments
