#include "experiments/harness/config_tree.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace ttlab::experiments {

std::string Location::str() const {
  if (line <= 0) return source;
  return source + ":" + std::to_string(line) + ":" + std::to_string(column);
}

namespace {
std::string formatConfigError(const Location& where, std::string_view key_path,
                              std::string_view message) {
  std::string out = where.str();
  if (!key_path.empty()) {
    out += ": ";
    out += key_path;
  }
  out += ": ";
  out += message;
  return out;
}
}  // namespace

ConfigError::ConfigError(const Location& where, std::string_view key_path,
                         std::string_view message)
    : std::runtime_error(formatConfigError(where, key_path, message)), where_(where) {}

ConfigValue ConfigValue::scalar(std::string text, Location where, bool quoted) {
  ConfigValue v;
  v.kind_ = Kind::kScalar;
  v.text_ = std::move(text);
  v.where_ = std::move(where);
  v.quoted_ = quoted;
  return v;
}

ConfigValue ConfigValue::sequence(Location where) {
  ConfigValue v;
  v.kind_ = Kind::kSequence;
  v.where_ = std::move(where);
  return v;
}

ConfigValue ConfigValue::map(Location where) {
  ConfigValue v;
  v.kind_ = Kind::kMap;
  v.where_ = std::move(where);
  return v;
}

const ConfigValue* ConfigValue::find(std::string_view key) const {
  for (const auto& [k, v] : entries_) {
    if (k == key) return &v;
  }
  return nullptr;
}

ConfigValue* ConfigValue::find(std::string_view key) {
  for (auto& [k, v] : entries_) {
    if (k == key) return &v;
  }
  return nullptr;
}

void ConfigValue::set(const std::string& key, ConfigValue value,
                      std::optional<Location> key_where) {
  if (kind_ != Kind::kMap) {
    Location where = where_;
    *this = map(where);
  }
  if (ConfigValue* existing = find(key)) {
    *existing = std::move(value);
    return;
  }
  key_locations_.push_back(key_where ? *key_where : value.where());
  entries_.emplace_back(key, std::move(value));
}

bool ConfigValue::erase(std::string_view key) {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].first == key) {
      entries_.erase(entries_.begin() + static_cast<std::ptrdiff_t>(i));
      key_locations_.erase(key_locations_.begin() + static_cast<std::ptrdiff_t>(i));
      return true;
    }
  }
  return false;
}

Location ConfigValue::keyLocation(std::string_view key) const {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].first == key) return key_locations_[i];
  }
  return where_;
}

void ConfigValue::markRead(std::string_view key) const {
  if (!wasRead(key)) read_.emplace_back(key);
}

bool ConfigValue::wasRead(std::string_view key) const {
  return std::find(read_.begin(), read_.end(), key) != read_.end();
}

std::vector<UnreadKey> ConfigValue::unreadKeys() const {
  std::vector<UnreadKey> out;
  if (kind_ != Kind::kMap) return out;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const auto& [k, v] = entries_[i];
    if (!wasRead(k)) {
      out.push_back(UnreadKey{k, key_locations_[i], read_});
    } else if (v.isMap() && !v.read_.empty()) {
      for (UnreadKey& sub : v.unreadKeys()) {
        sub.path = k + "." + sub.path;
        out.push_back(std::move(sub));
      }
    }
  }
  return out;
}

void ConfigValue::clearReadMarks() const {
  read_.clear();
  for (const auto& [k, v] : entries_) v.clearReadMarks();
  for (const auto& item : items_) item.clearReadMarks();
}

const ConfigValue* ConfigValue::at(std::string_view dotted_path) const {
  const ConfigValue* node = this;
  std::size_t start = 0;
  while (node != nullptr) {
    std::size_t dot = dotted_path.find('.', start);
    std::string_view part = dotted_path.substr(start, dot - start);
    if (!node->isMap()) return nullptr;
    node = node->find(part);
    if (dot == std::string_view::npos) return node;
    start = dot + 1;
  }
  return nullptr;
}

