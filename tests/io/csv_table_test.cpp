#include "soilbin/io/csv_table.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace soilbin::io {
namespace {

TEST(CsvTableTest, ParsesQuotedFieldsCommentsAndCrlf) {
  const auto t = ParseCsv("# comment\r\na,b\r\n1,\"x, \"\"y\"\"\"\r\n\r\n2,z\r\n", "t.csv");
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  ASSERT_EQ(t->num_rows(), 2u);
  EXPECT_EQ(t->cell(0, 1), "x, \"y\"");
  EXPECT_EQ(t->line_of_row(0), 3);
  EXPECT_EQ(t->line_of_row(1), 5);
  EXPECT_DOUBLE_EQ(*t->Number(1, 0), 2.0);
}

TEST(CsvTableTest, NumberErrorNamesFileLineAndColumn) {
  const auto t = ParseCsv("a,b\n1,2\n3,abc\n", "runs.csv");
  ASSERT_TRUE(t.ok());
  const auto v = t->Number(1, 1);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.status().message(), "runs.csv:3:2 'b': expected a number, found 'abc'");
}

TEST(CsvTableTest, RaggedRowIsAnError) {
  const auto t = ParseCsv("a,b\n1,2\n3\n", "r.csv");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("r.csv:3: 1 fields, expected 2"), std::string::npos);
}

TEST(CsvTableTest, EmptyAndDuplicateHeaderAreErrors) {
  EXPECT_FALSE(ParseCsv("", "e.csv").ok());
  EXPECT_FALSE(ParseCsv("# only a comment\n", "e.csv").ok());
  const auto dup = ParseCsv("a,a\n1,2\n", "d.csv");
  ASSERT_FALSE(dup.ok());
  EXPECT_NE(dup.status().message().find("appears twice"), std::string::npos);
}

TEST(CsvTableTest, MissingColumnListsTheHeader) {
  const auto t = ParseCsv("speed_mm_s,depth_mm\n350,100\n", "x.csv");
  const auto c = t->ColumnIndex("draft");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("speed_mm_s, depth_mm"), std::string::npos);
}

TEST(CsvTableTest, UnclosedQuoteIsAnError) { EXPECT_FALSE(ParseCsv("a\n\"open\n", "q.csv").ok()); }

TEST(CsvTableTest, FormatRoundTrips) {
  const std::string text = FormatCsv({"a", "b"}, {{"1", "x,y"}, {"2", "say \"hi\""}});
  const auto t = ParseCsv(text, "rt.csv");
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->cell(0, 1), "x,y");
  EXPECT_EQ(t->cell(1, 1), "say \"hi\"");
}

}  // namespace
}  // namespace soilbin::io
