// The one frame pipeline (imaging/frame_batch.h) that soilbin-rupture and the session
// processing share: results in input order whatever the number of jobs, every failure named,
// the caller's outputs called once per frame with its overlay.
#include "soilbin/imaging/frame_batch.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <set>

#include "soilbin/core/file_util.h"
#include "soilbin/imaging/synthetic.h"
#include "test_util.h"

namespace soilbin::imaging {
namespace {

namespace fs = std::filesystem;

TEST(FrameBatchTest, ResultsInInputOrderWithEveryFailureNamed) {
  testing::ScratchDir dir;
  SyntheticFrameOptions so;
  so.width_px = 1000;
  so.height_px = 667;
  so.look_at_z_mm = -25;
  so.rupture_half_width_mm = 55;
  so.rupture_depth_mm = 60;
  auto frame = RenderSyntheticFrame(so);
  ASSERT_TRUE(frame.ok()) << frame.status().ToString();
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "a.jpg", frame->encoded));
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "broken.jpg", "not a JPEG"));
  FrameOptions fo;
  fo.roi = DefaultRegionOfInterest(fo.calibration.aruco);

  auto inputs_for = [&] {
    std::vector<FrameInput> in(5);
    in[0].path = dir / "a.jpg";
    in[0].label = "file";
    in[1].image = frame->image.clone();  // A decoded (video) frame.
    in[1].where = "clip.mp4 frame 17";
    in[2].path = dir / "broken.jpg";
    in[3].path = dir / "missing.jpg";
    in[4].where = "clip2.mp4";
    in[4].error = DataError("clip2.mp4: cannot read frames from the video");
    return in;
  };
  for (int jobs : {1, 3}) {
    std::vector<FrameInput> inputs = inputs_for();
    FrameBatchOptions batch;
    batch.jobs = jobs;
    batch.overlay_width_px = 400;
    batch.thumbnail_width_px = 120;
    std::mutex m;
    std::multiset<std::size_t> called;
    std::set<std::size_t> with_overlay;
    const auto results = AnalyzeFrames(
        inputs, fo, batch, [&](std::size_t i, const cv::Mat& overlay, const FrameResult& r) {
          std::lock_guard<std::mutex> lock(m);
          called.insert(i);
          if (!overlay.empty()) {
            with_overlay.insert(i);
            EXPECT_EQ(overlay.cols, 400);
          }
          // The writer's failure becomes the frame's status when it was ok.
          return i == 0 && r.status.ok() ? IoError("a.jpg: disk full") : Status::Ok();
        });
    ASSERT_EQ(results.size(), 5u);
    EXPECT_EQ(called, (std::multiset<std::size_t>{0, 1, 2, 3, 4}));
    EXPECT_EQ(with_overlay, (std::set<std::size_t>{0, 1}));  // The two that could be read.
    EXPECT_EQ(results[0].status.message(), "a.jpg: disk full");
    ASSERT_TRUE(results[0].summary.rupture.has_value());
    ASSERT_TRUE(results[1].status.ok()) << results[1].status.ToString();
    EXPECT_NEAR(results[1].summary.rupture->area_mm2 / frame->true_area_mm2, 1.0, 0.01);
    // The same frame gives the same numbers, from the file or decoded.
    EXPECT_EQ(results[0].summary.rupture->area_mm2, results[1].summary.rupture->area_mm2);
    EXPECT_EQ(results[1].thumbnail.cols, 120);
    EXPECT_NE(results[2].status.message().find("broken.jpg"), std::string::npos)
        << results[2].status.ToString();
    EXPECT_NE(results[3].status.message().find("missing.jpg"), std::string::npos)
        << results[3].status.ToString();
    EXPECT_EQ(results[4].status.message(), "clip2.mp4: cannot read frames from the video");
    EXPECT_TRUE(results[4].thumbnail.empty());
    EXPECT_TRUE(inputs[1].image.empty());  // Released once done.
  }
}

TEST(FrameBatchTest, AnalysisFailureCarriesTheFrameName) {
  std::vector<FrameInput> inputs(1);
  inputs[0].image = cv::Mat(400, 600, CV_8UC3, cv::Scalar(200, 200, 200));  // No board.
  inputs[0].where = "run7/f2.jpg";
  FrameOptions fo;
  fo.roi = DefaultRegionOfInterest(fo.calibration.aruco);
  const auto results = AnalyzeFrames(inputs, fo, FrameBatchOptions{});
  ASSERT_EQ(results.size(), 1u);
  EXPECT_FALSE(results[0].status.ok());
  EXPECT_EQ(results[0].status.message().rfind("run7/f2.jpg: ", 0), 0u)
      << results[0].status.ToString();
  EXPECT_FALSE(results[0].summary.status.ok());
  FrameBatchOptions bad;
  bad.jobs = 0;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
}

}  // namespace
}  // namespace soilbin::imaging
