// The results table (sweep/results_table.h): CSV quoting round trip, numeric
// access by column name, empty cells, malformed files, JSON nulls.
#include "sweep/results_table.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vpsim::sweep {
namespace {

TEST(ResultsTable, CsvRoundTripsQuotedCellsByteForByte) {
  ResultsTable t(
      {"point", "workload", "frame.frame_cycles", "cycle_model.bus_bursts"});
  t.AddRow({"0", "a,b \"c\".ply", "5961", ""});
  t.AddRow({"1", "plain", "1e+20", "7"});
  const std::string csv = t.ToCsv();
  EXPECT_EQ(csv,
            "point,workload,frame.frame_cycles,cycle_model.bus_bursts\n"
            "0,\"a,b \"\"c\"\".ply\",5961,\n"
            "1,plain,1e+20,7\n");
  ResultsTable back;
  ASSERT_TRUE(ParseResultsCsv(csv, "t.csv", &back).ok());
  EXPECT_EQ(back.ToCsv(), csv);
  EXPECT_EQ(back.Text(0, "workload"), "a,b \"c\".ply");
  EXPECT_EQ(back.Value(1, "frame.frame_cycles"), 1e20);
  double v = -1;
  EXPECT_FALSE(
      back.Number(0, "cycle_model.bus_bursts", &v));  // empty: no value
  EXPECT_EQ(v, -1);
  EXPECT_FALSE(back.Number(0, "no.such_column", &v));
  EXPECT_TRUE(std::isnan(back.Value(0, "cycle_model.bus_bursts")));
  EXPECT_EQ(back.Column("frame.frame_cycles"), 2);
  EXPECT_EQ(back.Column("nope"), -1);
}

TEST(ResultsTable, JsonWritesTextColumnsAsStringsAndEmptyAsNull) {
  ResultsTable t({"key", "lights", "x"});
  t.AddRow({"a/b", "2", ""});
  t.AddRow({"c", "", "nan"});
  EXPECT_EQ(t.ToJson({"key"}),
            "{\"columns\":[\"key\",\"lights\",\"x\"],\"rows\":[{\"key\":\"a/"
            "b\",\"lights\":2,"
            "\"x\":null},{\"key\":\"c\",\"lights\":null,\"x\":null}]}\n");
}

TEST(ResultsTable, MalformedCsvNamesTheLine) {
  ResultsTable t;
  Status s = ParseResultsCsv("a,b\n1,2\n3\n", "r.csv", &t);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "r.csv:3: 1 cells, the header has 2");
  s = ParseResultsCsv("a,b\n1,\"2\n", "r.csv", &t);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "r.csv:2: unterminated quoted cell");
  s = ParseResultsCsv("", "r.csv", &t);
  EXPECT_FALSE(s.ok());
  s = ReadResultsCsv("/nonexistent/results.csv", &t);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent/results.csv: cannot read"),
            std::string::npos);
}

}  // namespace
}  // namespace vpsim::sweep
