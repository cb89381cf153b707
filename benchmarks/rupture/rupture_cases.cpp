// The issue-23 validation set: synthetic frames with the hard cases mixed in (clipped and hidden
// markers, undercut walls, barrel distortion, motion blur, crumbs, side light, a dark board),
// camera up to 20 degrees off square, four DICT_4X4_50 markers. Every frame must come out
// within 1 % of its true area or be flagged (or fail) with the reason; none silently off by
// more than 1 %.
//
//   rupture_cases [--count 40] [--width 5472 --height 3648] [--seed 23] [--csv out.csv]
//                 [--first N --last M]   (only frames N..M of the same set, to split a run)
//
// Every frame is taken through the same barrel lens (k1 -0.08, k2 0.02) and analysed with the
// camera model that CalibrateCamera finds from 8 synthetic checkerboard frames taken through
// it; the frames of the `barrel` case are also analysed without it (the distortion's effect).
// Prints one line per frame and the summary; exits 1 when a frame is silently off.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "soilbin/core/file_util.h"
#include "soilbin/imaging/frame.h"
#include "soilbin/imaging/synthetic.h"

using namespace soilbin::imaging;

int main(int argc, char** argv) {
  int count = 40, width = 5472, height = 3648;
  int first = 1, last = 1 << 30;  // Analyse only frames first..last (the set is the same).
  std::uint32_t seed = 23;
  std::string csv_path;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--count")
      count = std::atoi(argv[i + 1]);
    else if (a == "--width")
      width = std::atoi(argv[i + 1]);
    else if (a == "--height")
      height = std::atoi(argv[i + 1]);
    else if (a == "--seed")
      seed = static_cast<std::uint32_t>(std::atoi(argv[i + 1]));
    else if (a == "--csv")
      csv_path = argv[i + 1];
    else if (a == "--first")
      first = std::atoi(argv[i + 1]);
    else if (a == "--last")
      last = std::atoi(argv[i + 1]);
  }
  SetInternalThreads(0);

  // Camera calibration through the barrel lens.
  SyntheticCameraSetOptions cs;
  cs.width_px = width;
  cs.height_px = height;
  cs.pose_seed = seed * 7;
  cs.frame_seed = seed * 7;
  std::vector<cv::Mat> cal_frames;
  std::vector<std::string> names;
  for (const SyntheticFrameOptions& so : SyntheticCameraFrameSet(cs)) {
    auto f = RenderSyntheticFrame(so);
    SOILBIN_CHECK(f.ok()) << f.status().ToString();
    names.push_back(fmt::format("cal{}", cal_frames.size()));
    cal_frames.push_back(f->image);
  }
  CameraCalibrationOptions co;
  co.board.inner_corners_x = kSyntheticCheckerCornersX;
  co.board.inner_corners_y = kSyntheticCheckerCornersY;
  co.board.square_mm = kSyntheticCheckerSquareMm;
  auto cam = CalibrateCamera(cal_frames, names, co);
  SOILBIN_CHECK(cam.ok()) << cam.status().ToString();
  std::printf("camera: %d frames, RMS %.3f px, k1 %.4f (true %.4f), k2 %.4f (true %.4f)\n",
              cam->camera.frames_used, cam->camera.reprojection_rms_px, cam->camera.distortion[0],
              kBarrelK1, cam->camera.distortion[1], kBarrelK2);
  for (const auto& n : cam->notes) std::printf("  %s\n", n.c_str());

  // The set of `synth --cases all`, pitch up to 12 degrees, 0.95-1.2 m, every frame through
  // the barrel lens: one camera for the whole set, as in the lab.
  SyntheticSetOptions set;
  set.count = count;
  set.width_px = width;
  set.height_px = height;
  set.seed = seed;
  set.max_tilt_deg = 20;
  set.pitch_fraction = 0.6;
  set.distance_min_mm = 950;
  set.distance_range_mm = 250;
  set.light_range = 0.3;
  set.area_max_mm2 = 11000;
  set.jpeg_quality = 90;
  set.cases = AllSyntheticCases();
  set.barrel_lens = true;
  const std::vector<SyntheticSetFrame> frames = SyntheticFrameSet(set);
  std::string csv =
      "frame,case,yaw_deg,pitch_deg,true_area_mm2,area_mm2,error_pct,status,flags,notes,"
      "area_uncorrected_mm2,error_uncorrected_pct,seconds\n";
  int ok_within = 0, flagged = 0, failed = 0, silent = 0;
  double worst_ok = 0.0;
  for (int i = 0; i < count; ++i) {
    if (i + 1 < first || i + 1 > last) continue;
    const SyntheticCase c = frames[static_cast<std::size_t>(i)].the_case;
    const SyntheticFrameOptions& so = frames[static_cast<std::size_t>(i)].options;
    auto frame = RenderSyntheticFrame(so);
    SOILBIN_CHECK(frame.ok()) << frame.status().ToString();
    FrameOptions fo;
    fo.roi = DefaultRegionOfInterest(fo.calibration.aruco);
    FrameOptions fo_cam = fo;
    fo_cam.calibration.camera = cam->camera;
    const bool lens = c == SyntheticCase::kBarrel;
    // Every frame is analysed as the lab would: with the lens calibration.
    const SyntheticCheck check = CheckSyntheticFrame(*frame, fo_cam);
    const FrameSummary& s = check.summary;
    double unc_area = std::nan(""), unc_err = std::nan("");
    if (lens) {
      const SyntheticCheck u = CheckSyntheticFrame(*frame, fo);
      unc_area = u.area_mm2;
      unc_err = 100 * u.area_error;
    }
    const double a = check.area_mm2;
    const double err = 100 * check.area_error;
    std::string flags;
    for (auto f : s.flags) flags += std::string(flags.empty() ? "" : " ") + ToString(f);
    std::string notes;
    for (const auto& n : s.notes) notes += (notes.empty() ? "" : " | ") + n;
    const std::string status = ToString(check.verdict);
    switch (check.verdict) {
      case SyntheticVerdict::kWithin:
        ++ok_within;
        worst_ok = std::max(worst_ok, std::abs(err));
        break;
      case SyntheticVerdict::kSilentlyOff:
        ++silent;
        break;
      case SyntheticVerdict::kFlagged:
        ++flagged;
        break;
      case SyntheticVerdict::kError:
        ++failed;
        break;
    }
    std::printf("%2d %-15s yaw %+5.1f pitch %+5.1f A %7.0f err %+6.2f %% %-12s %s%s%s\n", i + 1,
                ToString(c), so.yaw_deg, so.pitch_deg, frame->true_area_mm2, err, status.c_str(),
                flags.c_str(), lens ? fmt::format(" (uncorrected {:+.2f} %)", unc_err).c_str() : "",
                s.status.ok() ? "" : (" : " + s.status.message().substr(0, 160)).c_str());
    csv +=
        fmt::format("{},{},{:.2f},{:.2f},{:.2f},{:.2f},{:.3f},{},{},\"{}\",{:.2f},{:.3f},{:.3f}\n",
                    i + 1, ToString(c), so.yaw_deg, so.pitch_deg, frame->true_area_mm2, a, err,
                    status, flags, notes, unc_area, unc_err, s.seconds);
  }
  std::printf(
      "\n%d frames: %d within 1 %% (worst %.2f %%), %d flagged, %d failed with an error, %d "
      "silently off by more than 1 %%\n",
      ok_within + flagged + failed + silent, ok_within, worst_ok, flagged, failed, silent);
  if (!csv_path.empty()) {
    auto st = soilbin::WriteFileAtomically(csv_path, csv);
    if (!st.ok()) std::fprintf(stderr, "%s\n", st.ToString().c_str());
  }
  return silent == 0 ? 0 : 1;
}
