// Integers read back from the JSON files the project writes and later reads again (shard plans,
// recording metadata, provenance, Slurm job lists). nlohmann's get<int>() of a floating-point or
// out-of-range number is undefined behaviour (a float-to-int conversion that overflows), and a
// damaged or hand-edited file can hold one, so every such read goes through these functions.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace ttlab::experiments {

// `j` as an integer in [lo, hi]. Throws std::runtime_error "<what>: expected an integer in
// [lo, hi], got <value>" for anything else (a float, a string, a number out of range).
std::int64_t jsonInteger(const nlohmann::json& j, std::int64_t lo, std::int64_t hi,
                         const std::string& what);

// `j` as an unsigned 64-bit integer (seeds). Throws std::runtime_error as jsonInteger does.
std::uint64_t jsonUnsigned(const nlohmann::json& j, const std::string& what);

}  // namespace ttlab::experiments
