#include "soilbin/io/table_schema.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace soilbin::io {
namespace {

constexpr char kTableSchema[] = R"({
  "fields": [
    {"name": "speed_mm_s", "type": "number", "title": "Speed", "unit": "mm/s",
     "constraints": {"required": true, "minimum": 0}},
    {"name": "depth_mm", "type": "integer", "constraints": {"required": true}},
    {"name": "draft_N_sd", "type": "number", "constraints": {"minimum": 0}}
  ],
  "primaryKey": ["speed_mm_s", "depth_mm"]
})";

TEST(TableSchemaTest, ParsesFieldsAndConstraints) {
  const auto s = ParseTableSchema(kTableSchema, "s.json");
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_EQ(s->fields.size(), 3u);
  EXPECT_EQ(s->fields[0].unit, "mm/s");
  EXPECT_EQ(s->fields[1].type, FieldType::kInteger);
  EXPECT_TRUE(s->fields[0].required);
  EXPECT_EQ(*s->fields[2].minimum, 0.0);
  EXPECT_EQ(s->primary_key.size(), 2u);
}

TEST(TableSchemaTest, ValidTablePasses) {
  const auto s = ParseTableSchema(kTableSchema, "s.json");
  const auto t =
      ParseCsv("speed_mm_s,depth_mm,draft_N_sd,extra\n350,100,3.8,x\n350,150,,y\n", "t.csv");
  ASSERT_TRUE(t.ok());
  SOILBIN_EXPECT_OK(ValidateTable(*t, *s));
}

TEST(TableSchemaTest, ReportsEveryProblemWithLineAndColumn) {
  const auto s = ParseTableSchema(kTableSchema, "s.json");
  const auto t = ParseCsv(
      "speed_mm_s,depth_mm,draft_N_sd\n"
      "fast,100,1\n"  // line 2: not a number
      "350,1.5,1\n"   // line 3: not an integer
      "350,100,-2\n"  // line 4: below minimum; repeats nothing yet
      ",150,1\n"      // line 5: required but empty
      "350,100,1\n",  // line 6: primary key repeats line 4
      "t.csv");
  ASSERT_TRUE(t.ok());
  const Status st = ValidateTable(*t, *s);
  ASSERT_FALSE(st.ok());
  const std::string& m = st.message();
  EXPECT_NE(m.find("t.csv:2:1 'speed_mm_s': found 'fast', expected a number"), std::string::npos)
      << m;
  EXPECT_NE(m.find("t.csv:3:2 'depth_mm': found '1.5', expected an integer"), std::string::npos)
      << m;
  EXPECT_NE(m.find("t.csv:4:3 'draft_N_sd': found -2, expected at least 0"), std::string::npos)
      << m;
  EXPECT_NE(m.find("t.csv:5:1 'speed_mm_s': empty, expected a value"), std::string::npos) << m;
  EXPECT_NE(m.find("t.csv:6: the primary key repeats line 4"), std::string::npos) << m;
}

TEST(TableSchemaTest, MissingColumnAndExactMatch) {
  auto s =
      ParseTableSchema(R"({"fields":[{"name":"a"},{"name":"b"}],"fieldsMatch":"exact"})", "e.json");
  ASSERT_TRUE(s.ok());
  const auto t = ParseCsv("b,a\n1,2\n", "t.csv");
  EXPECT_NE(ValidateTable(*t, *s).message().find("out of order"), std::string::npos);
  const auto u = ParseCsv("a,c\n1,2\n", "u.csv");
  const std::string m = ValidateTable(*u, *s).message();
  EXPECT_NE(m.find("missing column 'b'"), std::string::npos) << m;
  EXPECT_NE(m.find("column 'c' is not in schema"), std::string::npos) << m;
}

TEST(TableSchemaTest, BadSchemasAreRejectedWithThePath) {
  EXPECT_NE(ParseTableSchema("{", "x.json").status().message().find("not valid JSON"),
            std::string::npos);
  EXPECT_NE(ParseTableSchema(R"({"fields":[{"name":"a","type":"float"}]})", "x.json")
                .status()
                .message()
                .find("/fields/0/type"),
            std::string::npos);
  EXPECT_NE(ParseTableSchema(R"({"fields":[{"name":"a"}],"primaryKey":"b"})", "x.json")
                .status()
                .message()
                .find("not a declared field"),
            std::string::npos);
}

}  // namespace
}  // namespace soilbin::io
