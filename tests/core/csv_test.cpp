#include "core/csv.h"

#include <gtest/gtest.h>

namespace vpsim {
namespace {

TEST(CsvTest, QuotesOnlyCellsThatNeedIt) {
  EXPECT_EQ(CsvCell("timing.frame_cycles"), "timing.frame_cycles");
  EXPECT_EQ(CsvCell(""), "");
  EXPECT_EQ(CsvCell("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvCell("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvCell("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvCell("cr\r"), "\"cr\r\"");
}

TEST(CsvTest, JoinsCellsWithoutALineEnd) {
  EXPECT_EQ(CsvLine({}), "");
  EXPECT_EQ(CsvLine({"point", "x,y", ""}), "point,\"x,y\",");
}

}  // namespace
}  // namespace vpsim