void ConfigValue::setPath(std::string_view dotted_path, ConfigValue value, const Location& where) {
  ConfigValue* node = this;
  std::size_t start = 0;
  while (true) {
    std::size_t dot = dotted_path.find('.', start);
    std::string part(dotted_path.substr(start, dot - start));
    if (part.empty()) {
      throw ConfigError(where, dotted_path, "expected a key path like params.noise_px");
    }
    if (!node->isMap()) {
      if (!node->isNull()) {
        throw ConfigError(where, dotted_path.substr(0, start == 0 ? 0 : start - 1),
                          "cannot set a key below a value that is not a map");
      }
      *node = map(where);
    }
    if (dot == std::string_view::npos) {
      node->set(part, std::move(value));
      return;
    }
    ConfigValue* child = node->find(part);
    if (child == nullptr) {
      node->set(part, map(where));
      child = node->find(part);
    }
    node = child;
    start = dot + 1;
  }
}

namespace {

void emit(YAML::Emitter& out, const ConfigValue& v) {
  switch (v.kind()) {
    case ConfigValue::Kind::kNull:
      out << YAML::Null;
      break;
    case ConfigValue::Kind::kScalar:
      if (v.quoted()) {
        out << YAML::DoubleQuoted << v.text();
      } else {
        out << v.text();
      }
      break;
    case ConfigValue::Kind::kSequence: {
      bool flat = std::all_of(v.items().begin(), v.items().end(),
                              [](const ConfigValue& item) { return item.isScalar(); });
      if (flat) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const auto& item : v.items()) emit(out, item);
      out << YAML::EndSeq;
      break;
    }
    case ConfigValue::Kind::kMap:
      out << YAML::BeginMap;
      for (const auto& [k, child] : v.entries()) {
        out << YAML::Key << k << YAML::Value;
        emit(out, child);
      }
      out << YAML::EndMap;
      break;
  }
}

ConfigValue convert(const YAML::Node& node, const std::string& source) {
  const YAML::Mark mark = node.Mark();
  Location where{source, mark.line + 1, mark.column + 1};
  if (mark.line < 0) where = Location{source, 0, 0};
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null: {
      ConfigValue null_value;
      null_value.setLocation(where);
      return null_value;
    }
    case YAML::NodeType::Scalar:
      return ConfigValue::scalar(node.Scalar(), where, node.Tag() == "!");
    case YAML::NodeType::Sequence: {
      ConfigValue seq = ConfigValue::sequence(where);
      for (const auto& item : node) seq.append(convert(item, source));
      return seq;
    }
    case YAML::NodeType::Map: {
      ConfigValue map = ConfigValue::map(where);
      for (const auto& kv : node) {
        const YAML::Mark key_mark = kv.first.Mark();
        Location key_where{source, key_mark.line + 1, key_mark.column + 1};
        if (!kv.first.IsScalar()) {
          throw ConfigError(key_where, "", "expected a plain key");
        }
        const std::string key = kv.first.Scalar();
        if (map.find(key) != nullptr) {
          throw ConfigError(key_where, key, "duplicate key");
        }
        map.set(key, convert(kv.second, source), key_where);
      }
      return map;
    }
  }
  return ConfigValue();
}

}  // namespace

std::string ConfigValue::toYaml() const {
  YAML::Emitter out;
  emit(out, *this);
  return std::string(out.c_str()) + "\n";
}

std::string ConfigValue::toFlowString() const {
  if (isScalar()) return text_;
  if (isNull()) return "";
  YAML::Emitter out;
  out << YAML::Flow;
  emit(out, *this);
  return out.c_str();
}

ConfigValue parseYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    Location where{source, e.mark.line + 1, e.mark.column + 1};
    if (e.mark.line < 0) where = Location{source, 0, 0};
    throw ConfigError(where, "", "invalid YAML: " + e.msg);
  }
  return convert(root, source);
}

ConfigValue loadYamlFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(Location{path, 0, 0}, "", "cannot read config file");
  std::ostringstream text;
  text << in.rdbuf();
  return parseYaml(text.str(), path);
}

}  // namespace ttlab::experiments
