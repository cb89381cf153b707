#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/imaging/board.h"
#include "soilbin/imaging/frame.h"
#include "soilbin/imaging/sharpness.h"
#include "soilbin/rupture/commands.h"

namespace soilbin::rupture {

namespace fs = std::filesystem;

Status RunCalibrateCamera(const CameraFlags& f) {
  if (f.inputs.empty()) return InvalidArgumentError("no calibration board frames or folders given");
  imaging::CameraCalibrationOptions o;
  const auto target = imaging::CalibrationTargetFromString(f.board);
  if (!target) {
    return InvalidArgumentError(
        fmt::format("--board: expected checkerboard or charuco, got '{}'", f.board));
  }
  o.target = *target;
  o.charuco.squares_x = f.squares_x;
  o.charuco.squares_y = f.squares_y;
  o.charuco.square_mm = f.square_mm;
  o.charuco.marker_mm = f.marker_mm > 0 ? f.marker_mm : 0.75 * f.square_mm;
  o.board.inner_corners_x = f.inner_x;
  o.board.inner_corners_y = f.inner_y;
  o.board.square_mm = f.square_mm;
  o.fit_k3 = f.fit_k3;
  std::string error;
  if (!o.IsValid(&error)) return InvalidArgumentError(error);
  std::vector<fs::path> files;
  for (const auto& in : f.inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<fs::path> d;
      for (const auto& e : fs::directory_iterator(in, ec)) {
        if (e.is_regular_file() && imaging::IsImagePath(e.path())) d.push_back(e.path());
      }
      std::sort(d.begin(), d.end());
      files.insert(files.end(), d.begin(), d.end());
    } else {
      files.emplace_back(in);
    }
  }
  std::vector<cv::Mat> images;
  std::vector<std::string> names;
  for (const auto& p : files) {
    auto img = imaging::ReadImage(p);
    if (!img.ok()) {
      LogError("{}", img.status().ToString());
      continue;
    }
    images.push_back(std::move(*img));
    names.push_back(p.string());
  }
  SOILBIN_ASSIGN_OR_RETURN(imaging::CameraCalibrationSummary cal,
                           imaging::CalibrateCamera(images, names, o));
  for (const auto& n : cal.notes) LogWarning("{}", n);
  const auto& c = cal.camera;
  LogInfo(
      "camera {} x {} px from {} frames: fx {:.1f} fy {:.1f} px, centre ({:.1f}, {:.1f}), k1 "
      "{:.5f} k2 {:.5f} p1 {:.5f} p2 {:.5f} k3 {:.5f}, reprojection RMS {:.3f} px",
      c.image_width_px, c.image_height_px, c.frames_used, c.camera_matrix(0, 0),
      c.camera_matrix(1, 1), c.camera_matrix(0, 2), c.camera_matrix(1, 2), c.distortion[0],
      c.distortion[1], c.distortion[2], c.distortion[3], c.distortion[4], c.reprojection_rms_px);
  for (std::size_t i = 0; i < cal.per_frame_rms_px.size(); ++i) {
    LogDebug("frame {}: RMS {:.3f} px", i + 1, cal.per_frame_rms_px[i]);
  }
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(f.output, imaging::CameraModelToJson(c)));
  LogInfo("wrote {}; name it in the settings as \"camera_calibration\"", f.output);
  return Status::Ok();
}

}  // namespace soilbin::rupture
