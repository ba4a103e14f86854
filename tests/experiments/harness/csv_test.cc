// Tests for experiments/harness/csv.h.
#include <gtest/gtest.h>

#include <cmath>

#include "experiments/harness/csv.h"

namespace ttlab::experiments {
namespace {

TEST(CsvTest, QuotesAndParsesBack) {
  CsvWriter w;
  w.header({"a", "b"});
  w.row({"x,y", "say \"hi\"\nbye"});
  const CsvTable t = parseCsv(w.str(), "t.csv");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][0], "x,y");
  EXPECT_EQ(t.rows[0][1], "say \"hi\"\nbye");
  EXPECT_EQ(t.column("b"), 1);
  EXPECT_EQ(t.column("c"), -1);
}

TEST(CsvTest, NumbersRoundTripExactly) {
  EXPECT_EQ(formatNumber(0.1), "0.1");
  EXPECT_EQ(formatNumber(std::nan("")), "");
  const double x = 1.0 / 3.0;
  EXPECT_EQ(std::stod(formatNumber(x)), x);
}

TEST(CsvTest, ErrorsNameLineAndColumn) {
  const std::string text = "demo,t,q1\n0,0.0,1\n0,0.1\n";
  try {
    parseCsv(text, "d.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "d.csv:3: expected 3 fields, got 2");
  }
  const CsvTable t = parseCsv("demo,t\n0,abc\n\n", "d.csv");
  try {
    csvNumber(t, 0, 1);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "d.csv:2:2: column 't': expected a number, got \"abc\"");
  }
}

}  // namespace
}  // namespace ttlab::experiments
