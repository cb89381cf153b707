// The soilbin-rupture settings file through io's configuration loader: every damaged file is an
// error naming the file, the line and column and what was expected; none escapes as an
// exception (a number past the double range used to end the tool with nlohmann's out_of_range).
#include "soilbin/rupture/settings.h"

#include <gtest/gtest.h>

#include <string>

#include "soilbin/core/file_util.h"
#include "test_util.h"

namespace soilbin::rupture {
namespace {

// The sample settings with `key_line` (a line of the sample, e.g. `"min_markers": 4`) replaced.
std::string SampleWith(const std::string& key_line, const std::string& replacement) {
  auto text = ReadFileToString(soilbin::testing::SampleDataPath("rupture/settings.json"));
  SOILBIN_CHECK(text.ok()) << text.status().ToString();
  const auto at = text->find(key_line);
  SOILBIN_CHECK(at != std::string::npos) << key_line;
  return text->replace(at, key_line.size(), replacement);
}

std::string ErrorOf(const std::string& text) {
  const auto s = ParseSettingsText(text, "dir/settings.json");
  return s.ok() ? "ok" : s.status().message();
}

TEST(RuptureSettingsTest, TheSampleLoads) {
  const auto s = ReadSettings(soilbin::testing::SampleDataPath("rupture/settings.json"));
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->frame.calibration.aruco.min_markers, 4);
  EXPECT_DOUBLE_EQ(s->frame.px_per_mm, 2.0);
  EXPECT_DOUBLE_EQ(s->frame.roi.z_bottom_mm, -330.0);
  EXPECT_TRUE(s->roi_given);
  EXPECT_EQ(s->video.num_frames, 3);
  // Written back (SettingsToJson) and read again: the same settings.
  const auto again = ParseSettingsText(SettingsToJson(*s).dump(2), "again.json");
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ(again->frame.calibration.aruco.min_markers, 4);
  EXPECT_DOUBLE_EQ(again->frame.roi.x_min_mm, s->frame.roi.x_min_mm);
}

TEST(RuptureSettingsTest, ANumberPastTheDoubleRangeIsAnErrorWithItsPosition) {
  const std::string m = ErrorOf(SampleWith("\"px_per_mm\": 2.0", "\"px_per_mm\": 2e999"));
  EXPECT_NE(m.find("dir/settings.json:17:16: invalid JSON"), std::string::npos) << m;
  EXPECT_NE(m.find("2e999"), std::string::npos) << m;
}

TEST(RuptureSettingsTest, SchemaViolationsNameLineColumnKeyAndExpectation) {
  // Types, ranges and unknown keys come from data_schema/rupture_settings.schema.json.
  std::string m = ErrorOf(SampleWith("\"min_markers\": 4", "\"min_markers\": \"four\""));
  EXPECT_NE(m.find("dir/settings.json:9:20: aruco.min_markers: expected an integer"),
            std::string::npos)
      << m;
  m = ErrorOf(SampleWith("\"min_markers\": 4", "\"min_markers\": 2"));
  EXPECT_NE(
      m.find("dir/settings.json:9:20: aruco.min_markers: expected an integer ≥ 3, ≤ 4, found 2"),
      std::string::npos)
      << m;
  m = ErrorOf(SampleWith("\"px_per_mm\": 2.0", "\"px_per_mm_\": 2.0"));
  EXPECT_NE(m.find("dir/settings.json:17:3: px_per_mm_: unknown key 'px_per_mm_'"),
            std::string::npos)
      << m;
  m = ErrorOf(SampleWith("\"mode\": \"fit-sides\"", "\"mode\": \"fit\""));
  EXPECT_NE(m.find("surface.mode: expected one of fit-sides, endpoints, found \"fit\""),
            std::string::npos)
      << m;
  m = ErrorOf(SampleWith("\"calibration\": \"aruco\"", "\"calibration\": 3"));
  EXPECT_NE(m.find("dir/settings.json:11:18: calibration: expected one of aruco, checkerboard, "
                   "scale, found 3"),
            std::string::npos)
      << m;
  EXPECT_NE(ErrorOf("[1, 2]").find("dir/settings.json:1:1:"), std::string::npos);
  EXPECT_NE(ErrorOf("{\"roi\": ").find("dir/settings.json:1:"), std::string::npos)
      << ErrorOf("{\"roi\": ");
}

TEST(RuptureSettingsTest, AnIntegerPastTheRangeOfAnIntIsAnError) {
  const std::string m = ErrorOf(SampleWith("\"frames\": 3", "\"frames\": 30000000000"));
  EXPECT_NE(m.find("dir/settings.json:31:15: video.frames: expected an integer of at most "
                   "2147483647, found 30000000000"),
            std::string::npos)
      << m;
}

TEST(RuptureSettingsTest, AMissingCameraCalibrationFileNamesTheSettingsLine) {
  const std::string m = ErrorOf(SampleWith("\"px_per_mm\": 2.0",
                                           "\"px_per_mm\": 2.0,\n  \"camera_calibration\": "
                                           "\"no_such_camera.json\""));
  EXPECT_NE(m.find("dir/settings.json:18:25"), std::string::npos) << m;
  EXPECT_NE(m.find("no_such_camera.json"), std::string::npos) << m;
}

}  // namespace
}  // namespace soilbin::rupture
