#include "soilbin/imaging/synthetic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "soilbin/imaging/sharpness.h"
#include "test_util.h"

namespace soilbin::imaging {
namespace {

TEST(SyntheticTest, TruthMatchesTheAnalyticArea) {
  SyntheticFrameOptions so;
  so.width_px = 400;
  so.height_px = 267;
  so.boundary_roughness_mm = 0;
  so.rupture_half_width_mm = 60;
  so.rupture_depth_mm = 90;
  auto f = RenderSyntheticFrame(so);
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  soilbin::testing::ExpectClose(f->true_area_mm2, 4.0 / 3.0 * 60 * 90, 0, 1e-6, "parabola");
  EXPECT_DOUBLE_EQ(f->true_width_mm, 120);
  EXPECT_NEAR(f->true_depth_mm, 90, 1e-6);
  EXPECT_EQ(f->image.cols, 400);
  EXPECT_FALSE(f->encoded.empty());
  // General exponent: A = 2 h D p / (p + 1).
  so.shape_exponent = 3;
  auto g = RenderSyntheticFrame(so);
  ASSERT_TRUE(g.ok());
  soilbin::testing::ExpectClose(g->true_area_mm2, 2 * 60 * 90 * 0.75, 0, 1e-6, "p = 3");
}

TEST(SyntheticTest, InvalidOptions) {
  SyntheticFrameOptions so;
  so.yaw_deg = 80;
  EXPECT_EQ(RenderSyntheticFrame(so).status().code(), StatusCode::kInvalidArgument);
  so = {};
  so.marker_ids = {0, 1};
  EXPECT_FALSE(RenderSyntheticFrame(so).ok());
  so = {};
  so.boundary_roughness_mm = 500;
  EXPECT_FALSE(RenderSyntheticFrame(so).ok());
}

TEST(SharpnessTest, BlurLowersLaplacianVariance) {
  SyntheticFrameOptions so;
  so.width_px = 640;
  so.height_px = 427;
  so.jpeg_quality = 0;
  so.noise_sd = 0;
  auto f = RenderSyntheticFrame(so);
  ASSERT_TRUE(f.ok());
  double last = LaplacianVariance(f->image, 640);
  for (double sigma : {1.0, 2.0, 4.0}) {
    cv::Mat b;
    cv::GaussianBlur(f->image, b, cv::Size(), sigma);
    const double v = LaplacianVariance(b, 640);
    EXPECT_LT(v, last) << sigma;
    last = v;
  }
}

TEST(SharpnessTest, PicksTheSharpestSeparatedFramesFromAVideo) {
  soilbin::testing::ScratchDir dir;
  SyntheticFrameOptions so;
  so.width_px = 320;
  so.height_px = 214;
  so.jpeg_quality = 0;
  so.noise_sd = 0;
  auto f = RenderSyntheticFrame(so);
  ASSERT_TRUE(f.ok());
  const std::string path = (dir / "run.avi").string();
  cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0, f->image.size());
  ASSERT_TRUE(writer.isOpened());
  // 40 frames, blurred except at 5 (sharp), 6 (nearly sharp: too close to 5) and 30 (sharp).
  for (int i = 0; i < 40; ++i) {
    cv::Mat frame;
    const double sigma = i == 5 ? 0.0 : i == 30 ? 0.3 : i == 6 ? 0.4 : 2.5;
    if (sigma > 0) {
      cv::GaussianBlur(f->image, frame, cv::Size(), sigma);
    } else {
      frame = f->image;
    }
    writer.write(frame);
  }
  writer.release();
  FrameSelectionOptions o;
  o.num_frames = 2;
  o.min_separation_frames = 10;
  o.analysis_width_px = 0;
  auto picked = SelectSharpestFrames(path, o);
  ASSERT_TRUE(picked.ok()) << picked.status().ToString();
  ASSERT_EQ(picked->size(), 2u);
  EXPECT_EQ((*picked)[0].index, 5);
  EXPECT_EQ((*picked)[1].index, 30);
  EXPECT_NEAR((*picked)[1].time_s, 1.0, 1e-6);
  EXPECT_EQ((*picked)[0].image.size(), f->image.size());

