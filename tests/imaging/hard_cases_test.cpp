// The hard cases of issue 23 on small synthetic frames (1200 x 800 px): each frame comes out
// within 1 % of its true area or is flagged with the reason, never silently off; plus what each
// case must show (the marker dropped, the undercut followed, the lens corrected, the crumbs
// ignored). The 40-frame set at 5472 x 3648 is benchmarks/rupture/rupture_cases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "soilbin/core/file_util.h"
#include "soilbin/imaging/frame.h"
#include "soilbin/imaging/synthetic.h"
#include "test_util.h"

namespace soilbin::imaging {
namespace {

SyntheticFrameOptions Base(std::uint32_t seed) {
  SyntheticFrameOptions so;
  so.width_px = 1200;
  so.height_px = 800;
  so.look_at_z_mm = -25;
  so.yaw_deg = 12;
  so.pitch_deg = -5;
  so.rupture_half_width_mm = 55;
  so.rupture_depth_mm = 65;
  so.seed = seed;
  return so;
}

FrameOptions Options() {
  FrameOptions fo;
  fo.roi = DefaultRegionOfInterest(fo.calibration.aruco);
  return fo;
}

struct Outcome {
  FrameSummary summary;
  double error = 0.0;  // Relative area error (NaN without an area).
  SyntheticVerdict verdict = SyntheticVerdict::kError;
};

Outcome RunCase(SyntheticCase c, std::uint32_t seed, bool with_camera = true) {
  SyntheticFrameOptions so = Base(seed);
  ApplySyntheticCase(c, &so);
  auto frame = RenderSyntheticFrame(so);
  SOILBIN_CHECK(frame.ok()) << frame.status().ToString();
  FrameOptions fo = Options();
  if (with_camera && c == SyntheticCase::kBarrel) fo.calibration.camera = frame->camera;
  SyntheticCheck check = CheckSyntheticFrame(*frame, fo);
  Outcome o{std::move(check.summary), check.area_error, check.verdict};
  std::printf("[ %-14s ] %-7s err %+.2f %% %s\n", ToString(c), ToString(o.verdict), 100 * o.error,
              o.summary.status.ok() ? "" : o.summary.status.message().c_str());
  return o;
}

class HardCaseTest : public ::testing::TestWithParam<SyntheticCase> {};

TEST_P(HardCaseTest, WithinOnePercentOrFlagged) {
  for (std::uint32_t seed : {3u, 4u}) {
    const Outcome o = RunCase(GetParam(), seed);
    EXPECT_TRUE(o.verdict == SyntheticVerdict::kWithin || o.verdict == SyntheticVerdict::kFlagged)
        << ToString(GetParam()) << " seed " << seed << ": " << ToString(o.verdict) << " "
        << 100 * o.error << " %: " << o.summary.status.ToString();
    if (o.verdict == SyntheticVerdict::kWithin) {
      EXPECT_LT(std::abs(o.error), 0.01);
    }
    if (o.verdict == SyntheticVerdict::kFlagged) {
      EXPECT_NE(o.summary.status.message().find("frame flagged:"), std::string::npos);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, HardCaseTest, ::testing::ValuesIn(AllSyntheticCases()),
                         [](const auto& info) {
                           std::string n = ToString(info.param);
                           for (char& ch : n) ch = ch == '-' ? '_' : ch;
                           return n;
                         });

TEST(HardCaseDetailTest, MarkerAtTheBorderIsDroppedAndThreeCalibrate) {
  const Outcome o = RunCase(SyntheticCase::kClippedMarker, 5);
  ASSERT_TRUE(o.summary.status.ok()) << o.summary.status.ToString();
  ASSERT_FALSE(o.summary.notes.empty());
  EXPECT_NE(o.summary.notes[0].find("marker 0 dropped: it touches the image border"),
            std::string::npos)
      << o.summary.notes[0];
  EXPECT_EQ(o.summary.calibration->marker_ids_used, (std::vector<int>{1, 2, 3}));
  EXPECT_LT(std::abs(o.error), 0.01);
}

TEST(HardCaseDetailTest, HiddenCornerIsDroppedInsteadOfBendingTheFit) {
  const Outcome o = RunCase(SyntheticCase::kHiddenMarker, 5);
  ASSERT_TRUE(o.summary.status.ok()) << o.summary.status.ToString();
  ASSERT_FALSE(o.summary.notes.empty());
  EXPECT_NE(o.summary.notes[0].find("marker 1 dropped"), std::string::npos) << o.summary.notes[0];
  EXPECT_EQ(o.summary.calibration->marker_ids_used, (std::vector<int>{0, 2, 3}));
  EXPECT_LT(std::abs(o.error), 0.01);
  EXPECT_FALSE(o.summary.calibration->poor_fit);
}

TEST(HardCaseDetailTest, PoorBoardFitIsFlaggedWithTheNumber) {
  // Three markers printed, one with a hidden corner: nothing can be dropped, the bent fit must
  // be flagged.
  SyntheticFrameOptions so = Base(5);
  ApplySyntheticCase(SyntheticCase::kHiddenMarker, &so);
  so.marker_ids = {0, 1, 2, -1};
  auto frame = RenderSyntheticFrame(so);
  ASSERT_TRUE(frame.ok());
  FrameOptions fo = Options();
  fo.calibration.marker_quality.max_square_residual = 1.0;  // Keep the damaged marker.
  const FrameSummary s = AnalyzeFrame(frame->image, fo);
  ASSERT_FALSE(s.status.ok());
  ASSERT_EQ(s.flags, (std::vector<FrameFlag>{FrameFlag::kPoorBoardFit})) << s.status.ToString();
  EXPECT_NE(s.status.message().find("RMS"), std::string::npos) << s.status.message();
  EXPECT_TRUE(s.rupture.has_value());  // The numbers are kept for the report.
}

TEST(HardCaseDetailTest, UndercutWallsAreFollowedByTheContour) {
  const Outcome o = RunCase(SyntheticCase::kUndercut, 6);
  ASSERT_TRUE(o.summary.status.ok()) << o.summary.status.ToString();
  EXPECT_LT(std::abs(o.error), 0.01);
  // Along the boundary x turns back (the overhang) on both walls.
  const auto& b = o.summary.rupture->boundary;
  int reversals = 0;
  for (std::size_t i = 5; i < b.size(); ++i) {
    if (b[i].x_mm < b[i - 5].x_mm - 1.0) ++reversals;
  }
  EXPECT_GT(reversals, 4);
}

TEST(HardCaseDetailTest, CrumbsOnTheBoardAreIgnoredAndCounted) {
  const Outcome o = RunCase(SyntheticCase::kCrumbs, 7);
  ASSERT_TRUE(o.summary.status.ok()) << o.summary.status.ToString();
  EXPECT_LT(std::abs(o.error), 0.01);
  EXPECT_GE(o.summary.extraction->crumbs, 3);
  bool noted = false;
  for (const auto& n : o.summary.notes) noted |= n.find("crumb") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(LensTest, DistortAndUndistortAreInverse) {
  CameraModel c;
  c.image_width_px = 1200;
  c.image_height_px = 800;
  c.camera_matrix = cv::Matx33d(1500, 0, 610, 0, 1500, 395, 0, 0, 1);
  c.distortion = {kBarrelK1, kBarrelK2, 0.001, -0.0005, 0.01};
  for (const cv::Point2d p : {cv::Point2d(0, 0), cv::Point2d(1199, 799), cv::Point2d(300, 600)}) {
    const cv::Point2d q = c.Undistort(c.Distort(p));
    EXPECT_NEAR(q.x, p.x, 1e-6);
    EXPECT_NEAR(q.y, p.y, 1e-6);
  }
  // Barrel: a corner moves towards the centre.
  const cv::Point2d d = c.Distort({0, 0});
  EXPECT_GT(d.x, 5.0);
  auto half = c.ForImageSize(600, 400);
  ASSERT_TRUE(half.ok());
  EXPECT_NEAR(half->camera_matrix(0, 0), 750, 1e-9);
  EXPECT_NEAR(half->camera_matrix(0, 2), 0.5 * (610 + 0.5) - 0.5, 1e-9);
  EXPECT_FALSE(c.ForImageSize(1200, 1200).ok());  // Another aspect.
}

TEST(LensTest, CheckerboardCalibrationRecoversTheLensAndRoundTripsThroughItsFile) {
  std::vector<cv::Mat> frames;
  std::vector<std::string> names;
  for (int i = 0; i < 6; ++i) {
    SyntheticFrameOptions so;
    so.width_px = 1200;
    so.height_px = 800;
    so.soil = false;
    so.checkerboard = true;
    so.checker.inner_corners_x = 11;
    so.checker.inner_corners_y = 7;
    so.checker.square_mm = 40;
    so.checker_bottom_z_mm = -100;
    so.distortion = {kBarrelK1, kBarrelK2, 0, 0, 0};
    so.yaw_deg = (i % 3 - 1) * 18.0;
    so.pitch_deg = (i % 2 ? 12.0 : -10.0);
    so.roll_deg = i - 2.5;
    so.distance_mm = 770;
    so.look_at_x_mm = (i % 2 ? 30 : -30);
    so.look_at_z_mm = 20 + 10 * (i % 3);
    so.seed = 40u + static_cast<std::uint32_t>(i);
    auto f = RenderSyntheticFrame(so);
    ASSERT_TRUE(f.ok()) << f.status().ToString();
    frames.push_back(f->image);
    names.push_back("cal" + std::to_string(i));
  }
  frames.push_back(cv::Mat(800, 1200, CV_8UC3, cv::Scalar(200, 200, 200)));  // No board.
  names.push_back("blank");
  CameraCalibrationOptions o;
  o.board.inner_corners_x = 11;
  o.board.inner_corners_y = 7;
  o.board.square_mm = 40;
  auto cal = CalibrateCamera(frames, names, o);
  ASSERT_TRUE(cal.ok()) << cal.status().ToString();
  EXPECT_EQ(cal->camera.frames_used, 6);
  ASSERT_EQ(cal->notes.size(), 1u);
  EXPECT_NE(cal->notes[0].find("blank: skipped"), std::string::npos);
  EXPECT_LT(cal->camera.reprojection_rms_px, 0.5);
  CameraModel truth = cal->camera;
  truth.camera_matrix = cv::Matx33d(0.92 * 1200 * 1000.0 / 700.0, 0, 599.5, 0,
                                    0.92 * 1200 * 1000.0 / 700.0, 399.5, 0, 0, 1);
  truth.distortion = {kBarrelK1, kBarrelK2, 0, 0, 0};
  // The distortion at the frame corner (about 10 px here, beyond the board's reach) within 1 px.
  const cv::Point2d a = cal->camera.Undistort({0, 0}), b = truth.Undistort({0, 0});
  EXPECT_GT(cv::norm(b), 8.0);
  EXPECT_LT(cv::norm(a - b), 1.0) << a << " vs " << b;

  soilbin::testing::ScratchDir dir;
  const auto path = dir / "camera.json";
  ASSERT_TRUE(WriteFileAtomically(path, CameraModelToJson(cal->camera)).ok());
  auto back = ReadCameraModel(path);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_NEAR(back->distortion[0], cal->camera.distortion[0], 1e-12);
  EXPECT_NEAR(back->camera_matrix(0, 2), cal->camera.camera_matrix(0, 2), 1e-9);
  ASSERT_TRUE(WriteFileAtomically(path, "{\"image_width_px\": 10}").ok());
  auto bad = ReadCameraModel(path);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("not a camera calibration file"), std::string::npos);
}

TEST(LensTest, UndistortionRemovesTheAreaErrorAtTheFrameEdge) {
  // The cavity near the right edge of the frame, where barrel distortion is strongest.
  SyntheticFrameOptions so = Base(8);
  ApplySyntheticCase(SyntheticCase::kBarrel, &so);
  so.yaw_deg = 0;
  so.pitch_deg = 0;
  so.look_at_x_mm = -60;
  so.rupture_center_x_mm = 190;
  so.rupture_half_width_mm = 45;
  so.rupture_depth_mm = 60;
  auto frame = RenderSyntheticFrame(so);
  ASSERT_TRUE(frame.ok());
  FrameOptions fo = Options();
  const FrameSummary raw = AnalyzeFrame(frame->image, fo);
  fo.calibration.camera = frame->camera;
  const FrameSummary fixed = AnalyzeFrame(frame->image, fo);
  ASSERT_TRUE(fixed.status.ok()) << fixed.status.ToString();
  const double e_fixed = fixed.rupture->area_mm2 / frame->true_area_mm2 - 1;
  ASSERT_TRUE(raw.rupture.has_value()) << raw.status.ToString();
  const double e_raw = raw.rupture->area_mm2 / frame->true_area_mm2 - 1;
  std::printf("edge cavity: uncorrected %+.2f %%, corrected %+.2f %%\n", 100 * e_raw,
              100 * e_fixed);
  EXPECT_LT(std::abs(e_fixed), 0.01);
  EXPECT_GT(std::abs(e_raw), 2 * std::abs(e_fixed));
}

TEST(LensTest, CharucoCalibrationRecoversTheLensWithTheBoardPartlyOutOfFrame) {
  std::vector<cv::Mat> frames;
  std::vector<std::string> names;
  int partial = 0;
  for (int i = 0; i < 7; ++i) {
    SyntheticFrameOptions so;
    so.width_px = 1200;
    so.height_px = 800;
    so.soil = false;
    so.charuco = true;  // 12 x 8 squares of 40 mm, 30 mm markers: 480 x 320 mm.
    so.checker_bottom_z_mm = -100;
    so.distortion = {kBarrelK1, kBarrelK2, 0, 0, 0};
    so.yaw_deg = (i % 3 - 1) * 18.0;
    so.pitch_deg = (i % 2 ? 12.0 : -10.0);
    so.roll_deg = i - 2.5;
    so.distance_mm = 770;
    so.look_at_x_mm = (i % 2 ? 30 : -30);
    so.look_at_z_mm = 20 + 10 * (i % 3);
    if (i == 6) {
      // Aimed past the board's right edge: its left third is outside the frame, which a plain
      // checkerboard cannot use; the ChArUco corners in view still count.
      so.look_at_x_mm = 230;
      partial = i;
    }
    so.seed = 60u + static_cast<std::uint32_t>(i);
    auto f = RenderSyntheticFrame(so);
    ASSERT_TRUE(f.ok()) << f.status().ToString();
    frames.push_back(f->image);
    names.push_back("charuco" + std::to_string(i));
  }
  frames.push_back(cv::Mat(800, 1200, CV_8UC3, cv::Scalar(200, 200, 200)));  // No board.
  names.push_back("blank");
  CameraCalibrationOptions o;
  o.target = CalibrationTarget::kCharuco;
  auto cal = CalibrateCamera(frames, names, o);
  ASSERT_TRUE(cal.ok()) << cal.status().ToString();
  EXPECT_EQ(cal->camera.frames_used, 7);
  ASSERT_EQ(cal->notes.size(), 1u);
  EXPECT_NE(cal->notes[0].find("blank: skipped (no ChArUco markers"), std::string::npos)
      << cal->notes[0];
  EXPECT_LT(cal->camera.reprojection_rms_px, 0.5);
  std::printf("charuco: RMS %.3f px, k1 %.4f k2 %.4f, partial frame RMS %.3f px\n",
              cal->camera.reprojection_rms_px, cal->camera.distortion[0], cal->camera.distortion[1],
              cal->per_frame_rms_px[static_cast<std::size_t>(partial)]);
  CameraModel truth = cal->camera;
  truth.camera_matrix = cv::Matx33d(0.92 * 1200 * 1000.0 / 700.0, 0, 599.5, 0,
                                    0.92 * 1200 * 1000.0 / 700.0, 399.5, 0, 0, 1);
  truth.distortion = {kBarrelK1, kBarrelK2, 0, 0, 0};
  const cv::Point2d a = cal->camera.Undistort({0, 0}), b = truth.Undistort({0, 0});
  EXPECT_GT(cv::norm(b), 8.0);
  EXPECT_LT(cv::norm(a - b), 1.0) << a << " vs " << b;
  // The partial frame is no checkerboard frame: the plain checkerboard finder cannot use it.
  CameraCalibrationOptions checker;
  checker.board.inner_corners_x = 11;
  checker.board.inner_corners_y = 7;
  checker.board.square_mm = 40;
  checker.min_frames = 3;
  EXPECT_FALSE(CalibrateCamera({frames[6], frames[6], frames[6]}, {"a", "b", "c"}, checker).ok());
  // A layout that DICT_4X4_50 cannot fill is refused.
  o.charuco.squares_x = 12;
  o.charuco.squares_y = 10;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("at most 50 markers"), std::string::npos) << error;
}

}  // namespace
}  // namespace soilbin::imaging
