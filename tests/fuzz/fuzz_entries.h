// Fuzz entry points: one function per kind of input a user hands ttlab. Each takes arbitrary
// bytes and returns normally when they parsed or were refused the way the CLI refuses bad input:
// a ConfigError located in the input ("<source>:<line>:<col>: <key>: ..." or the --set
// override), exit 2; or, for data files, a std::runtime_error whose message starts with the file's
// name, exit 1. Anything else (another exception type, a message that does not name the input, a
// NaN in a parsed result) throws FuzzFinding; crashes, hangs and sanitizer reports show up by
// themselves. The libFuzzer targets (tests/fuzz/<target>_fuzz.cc) turn a FuzzFinding into an
// abort; fuzz_regressions_test replays the committed corpora and regressions through the same
// functions in the ordinary build.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace ttlab::fuzz {

class FuzzFinding : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

struct FuzzTarget {
  const char* name;  // folder name under tests/fuzz/corpus and tests/fuzz/regressions
  void (*run)(const std::string& bytes);
};

// Every target, for the regression driver and the per-target libFuzzer mains.
const std::vector<FuzzTarget>& fuzzTargets();
const FuzzTarget& fuzzTarget(const std::string& name);

// Runs `name`'s entry on `data`, aborting (for libFuzzer) on a FuzzFinding or any escaped
// exception.
int runFuzzTarget(const std::string& name, const std::uint8_t* data, std::size_t size);

}  // namespace ttlab::fuzz
