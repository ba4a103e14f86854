// Internal to core/forecast/nn (included only by the .cc files that already pay for LibTorch
// headers): model-file bytes from a module's parameters, position normalisation and small tensor
// helpers. The file format itself is core/forecast/nn/model_file.h; a header whose config does not
// match the stored parameter shapes is a std::runtime_error naming the file and the parameter.
#pragma once

#include <torch/torch.h>

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/forecast/ball_forecaster.h"
#include "core/forecast/position_scaling.h"
#include "core/check.h"
#include "core/ball/trajectory_cleaning.h"
#include "core/forecast/nn/model_file.h"

namespace ttlab::nn::detail {

// The model file's bytes: `fields` in the header, `module`'s parameters as the payload.
inline std::string modelFileBytes(const std::string& kind, const HeaderFields& fields,
                                  const torch::nn::Module& module) {
  torch::serialize::OutputArchive archive;
  for (const auto& p : module.named_parameters()) archive.write(p.key(), p.value());
  std::ostringstream payload;
  archive.save_to(payload);
  return composeModelFile(kind, fields, payload.str());
}

// Copies the archived parameters into `module`, which was built from the header's config.
inline void loadParameters(const ModelFile& file, torch::nn::Module* module) {
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(file.payload.data(), file.payload.size());
  } catch (const c10::Error& e) {
    file.fail(std::string("cannot parse parameter archive: ") + e.what_without_backtrace());
  } catch (const std::exception& e) {
    file.fail(std::string("cannot parse parameter archive: ") + e.what());
  }
  torch::NoGradGuard no_grad;
  for (auto& p : module->named_parameters()) {
    torch::Tensor stored;
    try {
      archive.read(p.key(), stored);
    } catch (const c10::Error&) {
      file.fail("parameter '" + p.key() + "' is missing (model does not match its header)");
    }
    if (stored.sizes() != p.value().sizes()) {
      std::ostringstream msg;
      msg << "parameter '" << p.key() << "' has shape " << stored.sizes() << ", the header's "
          << "config needs " << p.value().sizes();
      file.fail(msg.str());
    }
    p.value().copy_(stored);
  }
}

// The networks' PositionScaling fitted to the training data (mean and standard deviation per
// axis), with the data's bounding box.
struct Normalizer : PositionScaling {
  Eigen::Vector3d lo = -Eigen::Vector3d::Ones();  // bounding box of the data, normalised
  Eigen::Vector3d hi = Eigen::Vector3d::Ones();

  static Normalizer fit(std::span<const SampledTrajectory> data) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
    Eigen::Vector3d lo_m = Eigen::Vector3d::Constant(1e300), hi_m = -lo_m;
    double n = 0;
    for (const auto& traj : data) {
      for (const auto& p : traj.p_WBall_m) {
        if (!p.allFinite()) continue;
        sum += p;
        sum2 += p.cwiseProduct(p);
        lo_m = lo_m.cwiseMin(p);
        hi_m = hi_m.cwiseMax(p);
        n += 1;
      }
    }
    if (n < 2) throw std::invalid_argument("Normalizer::fit: fewer than 2 valid positions");
    Normalizer z;
    z.offset_m = sum / n;
    const Eigen::Vector3d var = sum2 / n - z.offset_m.cwiseProduct(z.offset_m);
    // A flat axis (all data in one plane) would divide by zero: keep at least 1 cm of scale.
    z.scale_m = var.cwiseMax(0.0).cwiseSqrt().cwiseMax(0.01);
    z.lo = z.toNet(lo_m);
    z.hi = z.toNet(hi_m);
    return z;
  }

  void write(HeaderFields* fields) const {
    fields->emplace_back("norm_offset_m", headerVector3(offset_m));
    fields->emplace_back("norm_scale_m", headerVector3(scale_m));
    fields->emplace_back("norm_lo", headerVector3(lo));
    fields->emplace_back("norm_hi", headerVector3(hi));
  }
  static Normalizer read(const ModelFile& file) {
    Normalizer z;
    z.offset_m = file.vector3("norm_offset_m");
    z.scale_m = file.vector3("norm_scale_m");
    if ((z.scale_m.array() <= 0).any()) file.fail("norm_scale_m must be positive");
    z.lo = file.vector3("norm_lo");
    z.hi = file.vector3("norm_hi");
    return z;
  }
};

// Deep copy of a module's parameter values (for keeping the best epoch).
inline std::vector<torch::Tensor> snapshotParameters(const torch::nn::Module& module) {
  std::vector<torch::Tensor> out;
  for (const auto& p : module.parameters()) out.push_back(p.detach().clone());
  return out;
}
inline void restoreParameters(const std::vector<torch::Tensor>& values, torch::nn::Module* module) {
  torch::NoGradGuard no_grad;
  auto params = module->parameters();
  for (std::size_t i = 0; i < params.size(); ++i) params[i].copy_(values[i]);
}

// Standard normal draws from a seeded std generator into a float tensor.
inline torch::Tensor normalTensor(std::vector<std::int64_t> shape, std::mt19937_64& rng) {
  torch::Tensor t = torch::empty(shape, torch::kFloat32);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  float* data = t.data_ptr<float>();
  for (std::int64_t i = 0; i < t.numel(); ++i) data[i] = normal(rng);
  return t;
}

// The training trajectories cleaned as NnTrainOptions::clean_outliers_m says; empty when it is 0
// (train on `data` as it is). std::invalid_argument naming `where` if it is negative.
inline std::vector<SampledTrajectory> cleanedTrainingSet(std::span<const SampledTrajectory> data,
                                                         double clean_outliers_m,
                                                         const char* where) {
  TTLAB_CHECK(clean_outliers_m >= 0, where, "clean_outliers_m = ", clean_outliers_m,
              ", expected >= 0 (0 = off)");
  std::vector<SampledTrajectory> out;
  if (clean_outliers_m == 0.0) return out;
  TrajectoryCleaningOptions options;
  options.max_residual_m = clean_outliers_m;
  out.reserve(data.size());
  for (const SampledTrajectory& t : data) out.push_back(withoutOutliers(t, options));
  return out;
}

// Seeded split of [0, n) into (train, validation) index lists.
inline std::pair<std::vector<int>, std::vector<int>> splitIndices(int n, double validation_fraction,
                                                                  std::mt19937_64& rng) {
  std::vector<int> idx(n);
  for (int i = 0; i < n; ++i) idx[i] = i;
  std::shuffle(idx.begin(), idx.end(), rng);
  int n_val = static_cast<int>(std::lround(validation_fraction * n));
  if (validation_fraction > 0 && n_val == 0 && n >= 2) n_val = 1;
  std::vector<int> val(idx.begin(), idx.begin() + n_val);
  std::vector<int> train(idx.begin() + n_val, idx.end());
  return {train, val};
}

}  // namespace ttlab::nn::detail
