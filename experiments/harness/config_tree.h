// A parsed YAML document that remembers where each value came from, so every config error can
// name file, line, column and key: "configs/x.yaml:12:5: params.noise_px: expected ...".
//
// ConfigValue is a plain tree (null, scalar, sequence or map with keys in file order). It is built
// from yaml-cpp once and then copied, merged and overridden freely; yaml-cpp's reference-semantics
// nodes are never shared. Each value records the keys that were read from it, which is how
// unknown keys are detected after a runner has read its parameters.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ttlab::experiments {

// Where a value was written: a file position (1-based) or a command-line override.
struct Location {
  std::string source;  // file path, or "--set key=value"
  int line = 0;        // 1-based; 0 when the source has no lines
  int column = 0;

  std::string str() const;
};

// A config mistake. what() is "<location>: <key path>: <message>"; exit code 2 in the CLI.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const Location& where, std::string_view key_path, std::string_view message);
  const Location& where() const { return where_; }
  void setLocation(Location where) { where_ = std::move(where); }

 private:
  Location where_;
};

// A key that no reader asked for, found by ConfigValue::unreadKeys. It owns everything an
// "unknown key" error needs, so reporting never looks the key up again: a key may itself contain
// dots ("a.b: 1"), which a dotted-path lookup would misread.
struct UnreadKey {
  std::string path;                // relative to the node searched, parts joined by "."
  Location where;                  // where the key itself was written
  std::vector<std::string> known;  // keys its map was asked for, in the order first asked
};

class ConfigValue {
 public:
  enum class Kind { kNull, kScalar, kSequence, kMap };

  ConfigValue() = default;
  static ConfigValue scalar(std::string text, Location where, bool quoted = false);
  static ConfigValue sequence(Location where);
  static ConfigValue map(Location where);

  Kind kind() const { return kind_; }
  bool isNull() const { return kind_ == Kind::kNull; }
  bool isScalar() const { return kind_ == Kind::kScalar; }
  bool isSequence() const { return kind_ == Kind::kSequence; }
  bool isMap() const { return kind_ == Kind::kMap; }

  const Location& where() const { return where_; }
  void setLocation(Location where) { where_ = std::move(where); }
  // The scalar's text as written (for errors and CSV columns). Empty for non-scalars.
  const std::string& text() const { return text_; }
  // True if the scalar was quoted in YAML ("4" is a string, 4 a number).
  bool quoted() const { return quoted_; }

  // Sequence access.
  const std::vector<ConfigValue>& items() const { return items_; }
  std::vector<ConfigValue>& items() { return items_; }
  void append(ConfigValue value) { items_.push_back(std::move(value)); }

  // Map access, keys in insertion order.
  const std::vector<std::pair<std::string, ConfigValue>>& entries() const { return entries_; }
  const ConfigValue* find(std::string_view key) const;
  ConfigValue* find(std::string_view key);
  // Inserts or replaces `key`; the key keeps its first position. `key_where` is where the key
  // itself was written (defaults to the value's location).
  void set(const std::string& key, ConfigValue value,
           std::optional<Location> key_where = std::nullopt);
  bool erase(std::string_view key);
  // Location of the key itself (for "unknown key" errors); the value's location if unknown.
  Location keyLocation(std::string_view key) const;

  // Read-tracking for strict validation (see unreadKeys).
  void markRead(std::string_view key) const;
  bool wasRead(std::string_view key) const;
  // Keys asked for (present or not), in the order first asked.
  const std::vector<std::string>& readKeys() const { return read_; }
  // Keys of this map never read, recursing into maps that were read from, in file order.
  std::vector<UnreadKey> unreadKeys() const;
  void clearReadMarks() const;

  // Follows a dotted path ("params.gun.speed"); nullptr if any part is missing.
  const ConfigValue* at(std::string_view dotted_path) const;
  // Sets a dotted path, creating maps on the way; throws ConfigError if a part is not a map.
  void setPath(std::string_view dotted_path, ConfigValue value, const Location& where);

  // YAML text of this value (block style), for the resolved config.yaml of a run.
  std::string toYaml() const;
  // Compact one-line form ("4", "[1, 2]", "{a: 1}") for CSV cells and labels.
  std::string toFlowString() const;

 private:
  Kind kind_ = Kind::kNull;
  Location where_;
  std::string text_;
  bool quoted_ = false;
  std::vector<ConfigValue> items_;
  std::vector<std::pair<std::string, ConfigValue>> entries_;
  std::vector<Location> key_locations_;
  mutable std::vector<std::string> read_;
};

// Parses YAML text; `source` names it in locations. Throws ConfigError on YAML syntax errors.
ConfigValue parseYaml(const std::string& text, const std::string& source);
// Reads and parses a file; a missing file is a ConfigError naming the path.
ConfigValue loadYamlFile(const std::string& path);

}  // namespace ttlab::experiments
