#include "tests/fuzz/fuzz_entries.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/forecast/nn/lstm_forecaster.h"
#include "core/forecast/nn/model_file.h"
#include "core/forecast/nn/tvae.h"
#include "experiments/harness/config_tree.h"
#include "experiments/harness/csv.h"
#include "experiments/harness/harness.h"
#include "experiments/harness/shard.h"
#include "experiments/lab/forecast_data.h"
#include "experiments/lab/forecast_vision.h"
#include "experiments/lab/input_files.h"
#include "experiments/lab/render_job.h"
#include "vision/ball_classifier.h"
#include "vision/rig_yaml.h"
#include "vision/triangulation.h"

namespace ttlab::fuzz {

namespace {

using experiments::ConfigError;

[[noreturn]] void finding(const std::string& what) { throw FuzzFinding(what); }

bool startsWith(const std::string& text, const std::string& prefix) {
  return text.compare(0, prefix.size(), prefix) == 0;
}

// Configs are named as if they were in configs/, so that their relative paths (models, rigs)
// resolve as the shipped configs' do.
const std::string& configSource() {
  static const std::string source = std::string(TTLAB_FUZZ_SOURCE_DIR) + "/configs/fuzz.yaml";
  return source;
}

// A config refused for a config reason must be located in the config or in an override; a data
// file it names (a rig, a model) may be refused as a data file, naming that file.
void checkConfigRefusal(const std::exception& e, bool overrides) {
  const std::string what = e.what();
  if (dynamic_cast<const ConfigError*>(&e) != nullptr) {
    const bool located = startsWith(what, configSource() + ":") ||
                         (overrides && startsWith(what, "--set ")) ||
                         startsWith(what, configSource() + ": ");
    if (!located) finding("config error not located in the input: " + what);
    return;
  }
  if (dynamic_cast<const std::runtime_error*>(&e) != nullptr && what.find('/') != std::string::npos) {
    return;  // a data file named by the config (exit 1 in the CLI)
  }
  finding(std::string("config refused without a located message: ") + what);
}

void runConfig(const std::string& bytes) {
  experiments::RunOptions options;
  options.config_path = configSource();
  options.config_text = bytes;
  try {
    experiments::resolveConfig(options);
  } catch (const std::exception& e) {
    checkConfigRefusal(e, false);
  }
}

// A `ttlab render` config, named as if it were in configs/.
void runRenderConfig(const std::string& bytes) {
  try {
    experiments::readRenderJob(experiments::parseYaml(bytes, configSource()));
  } catch (const std::exception& e) {
    checkConfigRefusal(e, false);
  }
}

// The shipped configs, each a base for --set overrides.
const std::vector<std::string>& shippedConfigs() {
  static const std::vector<std::string> texts = [] {
    std::vector<std::filesystem::path> paths;
    for (const auto& entry :
         std::filesystem::directory_iterator(std::string(TTLAB_FUZZ_SOURCE_DIR) + "/configs")) {
      if (entry.path().extension() == ".yaml") paths.push_back(entry.path());
    }
    std::sort(paths.begin(), paths.end());
    std::vector<std::string> out;
    for (const auto& p : paths) {
      std::ifstream in(p, std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      out.push_back(text.str());
    }
    return out;
  }();
  return texts;
}

// First byte: which shipped config; then one "key=value" override per line.
void runOverrides(const std::string& bytes) {
  if (bytes.empty() || shippedConfigs().empty()) return;
  experiments::RunOptions options;
  options.config_path = configSource();
  options.config_text =
      shippedConfigs()[static_cast<unsigned char>(bytes[0]) % shippedConfigs().size()];
  std::istringstream lines(bytes.substr(1));
  for (std::string line; std::getline(lines, line);) options.overrides.push_back(line);
  try {
    experiments::resolveConfig(options);
  } catch (const std::exception& e) {
    checkConfigRefusal(e, true);
  }
}

// A data file's parser: refusals are std::runtime_error starting with "<source>:" or
// "<prefix><source>:"; any other exception is a finding.
template <typename Parse>
void runDataParser(const std::string& source, const char* prefix, Parse parse) {
  try {
    parse();
  } catch (const FuzzFinding&) {
    throw;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (!startsWith(what, std::string(prefix) + source + ":")) {
      finding("data-file error does not name " + source + ": " + what);
    }
  } catch (const std::exception& e) {
    finding(std::string("data file refused with an unexpected exception: ") + e.what());
  }
}

void expectFinite(const Eigen::Ref<const Eigen::MatrixXd>& m, const char* what) {
  if (!m.allFinite()) finding(std::string("a parsed value is not finite: ") + what);
}

// Parses a rig and uses it: every camera projects a point in front of it, and two cameras'
// projections triangulate back to a finite point (or to none).
void runRigYaml(const std::string& bytes) {
  runDataParser("rig.yaml", "", [&] {
    const vision::CameraRig rig = vision::rigFromYaml(bytes, "rig.yaml");
    std::vector<vision::Matrix34d> P;
    std::vector<Eigen::Vector2d> uv;
    for (const vision::Camera& cam : rig.cameras) {
      expectFinite(cam.P(), "P");
      const Eigen::Vector3d p_W = cam.X_WC() * Eigen::Vector3d(0.1, -0.1, 2.0);
      const Eigen::Vector3d h = cam.P() * p_W.homogeneous();
      P.push_back(cam.P());
      uv.emplace_back(h.x() / h.z(), h.y() / h.z());
      if (!uv.back().allFinite()) finding("a point in front of a parsed camera does not project");
    }
    if (P.size() >= 2) {
      if (auto p = vision::triangulate(P, uv); p && !p->allFinite()) {
        finding("triangulation of a parsed rig returned a non-finite point");
      }
    }
  });
}

void runClassifier(const std::string& bytes) {
  runDataParser("classifier.txt", "", [&] {
    const vision::BallClassifier c = vision::BallClassifier::fromText(bytes, "classifier.txt");
    if (!std::isfinite(c.bias())) finding("classifier bias not finite");
  });
}

void runModelHeader(const std::string& bytes) {
  runDataParser("m.model", "model file ", [&] {
    const nn::detail::ModelFile file = nn::detail::parseModelFile(bytes, "m.model", "tvae");
    for (const auto& [key, value] : file.fields) {
      try {
        (void)file.vector3(key);
      } catch (const std::runtime_error&) {
      }
      try {
        (void)file.integer(key);
      } catch (const std::runtime_error&) {
      }
    }
  });
}

void runTvae(const std::string& bytes) {
  runDataParser("m.model", "model file ", [&] { nn::TvaeForecaster::fromBytes(bytes, "m.model"); });
}

void runLstm(const std::string& bytes) {
  runDataParser("m.model", "model file ", [&] { nn::LstmForecaster::fromBytes(bytes, "m.model"); });
}

void runFlightCsv(const std::string& bytes) {
  runDataParser("flights.csv", "", [&] { experiments::parseFlightCsv(bytes, "flights.csv"); });
}

void runDemonstrations(const std::string& bytes) {
  runDataParser("demos.csv", "", [&] {
    const experiments::DemoSet set = experiments::parseDemonstrations(bytes, "demos.csv");
    for (const Demonstration& d : set.demos) expectFinite(d.t_s, "t");
  });
}

void runPrompModel(const std::string& bytes) {
  runDataParser("promp.json", "", [&] {
    const experiments::PrompModel m = experiments::parsePrompModel(bytes, "promp.json");
    const Gaussian g = m.promp->marginal(0.5);
    expectFinite(g.mean, "marginal mean");
    expectFinite(g.cov, "marginal covariance");
  });
}

// A fixed two-camera rig for the detections parser (the rig file has its own target).
const vision::CameraRig& detectionRig() {
  static const vision::CameraRig rig = vision::makeCeilingRing(
      2, Eigen::Vector3d::Zero(), 2.5, 3.0, {0, -1.3, 1.1},
      vision::Intrinsics::fromFovy(0.9, 640, 480));
  return rig;
}

void runDetections(const std::string& bytes) {
  runDataParser("obs.csv", "", [&] {
    experiments::parseDetections(bytes, "obs.csv", detectionRig());
  });
}

// A folder of this process's own under the temporary directory.
std::string scratchFolder(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                  ("ttlab_fuzz_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d.string();
}

// trajectories.csv of a recorded data set, from a folder of this process's own.
void runRecordedTrajectories(const std::string& bytes) {
  static const std::string dir = scratchFolder("dataset");
  const std::string path = dir + "/trajectories.csv";
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  runDataParser(path, "", [&] {
    std::vector<char> net_hit;
    for (const auto& flight : experiments::readRecordedFlights(dir, 0.0, &net_hit)) {
      for (const Eigen::Vector3d& p : flight) expectFinite(p, "recorded position");
    }
  });
}

// The files `ttlab slurm` merges from the shards of a recording: the input is split at lines
// "----" into shard 0's plan.json, metadata.json, launches.csv and trajectories.csv, then shard
// 1's. The plans are read or refused naming the folder; the merge (with the plans read, else a
// recording's) writes the data set, whose trajectories then read back, or refuses it naming the
// folder.
void runShardMerge(const std::string& bytes) {
  static const std::string dir = scratchFolder("merge");
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (parts.size() < 8) {
    const std::size_t cut = bytes.find("\n----\n", begin);
    const std::size_t length = cut == std::string::npos ? std::string::npos : cut - begin;
    parts.push_back(bytes.substr(begin, length));
    if (cut == std::string::npos) break;
    begin = cut + 6;
  }
  parts.resize(8);
  std::filesystem::remove_all(dir);
  const char* files[] = {"plan.json", "metadata.json", "launches.csv", "trajectories.csv"};
  for (int shard = 0; shard < 2; ++shard) {
    const std::string folder = dir + "/shards/" + experiments::shardFolderName({shard, 2});
    std::filesystem::create_directories(folder);
    for (int f = 0; f < 4; ++f) {
      std::ofstream(folder + "/" + files[f], std::ios::binary) << parts[4 * shard + f];
    }
  }
  std::vector<experiments::ShardPlan> plans(1);
  plans[0].kind = "record";
  plans[0].shard = {0, 2};
  runDataParser(dir, "cannot merge ", [&] {
    const std::vector<experiments::ShardPlan> read = experiments::readShardPlans(dir);
    if (read.size() != 2) finding("two shard folders read as " + std::to_string(read.size()));
    plans = read;
  });
  runDataParser(dir, "cannot merge ", [&] {
    experiments::mergeRecordedDataset(dir, plans);
    runDataParser(dir + "/trajectories.csv", "", [&] {
      std::vector<char> net_hit;
      for (const auto& flight : experiments::readRecordedFlights(dir, 0.0, &net_hit)) {
        for (const Eigen::Vector3d& p : flight) expectFinite(p, "merged position");
      }
    });
  });
}

void runCsv(const std::string& bytes) {
  runDataParser("data.csv", "", [&] {
    const experiments::CsvTable t = experiments::parseCsv(bytes, "data.csv");
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      for (int c = 0; c < static_cast<int>(t.header.size()); ++c) {
        try {
          (void)experiments::csvNumber(t, r, c);
        } catch (const std::runtime_error& e) {
          if (!startsWith(e.what(), "data.csv:")) finding(std::string("csvNumber: ") + e.what());
        }
      }
    }
  });
}

}  // namespace

const std::vector<FuzzTarget>& fuzzTargets() {
  static const std::vector<FuzzTarget> targets = {
      {"config", runConfig},
      {"render_config", runRenderConfig},
      {"set_override", runOverrides},
      {"rig_yaml", runRigYaml},
      {"classifier", runClassifier},
      {"model_header", runModelHeader},
      {"tvae_model", runTvae},
      {"lstm_model", runLstm},
      {"flight_csv", runFlightCsv},
      {"demonstrations", runDemonstrations},
      {"promp_model", runPrompModel},
      {"detections", runDetections},
      {"recorded_trajectories", runRecordedTrajectories},
      {"shard_merge", runShardMerge},
      {"csv", runCsv},
  };
  return targets;
}

const FuzzTarget& fuzzTarget(const std::string& name) {
  for (const FuzzTarget& t : fuzzTargets()) {
    if (name == t.name) return t;
  }
  std::fprintf(stderr, "no fuzz target '%s'\n", name.c_str());
  std::abort();
}

int runFuzzTarget(const std::string& name, const std::uint8_t* data, std::size_t size) {
  static const FuzzTarget& target = fuzzTarget(name);
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    target.run(bytes);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz target %s: %s\n", name.c_str(), e.what());
    std::abort();
  }
  return 0;
}

}  // namespace ttlab::fuzz
