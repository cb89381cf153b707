#include "soilbin/io/config_file.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "test_util.h"

namespace soilbin::io {
namespace {

using nlohmann::json;

constexpr char kSchema[] = R"({
  "type": "object", "additionalProperties": false, "required": ["name", "runs"],
  "properties": {
    "name": {"type": "string", "minLength": 1},
    "rate_hz": {"type": "number", "exclusiveMinimum": 0},
    "mode": {"enum": ["fast", "slow"]},
    "runs": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/run"}}
  },
  "$defs": {
    "run": {"type": "object", "additionalProperties": false, "required": ["depth_mm"],
            "properties": {"depth_mm": {"type": "number", "minimum": 0},
                           "replicate": {"type": "integer", "minimum": 1}}}
  }
})";

ValidateOptions Options() {
  ValidateOptions o;
  o.schema_name = "test.schema.json";
  return o;
}

TEST(ConfigFileTest, YamlScalarsFollowTheCoreSchema) {
  const auto doc = ParseConfigText(
      "a: 12\nb: -0x10\nc: 1.5e3\nd: .inf\ne: ~\nf: true\ng: '12'\nh: text\ni: 0o17\n", "x.yaml");
  ASSERT_TRUE(doc.ok()) << doc.status().ToString();
  const json& j = doc->root;
  EXPECT_TRUE(j["a"].is_number_integer());
  EXPECT_EQ(j["a"].get<int>(), 12);
  EXPECT_EQ(j["b"].get<int>(), -16);
  EXPECT_DOUBLE_EQ(j["c"].get<double>(), 1500.0);
  EXPECT_TRUE(std::isinf(j["d"].get<double>()));
  EXPECT_TRUE(j["e"].is_null());
  EXPECT_EQ(j["f"], true);
  EXPECT_EQ(j["g"], "12");  // Quoted: a string.
  EXPECT_EQ(j["h"], "text");
  EXPECT_EQ(j["i"].get<int>(), 15);
}

TEST(ConfigFileTest, PositionsOfValuesAndKeysInYamlAndJson) {
  const auto yaml = ParseConfigText("name: bin\nruns:\n  - depth_mm: 150\n", "x.yaml");
  ASSERT_TRUE(yaml.ok());
  EXPECT_EQ(yaml->Where("/runs/0/depth_mm"), "x.yaml:3:15");
  EXPECT_EQ(yaml->key_at.at("/runs/0/depth_mm").column, 5);
  // A pointer without a value of its own falls back to the nearest enclosing value.
  EXPECT_EQ(yaml->Where("/runs/0/replicate"), "x.yaml:3:5");
  const auto js = ParseConfigText("{\n  \"name\": \"bin\",\n  \"runs\": [{\"depth_mm\": 150}]\n}",
                                  "x.json", ConfigSyntax::kJson);
  ASSERT_TRUE(js.ok()) << js.status().ToString();
  EXPECT_EQ(js->Where("/name"), "x.json:2:11");
  EXPECT_EQ(js->Where("/runs/0/depth_mm"), "x.json:3:25");
  EXPECT_EQ(js->key_at.at("/runs/0/depth_mm").column, 13);
  EXPECT_EQ(js->Message("/runs/0/depth_mm", "too deep"), "x.json:3:25: runs[0].depth_mm: too deep");
}

TEST(ConfigFileTest, SyntaxErrorsNameLineAndColumn) {
  const auto yaml = ParseConfigText("name: [1, 2\nruns: 3\n", "bad.yaml");
  ASSERT_FALSE(yaml.ok());
  EXPECT_EQ(yaml.status().code(), StatusCode::kParseError);
  EXPECT_NE(yaml.status().message().find("bad.yaml:"), std::string::npos);
  EXPECT_NE(yaml.status().message().find("YAML syntax error"), std::string::npos);
  const auto js = ParseConfigText("{\n  \"a\": 1,\n  \"b\": ]\n}", "bad.json", ConfigSyntax::kJson);
  ASSERT_FALSE(js.ok());
  EXPECT_NE(js.status().message().find("bad.json:3:8: invalid JSON"), std::string::npos)
      << js.status().message();
  const auto dup = ParseConfigText("a: 1\nb: 2\na: 3\n", "dup.yaml");
  ASSERT_FALSE(dup.ok());
  EXPECT_NE(dup.status().message().find("dup.yaml:3:1: key 'a' repeats the one on line 1"),
            std::string::npos)
      << dup.status().message();
}

