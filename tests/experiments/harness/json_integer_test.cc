// Tests for experiments/harness/json_integer.h: the integers of the JSON files we read back.
#include "experiments/harness/json_integer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace ttlab::experiments {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

TEST(JsonIntegerTest, ReadsIntegersInRangeWhateverTheirJsonKind) {
  EXPECT_EQ(jsonInteger(json::parse("7"), 0, 10, "n"), 7);          // parsed: unsigned
  EXPECT_EQ(jsonInteger(json(-3), -5, 10, "n"), -3);                // built: signed
  EXPECT_EQ(jsonInteger(json::parse("0"), 0, 0, "n"), 0);
  EXPECT_EQ(jsonUnsigned(json::parse("18446744073709551615"), "seed"), UINT64_MAX);
  EXPECT_EQ(jsonUnsigned(json(5), "seed"), 5u);
}

// The inputs whose get<int>() was undefined behaviour (a float-to-int overflow the fuzzer found in
// a shard plan) and the other ways a number can be wrong: each is refused naming the field.
TEST(JsonIntegerTest, RefusesFloatsOutOfRangeAndNonNumbersNamingTheField) {
  for (const char* text : {"11111111111111111111111", "1.5", "1e300", "\"2\"", "null", "[1]",
                           "true", "-1", "11", "18446744073709551615"}) {
    try {
      jsonInteger(json::parse(text), 0, 10, "plan.json: shards");
      ADD_FAILURE() << text << " was read as an integer in [0, 10]";
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr("plan.json: shards: expected an integer in [0, 10], got"))
          << text;
    }
  }
  for (const char* text : {"-1", "2.0", "1e20", "\"7\""}) {
    EXPECT_THROW(jsonUnsigned(json::parse(text), "seed"), std::runtime_error) << text;
  }
}

}  // namespace
}  // namespace ttlab::experiments
