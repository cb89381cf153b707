// soilbin-draft's channel configuration (draft::LoadConfigFile, through io's configuration
// loader): damaged files are errors naming the file, line and column, never exceptions.
#include <gtest/gtest.h>

#include <string>

#include "soilbin/core/file_util.h"
#include "soilbin/draft/pipeline.h"
#include "test_util.h"

namespace soilbin::draft {
namespace {

// The sample channel configuration with `from` replaced by `to`, loaded.
Status LoadEdited(const std::string& from, const std::string& to) {
  static soilbin::testing::ScratchDir dir;
  auto text = ReadFileToString(soilbin::testing::SampleDataPath("draft/channels.json"));
  SOILBIN_CHECK(text.ok()) << text.status().ToString();
  const auto at = text->find(from);
  SOILBIN_CHECK(at != std::string::npos) << from;
  text->replace(at, from.size(), to);
  const auto path = dir / "channels.json";
  SOILBIN_CHECK(WriteFileAtomically(path, *text).ok());
  DraftOptions options;
  return LoadConfigFile(path, &options);
}

TEST(DraftConfigTest, TheSampleLoads) {
  DraftOptions options;
  const Status s =
      LoadConfigFile(soilbin::testing::SampleDataPath("draft/channels.json"), &options);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_DOUBLE_EQ(options.steady.tolerance, 0.05);
  EXPECT_EQ(options.channels[1]->sign, -1.0);
}

TEST(DraftConfigTest, ANumberPastTheDoubleRangeNamesItsLineAndColumn) {
  // nlohmann's out_of_range.406 carries no position; the loader finds the token (line 24).
  const Status s = LoadEdited("\"tolerance\": 0.05", "\"tolerance\": 5e999");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kParseError);
  EXPECT_NE(s.message().find("channels.json:24:18: invalid JSON"), std::string::npos)
      << s.message();
}

TEST(DraftConfigTest, AViolationDeepInTheFileNamesItsKeyPath) {
  const Status s = LoadEdited("\"sign\": -1.0", "\"sign\": \"minus\"");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("channels.json:11:15: channels.vertical.sign: expected one of 1, -1"),
            std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace soilbin::draft
