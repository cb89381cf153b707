// ReadCameraModel on damaged camera calibration files: every one is a ParseError naming the file
// (and, where the JSON reader gives one, the line and column), never an exception.
#include <gtest/gtest.h>

#include <string>

#include "soilbin/core/file_util.h"
#include "soilbin/imaging/board.h"
#include "test_util.h"

namespace soilbin::imaging {
namespace {

Status ReadText(const std::string& text, std::filesystem::path* path_out) {
  static soilbin::testing::ScratchDir dir;
  const auto path = dir / "camera.json";
  *path_out = path;
  if (Status s = WriteFileAtomically(path, text); !s.ok()) return s;
  return ReadCameraModel(path).status();
}

TEST(CameraModelFileTest, ANumberPastTheDoubleRangeIsAParseErrorWithItsPosition) {
  // nlohmann throws out_of_range (not parse_error) for 1e999: it used to escape and end the tool.
  std::filesystem::path path;
  const Status s = ReadText(
      "{\"image_width_px\": 1200,\n \"image_height_px\": 800,\n"
      " \"camera_matrix\": [[1e999, 0, 600], [0, 1000, 400], [0, 0, 1]],\n"
      " \"distortion\": {}}\n",
      &path);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kParseError);
  EXPECT_NE(s.message().find(path.string() + ":3:21:"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("1e999"), std::string::npos) << s.message();
}

TEST(CameraModelFileTest, WrongTypesAndSyntaxNameTheFile) {
  std::filesystem::path path;
  for (const char* text :
       {"{\"image_width_px\": \"wide\"}", "[1, 2", "{\"camera_matrix\": 3}", "\"text\"", ""}) {
    const Status s = ReadText(text, &path);
    ASSERT_FALSE(s.ok()) << text;
    EXPECT_EQ(s.code(), StatusCode::kParseError) << text;
    EXPECT_EQ(s.message().rfind(path.string(), 0), 0u) << s.message();
  }
}

}  // namespace
}  // namespace soilbin::imaging