TEST(ConfigFileTest, ViolationsAreListedWithPositionPathAndExpectation) {
  const std::string text =
      "name: bin\n"
      "mode: medium\n"
      "runs:\n"
      "  - {depth_mm: 150, replicate: 1}\n"
      "  - {depth_mm: -200, replicat: 2}\n";
  const auto doc = LoadConfig(text, "s.yaml", kSchema, Options());
  ASSERT_FALSE(doc.ok());
  const std::string& m = doc.status().message();
  EXPECT_EQ(doc.status().code(), StatusCode::kParseError);
  EXPECT_NE(m.find("s.yaml: 3 schema violation(s) (test.schema.json):"), std::string::npos) << m;
  EXPECT_NE(m.find("s.yaml:2:7: mode: expected one of fast, slow, found \"medium\""),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("s.yaml:5:16: runs[1].depth_mm: expected a number ≥ 0, found -200"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("s.yaml:5:22: runs[1].replicat: unknown key 'replicat', expected one of: "
                   "depth_mm, replicate"),
            std::string::npos)
      << m;
  // Sorted by position: line 2 before line 5.
  EXPECT_LT(m.find("s.yaml:2:7"), m.find("s.yaml:5:16"));
}

TEST(ConfigFileTest, MissingKeysAndTheNumberListedAreOptions) {
  ValidateOptions o = Options();
  o.max_errors = 1;
  o.code = StatusCode::kInvalidArgument;
  const auto doc = LoadConfig("runs: []\nrate_hz: 0\n", "m.yaml", kSchema, o);
  ASSERT_FALSE(doc.ok());
  EXPECT_EQ(doc.status().code(), StatusCode::kInvalidArgument);
  const std::string& m = doc.status().message();
  EXPECT_NE(m.find("m.yaml:1:1: missing required key 'name'"), std::string::npos) << m;
  EXPECT_NE(m.find("... and 2 more"), std::string::npos) << m;
  ValidateOptions bad = Options();
  bad.max_errors = 0;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(LoadConfig("name: a\n", "m.yaml", kSchema, bad).status().code(),
            StatusCode::kInvalidArgument);
}

TEST(ConfigFileTest, AValidDocumentPassesAndJsonAndYamlAgree) {
  const auto yaml = LoadConfig("name: bin\nrate_hz: 100\nruns:\n  - depth_mm: 150\n", "a.yaml",
                               kSchema, Options());
  ASSERT_TRUE(yaml.ok()) << yaml.status().ToString();
  const auto js = LoadConfig(R"({"name": "bin", "rate_hz": 100, "runs": [{"depth_mm": 150}]})",
                             "a.json", kSchema, Options(), ConfigSyntax::kJson);
  ASSERT_TRUE(js.ok()) << js.status().ToString();
  EXPECT_EQ(yaml->root, js->root);
  EXPECT_EQ(ConfigSyntaxForPath("x/Channels.JSON"), ConfigSyntax::kJson);
  EXPECT_EQ(ConfigSyntaxForPath("x/bin.yaml"), ConfigSyntax::kYaml);
  EXPECT_EQ(*ConfigSyntaxFromString(ToString(ConfigSyntax::kJson)), ConfigSyntax::kJson);
  EXPECT_FALSE(ConfigSyntaxFromString("toml").ok());
}

TEST(ConfigFileTest, AnInvalidSchemaIsAnInternalError) {
  const auto doc = LoadConfig("a: 1\n", "a.yaml", "{not json", Options());
  ASSERT_FALSE(doc.ok());
  EXPECT_EQ(doc.status().code(), StatusCode::kInternal);
}

TEST(ConfigFileTest, KeyPathsOfPointers) {
  const json root = json::parse(R"({"runs": [{"a/b": 1}], "x": {"y": 2}})");
  EXPECT_EQ(KeyPathOfPointer(root, "/runs/0/a~1b"), "runs[0].a/b");
  EXPECT_EQ(KeyPathOfPointer(root, "/x/y"), "x.y");
  EXPECT_EQ(KeyPathOfPointer(root, ""), "");
  EXPECT_EQ(EscapePointerToken("a/b~c"), "a~1b~0c");
}

TEST(ConfigFileTest, ANumberPastTheDoubleRangeNamesItsLineAndColumn) {
  // nlohmann reports 1e999 as out_of_range.406 with no position: the loader locates the token.
  const auto js = ParseConfigText("{\n  \"name\": \"bin\",\n  \"rate_hz\": 1e999\n}", "big.json",
                                  ConfigSyntax::kJson);
  ASSERT_FALSE(js.ok());
  EXPECT_EQ(js.status().code(), StatusCode::kParseError);
  EXPECT_NE(js.status().message().find("big.json:3:14: invalid JSON"), std::string::npos)
      << js.status().message();
  EXPECT_NE(js.status().message().find("expected a number within the range of a double"),
            std::string::npos)
      << js.status().message();
}

// The compiled schemas are cached by their text: the same buffer holding another schema later,
// or two schemas used in turn, must each validate against what the text says now.
TEST(ConfigFileTest, TheSchemaCacheFollowsTheTextNotItsAddress) {
  const std::string number_schema =
      R"({"type": "object", "properties": {"a": {"type": "number"}}})";
  const std::string string_schema =
      R"({"type": "object", "properties": {"a": {"type": "string"}}})";
  ASSERT_EQ(number_schema.size(), string_schema.size());
  const auto doc = ParseConfigText("a: 12\n", "c.yaml");
  ASSERT_TRUE(doc.ok());
  std::string buffer = number_schema;
  for (int round = 0; round < 3; ++round) {
    buffer.replace(0, buffer.size(), number_schema);  // Same address, other text.
    EXPECT_TRUE(ValidateConfig(*doc, buffer, Options()).ok());
    buffer.replace(0, buffer.size(), string_schema);
    const Status s = ValidateConfig(*doc, buffer, Options());
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("c.yaml:1:4: a: expected a text, found 12"), std::string::npos)
        << s.message();
  }
}

TEST(ConfigFileTest, ValidationFromManyThreadsAtOnceAgrees) {
  const auto good = ParseConfigText("name: bin\nruns:\n  - depth_mm: 150\n", "g.yaml");
  const auto bad = ParseConfigText("name: bin\nruns:\n  - depth_mm: -1\n", "b.yaml");
  ASSERT_TRUE(good.ok() && bad.ok());
  // A schema no other test uses, so the threads race to compile it first.
  const std::string schema = std::string(kSchema) + " ";
  std::vector<std::thread> threads;
  std::atomic<int> wrong{0};
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 20; ++i) {
        if (!ValidateConfig(*good, schema, Options()).ok()) ++wrong;
        const Status s = ValidateConfig(*bad, schema, Options());
        if (s.ok() || s.message().find("b.yaml:3:15: runs[0].depth_mm: expected a number ≥ 0") ==
                          std::string::npos)
          ++wrong;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(wrong.load(), 0);
}

}  // namespace
}  // namespace soilbin::io
