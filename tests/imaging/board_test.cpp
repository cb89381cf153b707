// Calibration against the synthetic camera's true homography, independent of segmentation.
#include "soilbin/imaging/board.h"

#include <gtest/gtest.h>

#include "soilbin/imaging/synthetic.h"
#include "test_util.h"

namespace soilbin::imaging {
namespace {

cv::Point2d Map(const cv::Matx33d& h, double x, double z) {
  const cv::Vec3d p = h * cv::Vec3d(x, z, 1);
  return {p[0] / p[2], p[1] / p[2]};
}

TEST(BoardCalibrationTest, HomographyMatchesTheTrueCameraAcrossTheRegion) {
  for (double yaw : {0.0, 20.0, -20.0}) {
    SyntheticFrameOptions so;
    so.width_px = 1200;
    so.height_px = 800;
    so.yaw_deg = yaw;
    so.pitch_deg = yaw / 2;
    so.look_at_z_mm = -25;
    auto frame = RenderSyntheticFrame(so);
    ASSERT_TRUE(frame.ok());
    auto cal = CalibrateBoard(frame->image, CalibrationOptions{});
    ASSERT_TRUE(cal.ok()) << cal.status().ToString();
    EXPECT_EQ(cal->markers.size(), 4u);
    EXPECT_LT(cal->reprojection_rms_px, 0.7);
    // Points of the soil region, far from the markers: the extrapolated homography must stay
    // within half a pixel of the truth (0.3 mm here).
    double worst = 0;
    for (double x : {-250.0, 0.0, 250.0}) {
      for (double z : {-40.0, -150.0, -250.0}) {
        const cv::Point2d a = cal->ImageFromBoard(x, z);
        const cv::Point2d b = Map(frame->image_from_board, x, z);
        worst = std::max(worst, cv::norm(a - b));
      }
    }
    EXPECT_LT(worst, 0.5) << "yaw " << yaw;
    const cv::Point2d back =
        cal->BoardFromImage(cal->ImageFromBoard(12.5, -80).x, cal->ImageFromBoard(12.5, -80).y);
    EXPECT_NEAR(back.x, 12.5, 1e-6);
    EXPECT_NEAR(back.y, -80, 1e-6);
  }
}

TEST(BoardCalibrationTest, RectifiedGridMapsToBoardMillimetres) {
  SyntheticFrameOptions so;
  so.width_px = 1000;
  so.height_px = 667;
  so.look_at_z_mm = -25;
  auto frame = RenderSyntheticFrame(so);
  ASSERT_TRUE(frame.ok());
  auto cal = CalibrateBoard(frame->image, CalibrationOptions{});
  ASSERT_TRUE(cal.ok());
  RegionOfInterest roi;
  roi.x_min_mm = -100;
  roi.x_max_mm = 100;
  roi.z_top_mm = 60;
  roi.z_bottom_mm = -40;
  auto rect = RectifyBoard(frame->image, *cal, roi, 2.0);
  ASSERT_TRUE(rect.ok()) << rect.status().ToString();
  EXPECT_EQ(rect->bgr.cols, 400);
  EXPECT_EQ(rect->bgr.rows, 200);
  EXPECT_DOUBLE_EQ(rect->XAt(0), -99.75);
  EXPECT_DOUBLE_EQ(rect->ZAt(0), 59.75);
  EXPECT_EQ(cv::countNonZero(rect->valid), 400 * 200);  // All inside the photograph.
  RegionOfInterest bad = roi;
  bad.x_max_mm = bad.x_min_mm;
  EXPECT_EQ(RectifyBoard(frame->image, *cal, bad, 2.0).status().code(),
            StatusCode::kInvalidArgument);
}

TEST(BoardCalibrationTest, EnumsRoundTripAndLayoutsValidate) {
  for (auto m : {CalibrationMethod::kAruco, CalibrationMethod::kCheckerboard,
                 CalibrationMethod::kManualScale}) {
    EXPECT_EQ(CalibrationMethodFromString(ToString(m)), m);
  }
  EXPECT_FALSE(CalibrationMethodFromString("laser").has_value());
  std::string error;
  ArucoLayout a;
  a.marker_dx_mm = 40;  // Overlapping markers.
  EXPECT_FALSE(a.IsValid(&error));
  EXPECT_NE(error.find("overlap"), std::string::npos);
  CalibrationOptions o;
  o.method = CalibrationMethod::kManualScale;
  EXPECT_FALSE(o.IsValid(&error));  // mm_per_px not set.
  EXPECT_EQ(CalibrateBoard(cv::Mat(), CalibrationOptions{}).status().code(),
            StatusCode::kInvalidArgument);
  const auto corners = ArucoLayout{}.CornersMm(1);
  EXPECT_DOUBLE_EQ(corners[0].x, 225);  // TL of marker 1: centre (250, 150), side 50.
  EXPECT_DOUBLE_EQ(corners[0].y, 175);
}

}  // namespace
}  // namespace soilbin::imaging
