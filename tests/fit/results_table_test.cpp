// Results tables: CSV parsing, quoting, and errors that name the file, the
// line and the column.
#include "fit/results_table.h"

#include <gtest/gtest.h>

namespace vpsim::fit {
namespace {

TEST(ResultsTableTest, ParsesQuotedCellsAndKeepsLines) {
  ResultsTable t;
  const Status s = ParseResultsCsv(
      "workload,chip,timing.frame_cycles\n\"a,b\",geforce2,12\n\nc,\"x\"\"y\","
      "1e3\n",
      "t.csv", &t);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(t.row_count(), 2u);
  EXPECT_EQ(t.Cell(0, 0), "a,b");
  EXPECT_EQ(t.Cell(1, 1), "x\"y");
  EXPECT_EQ(t.Line(1), 4u);
  std::vector<double> v;
  ASSERT_TRUE(t.Numbers("timing.frame_cycles", &v).ok());
  EXPECT_EQ(v, (std::vector<double>{12, 1000}));
  // Written and read back: the same cells.
  ResultsTable back;
  ASSERT_TRUE(ParseResultsCsv(ResultsCsvText(t), "back.csv", &back).ok());
  for (size_t r = 0; r < 2; ++r) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(back.Cell(r, c), t.Cell(r, c));
  }
}

TEST(ResultsTableTest, ErrorsNameFileLineAndColumn) {
  ResultsTable t;
  ASSERT_TRUE(ParseResultsCsv("a,b\n1,2\n3,x4\n", "r.csv", &t).ok());
  std::vector<double> v;
  Status s = t.Numbers("b", &v);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "r.csv:3: column b: 'x4' is not a number");
  s = t.Numbers("c", &v);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "r.csv: no column c");
  // Non-finite and partly numeric cells are not numbers either.
  for (const char* bad : {"nan", "inf", "1.5x", ""}) {
    ASSERT_TRUE(
        ParseResultsCsv(std::string("a,b\n") + bad + ",1\n", "r.csv", &t).ok());
    EXPECT_FALSE(t.Numbers("a", &v).ok()) << bad;
  }

  s = ParseResultsCsv("a,b\n1,2\n3\n", "r.csv", &t);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "r.csv:3: 1 cells, the header has 2");
  s = ParseResultsCsv("a,b\n1,\"2\n", "r.csv", &t);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "r.csv:2: unterminated quote");
  s = ParseResultsCsv("a,a\n", "r.csv", &t);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "r.csv:1: duplicate column a");
  s = ParseResultsCsv("\n\n", "r.csv", &t);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("expected a header"), std::string::npos);
  s = ReadResultsCsv("/nonexistent/results.csv", &t);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "/nonexistent/results.csv: cannot open");
}

}  // namespace
}  // namespace vpsim::fit
