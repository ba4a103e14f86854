// Helpers shared by the experiments tests: temporary folders, whole-file reads, running the CLI
// and reading result columns.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "experiments/harness/harness.h"

namespace ttlab::experiments::testing {

// A fresh folder under the system temp dir, removed when the object goes out of scope.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("ttlab_test_" + std::to_string(::getpid()) + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string str() const { return path_.string(); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Runs configs/<name> of the source tree into `dir` with `overrides`.
inline RunSummary runSourceConfig(const std::string& name, const TempDir& dir,
                                  std::vector<std::string> overrides, int jobs = 2) {
  RunOptions options;
  options.config_path = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/" + name;
  options.out_dir = dir.str();
  options.overrides = std::move(overrides);
  options.jobs = jobs;
  options.progress = false;
  return runExperimentConfig(options);
}

// What a `ttlab` command printed and its exit code.
struct CommandResult {
  int code;
  std::string output;
};

// Runs the built `ttlab` binary (TTLAB_BIN) with `args`; stderr is merged into the output unless
// `with_stderr` is false.
inline CommandResult runTtlab(const std::string& args, bool with_stderr = true) {
  const std::string cmd =
      std::string(TTLAB_BIN) + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  std::string output;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return {-1, "cannot start " + cmd};
  char buffer[4096];
  while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) output += buffer;
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

// The value of a result column: numbers as they are, text columns parsed as numbers. A missing
// column is a test failure (and NaN, so that no comparison with it passes).
inline double columnNumber(const ResultRow& row, const std::string& name) {
  for (const auto& [key, value] : row.columns) {
    if (key != name) continue;
    if (const auto* d = std::get_if<double>(&value)) return *d;
    return std::stod(std::get<std::string>(value));
  }
  ADD_FAILURE() << "no column " << name;
  return std::nan("");
}

// A result column as text: text columns as they are, numbers printed. Missing: a test failure.
inline std::string columnText(const ResultRow& row, const std::string& name) {
  for (const auto& [key, value] : row.columns) {
    if (key != name) continue;
    if (const auto* s = std::get_if<std::string>(&value)) return *s;
    return std::to_string(std::get<double>(value));
  }
  ADD_FAILURE() << "no column " << name;
  return "";
}

}  // namespace ttlab::experiments::testing
