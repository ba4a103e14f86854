// The neural forecasters' model-file format, as bytes (core does no file I/O: callers read and
// write files through experiments/harness/atomic_file.h). No LibTorch here, so the format's
// parser builds and fuzzes without it.
//
//   ttlab-nn-model 1
//   kind <tvae|lstm>
//   <key> <value>            one line per config field, written and read by the model
//   payload <bytes> <fnv1a64 hex>
//   <payload bytes>          LibTorch's archive of the parameters
//
// Invariants of a parsed ModelFile: the magic and kind matched, the payload has exactly the
// declared size and checksum, header keys are unique. Every problem is a std::runtime_error
// "model file <source>: <what is wrong>".
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace ttlab::nn::detail {

std::uint64_t fnv1a64(const std::string& bytes);

using HeaderFields = std::vector<std::pair<std::string, std::string>>;

// Header values that read back exactly: 17 significant digits; vectors as "x,y,z".
std::string headerNumber(double v);
std::string headerVector3(const Eigen::Vector3d& v);

// The whole file: header lines, then `payload`.
std::string composeModelFile(const std::string& kind, const HeaderFields& fields,
                             const std::string& payload);

struct ModelFile {
  std::string source;  // names the file in errors
  std::map<std::string, std::string> fields;
  std::string payload;

  [[noreturn]] void fail(const std::string& what) const;
  const std::string& field(const std::string& key) const;
  // A finite number.
  double number(const std::string& key) const;
  // An integer in [min, max].
  int integer(const std::string& key, int min = -1000000000, int max = 1000000000) const;
  // A headerVector3 field: three finite comma-separated numbers.
  Eigen::Vector3d vector3(const std::string& key) const;
};

ModelFile parseModelFile(const std::string& bytes, const std::string& source,
                         const std::string& expected_kind);

}  // namespace ttlab::nn::detail
