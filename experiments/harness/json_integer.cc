#include "experiments/harness/json_integer.h"

#include <stdexcept>

namespace ttlab::experiments {

namespace {

[[noreturn]] void refuse(const nlohmann::json& j, const std::string& expected,
                         const std::string& what) {
  throw std::runtime_error(what + ": expected " + expected + ", got " + j.dump().substr(0, 40));
}

}  // namespace

std::int64_t jsonInteger(const nlohmann::json& j, std::int64_t lo, std::int64_t hi,
                         const std::string& what) {
  const std::string expected =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (j.is_number_unsigned()) {
    const std::uint64_t u = j.get<std::uint64_t>();
    if (hi < 0 || u > static_cast<std::uint64_t>(hi) || static_cast<std::int64_t>(u) < lo) {
      refuse(j, expected, what);
    }
    return static_cast<std::int64_t>(u);
  }
  if (!j.is_number_integer()) refuse(j, expected, what);
  const std::int64_t v = j.get<std::int64_t>();
  if (v < lo || v > hi) refuse(j, expected, what);
  return v;
}

std::uint64_t jsonUnsigned(const nlohmann::json& j, const std::string& what) {
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  if (!j.is_number_integer() || j.get<std::int64_t>() < 0) {
    refuse(j, "an unsigned 64-bit integer", what);
  }
  return static_cast<std::uint64_t>(j.get<std::int64_t>());
}

}  // namespace ttlab::experiments
