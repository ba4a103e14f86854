#include "core/forecast/nn/model_file.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace ttlab::nn::detail {

namespace {

// A header line quoted in an error, cut so that a binary blob does not flood the message.
std::string shown(const std::string& line) {
  return line.size() <= 80 ? line : line.substr(0, 80) + "...";
}

bool parseFinite(const std::string& text, double* out) {
  if (text.empty() || text.find_first_of(" \t") != std::string::npos) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

}  // namespace

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string headerNumber(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

std::string headerVector3(const Eigen::Vector3d& v) {
  return headerNumber(v.x()) + "," + headerNumber(v.y()) + "," + headerNumber(v.z());
}

std::string composeModelFile(const std::string& kind, const HeaderFields& fields,
                             const std::string& payload) {
  std::ostringstream out;
  out << "ttlab-nn-model 1\nkind " << kind << "\n";
  for (const auto& [k, v] : fields) out << k << " " << v << "\n";
  out << "payload " << payload.size() << " " << std::hex << fnv1a64(payload) << "\n";
  return out.str() + payload;
}

void ModelFile::fail(const std::string& what) const {
  throw std::runtime_error("model file " + source + ": " + what);
}

const std::string& ModelFile::field(const std::string& key) const {
  auto it = fields.find(key);
  if (it == fields.end()) fail("header lacks '" + key + "'");
  return it->second;
}

double ModelFile::number(const std::string& key) const {
  const std::string& text = field(key);
  double v = 0.0;
  if (!parseFinite(text, &v)) {
    fail("header field '" + key + "' is not a finite number: \"" + shown(text) + "\"");
  }
  return v;
}

int ModelFile::integer(const std::string& key, int min, int max) const {
  const double v = number(key);
  if (v != std::floor(v) || v < min || v > max) {
    fail("header field '" + key + "' is " + headerNumber(v) + ", expected an integer in [" +
         std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return static_cast<int>(v);
}

Eigen::Vector3d ModelFile::vector3(const std::string& key) const {
  const std::string& text = field(key);
  Eigen::Vector3d v;
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = i < 2 ? text.find(',', start) : text.size();
    if (comma == std::string::npos || !parseFinite(text.substr(start, comma - start), &v[i])) {
      fail("header field '" + key + "' is not three finite comma-separated numbers: \"" +
           shown(text) + "\"");
    }
    start = comma + 1;
  }
  return v;
}

ModelFile parseModelFile(const std::string& bytes, const std::string& source,
                         const std::string& expected_kind) {
  ModelFile m;
  m.source = source;
  std::size_t at = 0;
  // The next header line, without its newline; false at the end of the bytes.
  auto nextLine = [&](std::string* line) {
    if (at >= bytes.size()) return false;
    std::size_t end = bytes.find('\n', at);
    if (end == std::string::npos) end = bytes.size();
    *line = bytes.substr(at, end - at);
    at = end + 1;
    return true;
  };
  std::string line;
  if (!nextLine(&line) || line != "ttlab-nn-model 1") {
    m.fail("not a ttlab model file (first line is not \"ttlab-nn-model 1\")");
  }
  std::size_t payload_bytes = 0;
  std::uint64_t payload_hash = 0;
  bool have_payload = false;
  while (nextLine(&line)) {
    const auto space = line.find(' ');
    if (space == std::string::npos || space == 0) {
      m.fail("malformed header line \"" + shown(line) + "\"");
    }
    const std::string key = line.substr(0, space);
    const std::string value = line.substr(space + 1);
    if (key == "payload") {
      std::istringstream in(value);
      in >> payload_bytes >> std::hex >> payload_hash;
      if (!in || value.find('-') != std::string::npos) {
        m.fail("malformed payload line \"" + shown(line) + "\"");
      }
      have_payload = true;
      break;
    }
    if (!m.fields.emplace(key, value).second) m.fail("header repeats '" + shown(key) + "'");
  }
  if (!have_payload) m.fail("truncated header (no payload line)");
  const std::string& kind = m.field("kind");
  if (kind != expected_kind) {
    m.fail("holds a '" + shown(kind) + "' model, expected '" + expected_kind + "'");
  }
  m.payload = at < bytes.size() ? bytes.substr(at) : std::string();
  if (m.payload.size() != payload_bytes) {
    m.fail("payload has " + std::to_string(m.payload.size()) + " bytes, header says " +
           std::to_string(payload_bytes) + " (truncated or corrupt)");
  }
  if (fnv1a64(m.payload) != payload_hash) m.fail("payload checksum mismatch (corrupt file)");
  return m;
}

}  // namespace ttlab::nn::detail
