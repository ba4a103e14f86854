#include "experiments/harness/params.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace ttlab::experiments {

namespace {

std::string quoteForError(const ConfigValue& v) {
  switch (v.kind()) {
    case ConfigValue::Kind::kNull:
      return "nothing";
    case ConfigValue::Kind::kScalar:
      return "\"" + v.text() + "\"";
    case ConfigValue::Kind::kSequence:
      return "a list";
    case ConfigValue::Kind::kMap:
      return "a map";
  }
  return "?";
}

std::string formatBound(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.15g", x);
  return buffer;
}

std::string rangeText(const char* what, double min, double max) {
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  std::string out = what;
  if (has_min && has_max) {
    out += " in [" + formatBound(min) + ", " + formatBound(max) + "]";
  } else if (has_min) {
    out += " >= " + formatBound(min);
  } else if (has_max) {
    out += " <= " + formatBound(max);
  }
  return out;
}

}  // namespace

bool parseNumber(const std::string& text, double* out) {
  if (text.empty()) return false;
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (end != begin + text.size() || errno == ERANGE || !std::isfinite(value)) return false;
  // strtod accepts hex floats and leading blanks; configs should not.
  if (text.find_first_of("xX \t") != std::string::npos) return false;
  *out = value;
  return true;
}

Params::Params(const ConfigValue& node, std::string path) : node_(&node), path_(std::move(path)) {}

std::string Params::keyPath(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  return path_ + "." + std::string(key);
}

const ConfigValue* Params::lookup(std::string_view key) const {
  if (!node_->isMap()) return nullptr;
  const ConfigValue* v = node_->find(key);
  node_->markRead(key);
  if (v != nullptr && v->isNull()) return nullptr;
  return v;
}

bool Params::has(std::string_view key) const {
  if (!node_->isMap()) return false;
  const ConfigValue* v = node_->find(key);
  return v != nullptr && !v->isNull();
}

void Params::fail(std::string_view key, std::string_view message) const {
  const ConfigValue* v = node_->isMap() ? node_->find(key) : nullptr;
  const Location where = v != nullptr && !v->where().source.empty() ? v->where() : node_->where();
  throw ConfigError(where, keyPath(key), message);
}

double Params::number(std::string_view key, std::optional<double> fallback, double min,
                      double max) const {
  const ConfigValue* v = lookup(key);
  const std::string expected = rangeText("expected a number", min, max);
  if (v == nullptr) {
    if (!fallback) fail(key, "missing required key (" + expected + ")");
    return *fallback;
  }
  double value = 0.0;
  if (!v->isScalar() || v->quoted() || !parseNumber(v->text(), &value) || value < min ||
      value > max) {
    fail(key, expected + ", got " + quoteForError(*v));
  }
  return value;
}

std::int64_t Params::integer(std::string_view key, std::optional<std::int64_t> fallback,
                             std::int64_t min, std::int64_t max) const {
  const ConfigValue* v = lookup(key);
  const double dmin = min == std::numeric_limits<std::int64_t>::min()
                          ? -std::numeric_limits<double>::infinity()
                          : static_cast<double>(min);
  const double dmax = max == std::numeric_limits<std::int64_t>::max()
                          ? std::numeric_limits<double>::infinity()
                          : static_cast<double>(max);
  const std::string expected = rangeText("expected an integer", dmin, dmax);
  if (v == nullptr) {
    if (!fallback) fail(key, "missing required key (" + expected + ")");
    return *fallback;
  }
  if (!v->isScalar() || v->quoted() || v->text().empty()) {
    fail(key, expected + ", got " + quoteForError(*v));
  }
  const std::string& text = v->text();
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (end != text.c_str() + text.size() || errno == ERANGE || value < min || value > max ||
      text.find_first_of(" \t") != std::string::npos) {
    fail(key, expected + ", got " + quoteForError(*v));
  }
  return value;
}

bool Params::boolean(std::string_view key, std::optional<bool> fallback) const {
  const ConfigValue* v = lookup(key);
  if (v == nullptr) {
    if (!fallback) fail(key, "missing required key (expected true or false)");
    return *fallback;
  }
  if (v->isScalar() && !v->quoted()) {
    const std::string& t = v->text();
    if (t == "true" || t == "True" || t == "yes") return true;
    if (t == "false" || t == "False" || t == "no") return false;
  }
  fail(key, "expected true or false, got " + quoteForError(*v));
}

