// The camera calibration named in the session manifest (acquisition.camera_calibration): a small
// synthetic session whose frames are taken through a barrel lens with known coefficients
// (k1 -0.08, k2 0.02) and cavities towards the frame's edges, where the lens bends the board
// most. Processed with the lens file, every run's area must be within 0.5 % of the true cavity;
// without it the same frames are off by more (the distortion's effect, measured, not assumed).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "session_test_util.h"
#include "soilbin/core/file_util.h"
#include "soilbin/imaging/board.h"
#include "soilbin/imaging/synthetic.h"
#include "soilbin/processing/session_processing.h"
#include "soilbin/synth/session.h"
#include "test_util.h"

namespace soilbin::processing {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

struct LensSession {
  fs::path dir;
  std::map<std::string, double> true_area_mm2;  // By run id.
};

// Two runs (logs from soilbin's session generator); their frames replaced by 1200 x 800 frames
// through the barrel lens, the cavity 70 mm left and right of the board centre; the true camera
// written to camera/lens.json (what calibrate-camera recovers is tested in tests/imaging).
LensSession WriteLensSession(const ScratchDir& scratch) {
  LensSession out;
  out.dir = scratch / "session";
  synth::SessionSynthOptions o;
  o.replicates = 1;
  o.frame_width_px = 640;
  o.frame_height_px = 480;
  o.session_id = "lens";
  const std::vector<synth::ConditionTruth> c = {{350, 100, 108.3, 3.8, 2385.6, 142.5},
                                                {450, 150, 108.7, 3.2, 3845.3, 162.9}};
  EXPECT_TRUE(synth::WriteSyntheticSession(out.dir, c, o).ok());
  const auto m = LoadSession(out.dir);
  EXPECT_TRUE(m.ok()) << m.status().ToString();
  if (!m.ok()) return out;
  imaging::CameraModel camera;
  for (std::size_t i = 0; i < m->runs.size(); ++i) {
    imaging::SyntheticFrameOptions so;
    so.width_px = 1200;
    so.height_px = 800;
    so.look_at_z_mm = -25;
    so.yaw_deg = i == 0 ? 14 : -11;
    so.pitch_deg = i == 0 ? -6 : 4;
    so.rupture_center_x_mm = i == 0 ? -70 : 70;
    so.rupture_half_width_mm = 50;
    so.rupture_depth_mm = 60;
    so.seed = 40 + static_cast<std::uint32_t>(i);
    imaging::ApplySyntheticCase(imaging::SyntheticCase::kBarrel, &so);
    auto frame = imaging::RenderSyntheticFrame(so);
    EXPECT_TRUE(frame.ok()) << frame.status().ToString();
    if (!frame.ok()) return out;
    EXPECT_EQ(m->runs[i].frames.size(), 1u);
    EXPECT_TRUE(WriteFileAtomically(m->runs[i].frames.at(0), frame->encoded).ok());
    out.true_area_mm2[m->runs[i].id] = frame->true_area_mm2;
    camera = frame->camera;
  }
  EXPECT_TRUE(WriteFileAtomically(out.dir / "camera/lens.json", CameraModelToJson(camera)).ok());
  return out;
}

// The manifest with `line` added under `acquisition:`.
void AddAcquisitionLine(const fs::path& session, const std::string& line) {
  std::string yaml = ReadFileToString(session / "session.yaml").value();
  const auto p = yaml.find("acquisition:\n");
  ASSERT_NE(p, std::string::npos);
  yaml.insert(p + 13, "  " + line + "\n");
  SOILBIN_ASSERT_OK(WriteFileAtomically(session / "session.yaml", yaml));
}

ProcessOptions Options() {
  ProcessOptions o = FastOptions();
  o.px_per_mm = 2.0;  // The default grid: the lens effect is a fraction of a percent.
  return o;
}

TEST(SessionCameraCalibrationTest, FramesAreUndistortedBeforeTheHomography) {
  ScratchDir scratch;
  const LensSession lens = WriteLensSession(scratch);
  ASSERT_EQ(lens.true_area_mm2.size(), 2u);
  // Without the calibration first, then with it (the same frames).
  const auto plain = ProcessSession(lens.dir, scratch / "plain", Options());
  ASSERT_TRUE(plain.ok()) << plain.status().ToString();
  AddAcquisitionLine(lens.dir, "camera_calibration: camera/lens.json");
  const auto m = LoadSession(lens.dir);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->acquisition.camera_calibration, lens.dir / "camera/lens.json");
  const auto f = FrameOptionsFor(*m, Options());
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  ASSERT_TRUE(f->calibration.camera.has_value());
  EXPECT_NEAR(f->calibration.camera->distortion[0], imaging::kBarrelK1, 1e-12);
  EXPECT_NE(SettingsJson(*m, Options()).find("\"camera_calibration\":\"camera/lens.json\""),
            std::string::npos);
  const auto corrected = ProcessSession(lens.dir, scratch / "lens", Options());
  ASSERT_TRUE(corrected.ok()) << corrected.status().ToString();
  const Rows with = ReadRows(scratch / "lens/runs.csv", {"run_id"});
  const Rows without = ReadRows(scratch / "plain/runs.csv", {"run_id"});
  for (const auto& [id, truth] : lens.true_area_mm2) {
    ASSERT_EQ(with.at(id).at("status"), "ok") << id << ": " << with.at(id).at("note");
    const double e_with = std::stod(with.at(id).at("rupture_mm2")) / truth - 1;
    std::printf("%s: true %.1f mm2, with the lens %+.3f %%\n", id.c_str(), truth, 100 * e_with);
    EXPECT_LT(std::abs(e_with), 0.005) << id;
    // Without the lens the bent board is either noticed (its marker corners no longer fit the
    // board: flagged) or the area is further off than with the lens; never as good silently.
    if (without.at(id).at("status") == "ok") {
      const double e_without = std::stod(without.at(id).at("rupture_mm2")) / truth - 1;
      std::printf("%s: without the lens %+.3f %%\n", id.c_str(), 100 * e_without);
      EXPECT_GT(std::abs(e_without), std::abs(e_with) + 0.002) << id;
    } else {
      std::printf("%s: without the lens: %s\n", id.c_str(), without.at(id).at("note").c_str());
      EXPECT_NE(without.at(id).at("note").find("poor-board-fit"), std::string::npos) << id;
    }
  }
}