  auto missing = SelectSharpestFrames(dir / "none.avi", o);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("none.avi"), std::string::npos);
  EXPECT_TRUE(IsVideoPath("a/B.MP4"));
  EXPECT_TRUE(IsImagePath("x.JPG"));
  EXPECT_FALSE(IsImagePath("x.csv"));
}

TEST(SyntheticSetTest, DrawsTheScenesWithinTheirRangesAndTakesTheCasesInTurn) {
  SyntheticSetOptions o;
  o.count = 30;
  o.seed = 5;
  o.max_tilt_deg = 20;
  o.cases = AllSyntheticCases();
  o.barrel_lens = true;
  const auto set = SyntheticFrameSet(o);
  ASSERT_EQ(set.size(), 30u);
  double max_yaw = 0;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const auto& so = set[i].options;
    EXPECT_EQ(set[i].the_case, o.cases[i % o.cases.size()]);
    EXPECT_LE(std::abs(so.yaw_deg), 20.0);
    EXPECT_LE(std::abs(so.pitch_deg), 12.0);
    EXPECT_GE(so.distance_mm, 900.0);
    EXPECT_LE(so.distance_mm, 1300.0);
    EXPECT_EQ(so.distortion[0], kBarrelK1);  // One lens for the whole set.
    // The drawn cavity has the drawn area: A = 2 h D p / (p + 1) within [area_min, area_max].
    const double p = so.shape_exponent;
    const double a = 2 * so.rupture_half_width_mm * so.rupture_depth_mm * p / (p + 1);
    EXPECT_GE(a, o.area_min_mm2 * (1 - 1e-9));
    EXPECT_LE(a, o.area_max_mm2 * (1 + 1e-9));
    EXPECT_EQ(so.seed, 5000u + i);
    max_yaw = std::max(max_yaw, std::abs(so.yaw_deg));
  }
  EXPECT_GT(max_yaw, 15.0);  // The tilt range is used, not just allowed.
  // The same options give the same set.
  EXPECT_EQ(SyntheticFrameSet(o)[7].options.yaw_deg, set[7].options.yaw_deg);
  o.cases.clear();
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
}

TEST(SyntheticSetTest, TheJudgeCallsAnOkFrameOffItsTruthSilentlyOff) {
  SyntheticFrameOptions so;
  so.width_px = 1200;
  so.height_px = 800;
  so.look_at_z_mm = -25;
  so.rupture_half_width_mm = 55;
  so.rupture_depth_mm = 65;
  auto frame = RenderSyntheticFrame(so);
  ASSERT_TRUE(frame.ok()) << frame.status().ToString();
  FrameOptions fo;
  fo.roi = DefaultRegionOfInterest(fo.calibration.aruco);
  const SyntheticCheck good = CheckSyntheticFrame(*frame, fo);
  EXPECT_EQ(good.verdict, SyntheticVerdict::kWithin) << good.summary.status.ToString();
  EXPECT_LT(std::abs(good.area_error), 0.01);
  // A truth 3 % away: the frame is analysed as ok, so the judge must say silently off.
  SyntheticFrame wrong = *frame;
  wrong.true_area_mm2 *= 1.03;
  const SyntheticCheck off = CheckSyntheticFrame(wrong, fo);
  EXPECT_EQ(off.verdict, SyntheticVerdict::kSilentlyOff);
  EXPECT_STREQ(ToString(off.verdict), "SILENTLY-OFF");
  // No board in view: an error, not a flag.
  SyntheticFrame blank = *frame;
  blank.image.setTo(cv::Scalar(128, 128, 128));
  EXPECT_EQ(CheckSyntheticFrame(blank, fo).verdict, SyntheticVerdict::kError);
}

TEST(SyntheticSetTest, CameraFramesAreCheckerboardsThroughTheBarrelLens) {
  SyntheticCameraSetOptions o;
  o.count = 3;
  const auto set = SyntheticCameraFrameSet(o);
  ASSERT_EQ(set.size(), 3u);
  for (const auto& so : set) {
    EXPECT_TRUE(so.checkerboard);
    EXPECT_FALSE(so.soil);
    EXPECT_EQ(so.distortion[0], kBarrelK1);
    EXPECT_EQ(so.checker.inner_corners_x, kSyntheticCheckerCornersX);
  }
  EXPECT_NE(set[0].yaw_deg, set[1].yaw_deg);
}

}  // namespace
}  // namespace soilbin::imaging
