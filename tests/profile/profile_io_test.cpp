#include "soilbin/profile/profile_io.h"

#include <gtest/gtest.h>

#include "soilbin/core/file_util.h"
#include "test_util.h"

namespace soilbin::profile {
namespace {

TEST(ProfileCsvTest, ReadsGoldenFileAndComputesArea) {
  auto pts = ReadProfileCsv(soilbin::testing::TestDataPath("rupture/trapezoid_profile.csv"));
  ASSERT_TRUE(pts.ok()) << pts.status().ToString();
  auto r = AnalyzeRupture(*pts);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  // Trench with top width 160 mm, bottom 80 mm, 50 mm deep below z = -40: 6000 mm^2.
  EXPECT_NEAR(r->area_mm2, 6000.0, 1e-6);
  EXPECT_NEAR(r->width_mm, 160.0, 1e-6);
  EXPECT_NEAR(r->depth_mm, 50.0, 1e-9);
}

TEST(ProfileCsvTest, ErrorsNameFileAndLine) {
  auto missing = ParseProfileCsv("x,z\n1,2\n", "a.csv");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("a.csv:1"), std::string::npos);
  EXPECT_NE(missing.status().message().find("x_mm"), std::string::npos);
  auto bad = ParseProfileCsv("x_mm,z_mm\n1,2\n3,abc\n", "b.csv");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("b.csv:3"), std::string::npos);
  auto file = ReadProfileCsv("/nonexistent/profile.csv");
  ASSERT_FALSE(file.ok());
  EXPECT_NE(file.status().message().find("/nonexistent/profile.csv"), std::string::npos);
}

TEST(ProfileCsvTest, FormatReadsBack) {
  const std::vector<ProfilePoint> pts = {{-1.25, 3.5}, {0.1, -2.0 / 3.0}};
  auto back = ParseProfileCsv(FormatProfileCsv(pts), "mem");
  ASSERT_TRUE(back.ok());
  ASSERT_EQ(back->size(), 2u);
  EXPECT_EQ((*back)[1].z_mm, -2.0 / 3.0);
}

TEST(ImageJTest, PixelExportGivesSameAreaAsCsv) {
  // The golden ImageJ file is the trapezoid profile in pixels at 0.25 mm/px, Y down, origin at
  // the image top-left (x_px = 4 (x_mm + 200), y_px = 4 (100 - z_mm)), traced right to left.
  ImageJOptions o;
  o.mm_per_unit = 0.25;
  auto ij =
      ReadImageJCoordinates(soilbin::testing::TestDataPath("rupture/trapezoid_imagej.txt"), o);
  ASSERT_TRUE(ij.ok()) << ij.status().ToString();
  auto csv = ReadProfileCsv(soilbin::testing::TestDataPath("rupture/trapezoid_profile.csv"));
  ASSERT_TRUE(csv.ok());
  auto a = AnalyzeRupture(*ij);
  auto b = AnalyzeRupture(*csv);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_TRUE(b.ok());
  EXPECT_NEAR(a->area_mm2, b->area_mm2, 1e-6);
  EXPECT_NEAR(a->width_mm, b->width_mm, 1e-9);
  EXPECT_NEAR(a->depth_mm, b->depth_mm, 1e-9);
}

TEST(ImageJTest, CalibratedHeaderAndIndexColumnAccepted) {
  const std::string text = " \tX\tY\n1\t0.0000\t10.0000\n2\t5.0000\t12.0000\n3\t10.0000\t10.0000\n";
  auto pts = ParseImageJCoordinates(text, "m.txt", ImageJOptions{});
  ASSERT_TRUE(pts.ok()) << pts.status().ToString();
  ASSERT_EQ(pts->size(), 3u);
  EXPECT_DOUBLE_EQ((*pts)[1].x_mm, 5.0);
  EXPECT_DOUBLE_EQ((*pts)[1].z_mm, -12.0);
}

TEST(ImageJTest, BadInputIsAnError) {
  auto junk = ParseImageJCoordinates("1\t2\nfoo\tbar\n", "j.txt", ImageJOptions{});
  ASSERT_FALSE(junk.ok());
  EXPECT_NE(junk.status().message().find("j.txt:2"), std::string::npos);
  ImageJOptions bad;
  bad.mm_per_unit = -1;
  EXPECT_EQ(ParseImageJCoordinates("1\t2\n3\t4\n", "k.txt", bad).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_FALSE(ParseImageJCoordinates("1\t2\n", "l.txt", ImageJOptions{}).ok());
}

}  // namespace
}  // namespace soilbin::profile
