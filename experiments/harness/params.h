// Typed, validated access to a runner's `params:` map. Each getter checks type and range and
// throws ConfigError naming file:line:column, the full key path and the expected form, e.g.
//   configs/x.yaml:12:5: params.noise_px: expected a number >= 0, got "abc"
// Every key read is marked; after a runner's factory returns, the harness reports any key that
// was never read as unknown, with the list of keys the runner does know.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/harness/config_tree.h"

namespace ttlab::experiments {

class Params {
 public:
  // `node` must outlive this view. `path` is the key path of `node` ("params").
  Params(const ConfigValue& node, std::string path);

  bool has(std::string_view key) const;

  // A number in [min, max]. Without a default the key is required.
  double number(std::string_view key, std::optional<double> fallback = std::nullopt,
                double min = -std::numeric_limits<double>::infinity(),
                double max = std::numeric_limits<double>::infinity()) const;
  std::int64_t integer(std::string_view key, std::optional<std::int64_t> fallback = std::nullopt,
                       std::int64_t min = std::numeric_limits<std::int64_t>::min(),
                       std::int64_t max = std::numeric_limits<std::int64_t>::max()) const;
  bool boolean(std::string_view key, std::optional<bool> fallback = std::nullopt) const;
  std::string string(std::string_view key,
                     std::optional<std::string> fallback = std::nullopt) const;
  // One of `options`.
  std::string choice(std::string_view key, const std::vector<std::string>& options,
                     std::optional<std::string> fallback = std::nullopt) const;
  // A list of numbers, each in [min, max]; a single number is accepted as a list of one.
  std::vector<double> numbers(std::string_view key,
                              std::optional<std::vector<double>> fallback = std::nullopt,
                              double min = -std::numeric_limits<double>::infinity(),
                              double max = std::numeric_limits<double>::infinity()) const;
  // A path to a file; relative paths are resolved against the config file's folder.
  std::string path(std::string_view key, std::optional<std::string> fallback = std::nullopt) const;

  // A nested map. Missing → an empty section (so its getters fall back to their defaults).
  Params section(std::string_view key) const;
  // The raw value (marks the key read); nullptr if absent.
  const ConfigValue* raw(std::string_view key) const;

  // Throws a ConfigError located at `key`'s value (or this map) with `message`.
  [[noreturn]] void fail(std::string_view key, std::string_view message) const;

  const std::string& keyPath() const { return path_; }
  std::string keyPath(std::string_view key) const;

 private:
  const ConfigValue* lookup(std::string_view key) const;

  const ConfigValue* node_;
  std::string path_;
  std::shared_ptr<const ConfigValue> owned_;  // an empty section that exists only in this view
};

// Parses a scalar as a finite double; false if it is not one (so "abc", "nan", "" fail).
bool parseNumber(const std::string& text, double* out);

// Throws the "unknown key" error for the first unread key below `node` (path `path`).
void rejectUnreadKeys(const ConfigValue& node, const std::string& path);

}  // namespace ttlab::experiments
