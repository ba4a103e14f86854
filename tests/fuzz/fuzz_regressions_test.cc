// Replays every committed fuzz input through its entry function (tests/fuzz/fuzz_entries.h) in the
// ordinary build: tests/fuzz/regressions/<target>/ holds inputs that once crashed or were refused
// without a located message, tests/fuzz/corpus/<target>/ the seed and grown corpora. Each must
// parse or be refused with the located message; a crash fails the whole binary, which is the point.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/fuzz/fuzz_entries.h"

namespace ttlab::fuzz {
namespace {

namespace fs = std::filesystem;

int replay(const std::string& folder, const FuzzTarget& target) {
  if (!fs::is_directory(folder)) return 0;
  int count = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    try {
      target.run(bytes.str());
    } catch (const std::exception& e) {
      ADD_FAILURE() << entry.path().string() << ": " << e.what();
    }
    ++count;
  }
  return count;
}

class FuzzReplayTest : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzReplayTest, CommittedInputsParseOrGetTheLocatedMessage) {
  const FuzzTarget& target = fuzzTarget(GetParam());
  const std::string root = std::string(TTLAB_TEST_SOURCE_DIR) + "/tests/fuzz/";
  const int corpus = replay(root + "corpus/" + GetParam(), target);
  replay(root + "regressions/" + GetParam(), target);
  EXPECT_GT(corpus, 0) << "no seed corpus for " << GetParam();
}

std::vector<std::string> targetNames() {
  std::vector<std::string> names;
  for (const FuzzTarget& t : fuzzTargets()) names.push_back(t.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplayTest, ::testing::ValuesIn(targetNames()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace ttlab::fuzz
