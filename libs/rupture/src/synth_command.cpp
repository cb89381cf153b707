#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/progress.h"
#include "soilbin/core/strings.h"
#include "soilbin/imaging/frame.h"
#include "soilbin/imaging/sharpness.h"
#include "soilbin/imaging/synthetic.h"
#include "soilbin/rupture/commands.h"
#include "soilbin/rupture/settings.h"

namespace soilbin::rupture {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Checkerboard or ChArUco frames through the barrel lens of the `barrel` case, for
// calibrate-camera.
Status WriteCameraFrames(const SynthFlags& f, const fs::path& dir) {
  imaging::SyntheticCameraSetOptions o;
  const auto target = imaging::CalibrationTargetFromString(f.camera_board);
  if (!target) {
    return InvalidArgumentError(
        fmt::format("--camera-board: expected checkerboard or charuco, got '{}'", f.camera_board));
  }
  o.target = *target;
  o.count = f.camera_frames;
  o.width_px = f.width;
  o.height_px = f.height;
  o.pose_seed = f.seed * 7u + 3u;
  o.frame_seed = f.seed * 100u;
  int i = 0;
  for (const imaging::SyntheticFrameOptions& so : imaging::SyntheticCameraFrameSet(o)) {
    SOILBIN_ASSIGN_OR_RETURN(imaging::SyntheticFrame frame, imaging::RenderSyntheticFrame(so));
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(
        dir / fmt::format("{}_{:02d}.jpg",
                          o.target == imaging::CalibrationTarget::kCharuco ? "charuco" : "checker",
                          ++i),
        frame.encoded));
  }
  return Status::Ok();
}

Result<std::vector<imaging::SyntheticCase>> ParseCases(const std::string& list) {
  std::vector<imaging::SyntheticCase> cases;
  for (std::string_view name : Split(list, ',')) {
    if (Trim(name) == "all") {
      for (auto k : imaging::AllSyntheticCases()) cases.push_back(k);
      continue;
    }
    const auto c = imaging::SyntheticCaseFromString(Trim(name));
    if (!c) {
      std::string all;
      for (auto k : imaging::AllSyntheticCases())
        all += (all.empty() ? "" : ", ") + std::string(imaging::ToString(k));
      return InvalidArgumentError(
          fmt::format("--cases: unknown case '{}' (expected 'all' or a list of: {})", name, all));
    }
    cases.push_back(*c);
  }
  if (cases.empty()) cases.push_back(imaging::SyntheticCase::kClean);
  return cases;
}

}  // namespace

Status RunSynth(const SynthFlags& f) {
  if (f.count < 1 || f.count > 1000) return InvalidArgumentError("--count must be 1..1000");
  if (!(f.area_min > 0) || !(f.area_max >= f.area_min)) {
    return InvalidArgumentError("--area-min and --area-max must satisfy 0 < min <= max");
  }
  if (!(f.max_tilt_deg >= 0 && f.max_tilt_deg <= 30)) {
    return InvalidArgumentError("--max-tilt-deg must be in [0, 30]");
  }
  if (f.format != "jpg" && f.format != "png") {
    return InvalidArgumentError("--format: expected jpg or png");
  }
  if (f.camera_frames < 0 || f.camera_frames > 100) {
    return InvalidArgumentError("--camera-frames must be 0..100");
  }
  imaging::SyntheticSetOptions set;
  SOILBIN_ASSIGN_OR_RETURN(set.cases, ParseCases(f.cases));
  set.count = f.count;
  set.width_px = f.width;
  set.height_px = f.height;
  set.seed = f.seed;
  set.max_tilt_deg = f.max_tilt_deg;
  set.area_min_mm2 = f.area_min;
  set.area_max_mm2 = f.area_max;
  set.jpeg_quality = f.format == "jpg" ? f.jpeg_quality : 0;
  std::string error;
  if (!set.IsValid(&error)) return InvalidArgumentError(error);
  const fs::path out(f.output_dir);
  std::string truth =
      "frame,file,case,true_area_mm2,true_width_mm,true_depth_mm,yaw_deg,pitch_deg,roll_deg,"
      "distance_mm,light_gradient,jpeg_quality,seed\n";
  std::vector<cv::Mat> video_frames;
  ProgressBar progress(f.count, "frames");
  int i = 0;
  for (const imaging::SyntheticSetFrame& sf : imaging::SyntheticFrameSet(set)) {
    const imaging::SyntheticFrameOptions& so = sf.options;
    SOILBIN_ASSIGN_OR_RETURN(imaging::SyntheticFrame frame, imaging::RenderSyntheticFrame(so));
    const std::string name = fmt::format("{}_{:03d}", f.prefix, ++i);
    const std::string file = name + "." + f.format;
    if (f.format == "jpg") {
      SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(out / file, frame.encoded));
    } else {
      SOILBIN_RETURN_IF_ERROR(imaging::WriteImageAtomically(out / file, frame.image));
    }
    truth += fmt::format("{},{},{},{:.3f},{:.3f},{:.3f},{:.2f},{:.2f},{:.2f},{:.1f},{:.3f},{},{}\n",
                         name, file, imaging::ToString(sf.the_case), frame.true_area_mm2,
                         frame.true_width_mm, frame.true_depth_mm, so.yaw_deg, so.pitch_deg,
                         so.roll_deg, so.distance_mm, so.light_gradient, so.jpeg_quality, so.seed);
    if (!f.video.empty() && i == 1) {
      // 2 s of video of the first scene: camera shake blurs all but a few frames.
      for (int k = 0; k < 60; ++k) {
        const double blur = (k == 17 || k == 44) ? 0.0 : 1.5 + (k % 7) * 0.4;
        cv::Mat v = frame.image.clone();
        if (blur > 0) v = imaging::MotionBlur(v, blur * 4);
        video_frames.push_back(v);
      }
    }
    progress.Advance();
  }
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(out / "truth.csv", truth));
  Settings s;
  s.frame.roi = imaging::DefaultRegionOfInterest(s.frame.calibration.aruco);
  json settings = SettingsToJson(s);
  settings["description"] =
      "Settings for frames written by soilbin-rupture synth (default board layout).";
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(out / "settings.json", settings.dump(2) + "\n"));
  if (!f.video.empty()) {
    SOILBIN_RETURN_IF_ERROR(imaging::WriteMjpegVideoAtomically(f.video, video_frames, 30.0));
  }
  if (f.camera_frames > 0) SOILBIN_RETURN_IF_ERROR(WriteCameraFrames(f, out / "camera"));
  LogInfo("{} synthetic frame(s), truth.csv and settings.json in {}", f.count, out.string());
  return Status::Ok();
}

}  // namespace soilbin::rupture