std::string Params::string(std::string_view key, std::optional<std::string> fallback) const {
  const ConfigValue* v = lookup(key);
  if (v == nullptr) {
    if (!fallback) fail(key, "missing required key (expected a string)");
    return *fallback;
  }
  if (!v->isScalar()) fail(key, "expected a string, got " + quoteForError(*v));
  return v->text();
}

std::string Params::choice(std::string_view key, const std::vector<std::string>& options,
                           std::optional<std::string> fallback) const {
  std::string list;
  for (std::size_t i = 0; i < options.size(); ++i) {
    if (i > 0) list += i + 1 == options.size() ? " or " : ", ";
    list += options[i];
  }
  const ConfigValue* v = lookup(key);
  if (v == nullptr) {
    if (!fallback) fail(key, "missing required key (expected one of " + list + ")");
    return *fallback;
  }
  if (v->isScalar()) {
    for (const std::string& option : options) {
      if (v->text() == option) return option;
    }
  }
  fail(key, "expected one of " + list + ", got " + quoteForError(*v));
}

std::vector<double> Params::numbers(std::string_view key,
                                    std::optional<std::vector<double>> fallback, double min,
                                    double max) const {
  const ConfigValue* v = lookup(key);
  const std::string expected = rangeText("expected a list of numbers", min, max);
  if (v == nullptr) {
    if (!fallback) fail(key, "missing required key (" + expected + ")");
    return *fallback;
  }
  std::vector<double> out;
  auto parseItem = [&](const ConfigValue& item) {
    double value = 0.0;
    if (!item.isScalar() || item.quoted() || !parseNumber(item.text(), &value) || value < min ||
        value > max) {
      const Location where = !item.where().source.empty() ? item.where() : v->where();
      throw ConfigError(where, keyPath(key), expected + ", got " + quoteForError(item));
    }
    out.push_back(value);
  };
  if (v->isScalar()) {
    parseItem(*v);
  } else if (v->isSequence()) {
    for (const ConfigValue& item : v->items()) parseItem(item);
  } else {
    fail(key, expected + ", got " + quoteForError(*v));
  }
  return out;
}

std::string Params::path(std::string_view key, std::optional<std::string> fallback) const {
  const ConfigValue* v = lookup(key);
  std::string text;
  Location where = node_->where();
  if (v == nullptr) {
    if (!fallback) fail(key, "missing required key (expected a file path)");
    text = *fallback;
  } else {
    if (!v->isScalar() || v->text().empty()) {
      fail(key, "expected a file path, got " + quoteForError(*v));
    }
    text = v->text();
    where = v->where();
  }
  std::filesystem::path p(text);
  if (p.is_relative() && where.line > 0) {
    p = std::filesystem::path(where.source).parent_path() / p;
  }
  return p.lexically_normal().string();
}

Params Params::section(std::string_view key) const {
  const ConfigValue* v = lookup(key);
  if (v == nullptr) {
    auto empty = std::make_shared<const ConfigValue>(ConfigValue::map(node_->where()));
    Params section(*empty, keyPath(key));
    section.owned_ = std::move(empty);
    return section;
  }
  if (!v->isMap()) fail(key, "expected a map, got " + quoteForError(*v));
  return Params(*v, keyPath(key));
}

const ConfigValue* Params::raw(std::string_view key) const { return lookup(key); }

void rejectUnreadKeys(const ConfigValue& node, const std::string& path) {
  const std::vector<UnreadKey> unread = node.unreadKeys();
  if (unread.empty()) return;
  const UnreadKey& first = unread.front();
  std::string known;
  for (const std::string& k : first.known) known += (known.empty() ? "" : ", ") + k;
  std::string message = "unknown key";
  if (!known.empty()) message += " (known here: " + known + ")";
  const std::string full = path.empty() ? first.path : path + "." + first.path;
  throw ConfigError(first.where, full, message);
}

}  // namespace ttlab::experiments