TEST(SessionCameraCalibrationTest, MissingCalibrationFileStopsEveryRunWithTheKey) {
  ScratchDir scratch;
  const LensSession lens = WriteLensSession(scratch);
  AddAcquisitionLine(lens.dir, "camera_calibration: camera/g7x.json");
  const auto s = ProcessSession(lens.dir, scratch / "out", FastOptions());
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->ok, 0);
  EXPECT_EQ(s->failed, 2);
  for (const auto& r : s->runs) {
    EXPECT_NE(r.note.find("camera/g7x.json"), std::string::npos) << r.note;
  }
  bool named = false;
  for (const auto& p : s->problems) {
    named |= p.message.find("acquisition.camera_calibration") != std::string::npos;
  }
  EXPECT_TRUE(named);
}

TEST(SessionCameraCalibrationTest, BrokenCalibrationFileIsAnErrorNamingIt) {
  ScratchDir scratch;
  const LensSession lens = WriteLensSession(scratch);
  SOILBIN_ASSERT_OK(WriteFileAtomically(lens.dir / "camera/lens.json", "{\"camera_matrix\": 3}"));
  AddAcquisitionLine(lens.dir, "camera_calibration: camera/lens.json");
  const auto s = ProcessSession(lens.dir, scratch / "out", FastOptions());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("acquisition.camera_calibration"), std::string::npos)
      << s.status().ToString();
  EXPECT_NE(s.status().message().find("lens.json"), std::string::npos) << s.status().ToString();
}

TEST(SessionCameraCalibrationTest, ThreeMarkersSufficeByDefaultAsInTheRuptureTool) {
  ScratchDir scratch;
  const LensSession lens = WriteLensSession(scratch);
  std::string yaml = ReadFileToString(lens.dir / "session.yaml").value();
  const auto p = yaml.find("    min_markers: ");
  if (p != std::string::npos) yaml.erase(p, yaml.find('\n', p) - p + 1);
  SOILBIN_ASSERT_OK(WriteFileAtomically(lens.dir / "session.yaml", yaml));
  const auto m = LoadSession(lens.dir);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  const auto f = FrameOptionsFor(*m, {});
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  EXPECT_EQ(f->calibration.aruco.min_markers, 3);
  EXPECT_EQ(f->calibration.aruco.min_markers, imaging::ArucoLayout{}.min_markers);
}

}  // namespace
}  // namespace soilbin::processing
