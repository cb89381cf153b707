// The profile board: its printed targets, the camera-to-board homography, and rectification of
// the board plane into a millimetre grid.
//
// Board coordinates (mm): x lateral, positive to the right as seen by the camera; z up. For the
// ArUco board (DICT_4X4_50) the marker centres are
//     id 0 (-dx/2, dy)    id 1 (+dx/2, dy)
//     id 3 (-dx/2, 0)     id 2 (+dx/2, 0)
// so the origin is midway between the two bottom markers; the soil lies at z < 0. For the
// checkerboard the origin is the middle of the bottom row of inner corners. For a manual scale
// the origin is a chosen pixel and the image is taken as square to the board.
//
// The homography H maps board (x, z, 1) to image (u, v, 1) up to scale; it is estimated by least
// squares from every detected corner (16 for four markers), so a camera up to ~20 degrees off
// square, or at any distance, still measures in mm. The RMS reprojection error of the corners
// is reported; a large one means the settings' layout does not match the printed board.
//
// OpenCV types appear here because images are this library's API.
#ifndef SOILBIN_IMAGING_BOARD_H_
#define SOILBIN_IMAGING_BOARD_H_

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::imaging {

enum class CalibrationMethod { kAruco, kCheckerboard, kManualScale };
const char* ToString(CalibrationMethod m);
std::optional<CalibrationMethod> CalibrationMethodFromString(std::string_view s);
// "aruco", "checkerboard", "scale".

struct ArucoLayout {
  double marker_side_mm = 50.0;  // Black square side, without the white quiet zone.
  double marker_dx_mm = 500.0;   // Horizontal distance between marker centres (0-1, 3-2).
  double marker_dy_mm = 150.0;   // Vertical distance between marker centres (0-3, 1-2).
  int min_markers = 4;           // 3 is enough for a homography; fewer is an error.
  // Detection runs on a copy scaled to at most this many pixels wide; corners are then refined
  // at full resolution. 0 disables the downscale.
  int detect_max_width_px = 1800;

  // Board coordinates of the marker's corners in ArUco order (TL, TR, BR, BL).
  std::vector<cv::Point2d> CornersMm(int id) const;
  bool IsValid(std::string* error) const;
};

struct CheckerboardLayout {
  int inner_corners_x = 9;  // Inner corners per row.
  int inner_corners_y = 6;  // Inner corners per column.
  double square_mm = 25.0;
  bool IsValid(std::string* error) const;
};

struct ManualScale {
  double mm_per_px = 0.0;
  // Pixel of the board origin; negative means the image centre.
  double origin_u_px = -1.0;
  double origin_v_px = -1.0;
  bool IsValid(std::string* error) const;
};

struct CalibrationOptions {
  CalibrationMethod method = CalibrationMethod::kAruco;
  ArucoLayout aruco;
  CheckerboardLayout checkerboard;
  ManualScale scale;
  // Corners farther than this from the fitted homography mean a wrong layout (an error).
  double max_reprojection_rms_px = 4.0;
  bool IsValid(std::string* error) const;
};

struct DetectedMarker {
  int id = -1;
  std::vector<cv::Point2f> corners;  // Image pixels, TL TR BR BL.
};

struct BoardCalibration {
  CalibrationMethod method = CalibrationMethod::kAruco;
  cv::Matx33d image_from_board = cv::Matx33d::eye();  // (x_mm, z_mm, 1) -> (u, v, 1).
  std::vector<DetectedMarker> markers;                // ArUco only: all detected, any id.
  std::vector<cv::Point2f> checkerboard_corners;      // Checkerboard only.
  double reprojection_rms_px = 0.0;
  double mm_per_px = 0.0;  // Local scale at the board origin (mean of x and z directions).

  cv::Point2d ImageFromBoard(double x_mm, double z_mm) const;
  cv::Point2d BoardFromImage(double u_px, double v_px) const;
};

// Finds the board targets in a BGR or grey image. Errors (kNotFound) name the ids that were
// seen and the ones expected; a layout that does not fit the detected corners is kDataError.
Result<BoardCalibration> CalibrateBoard(const cv::Mat& image, const CalibrationOptions& options);

// The rectangle of the board plane to analyse, in board mm; z_top_mm > z_bottom_mm.
struct RegionOfInterest {
  double x_min_mm = -300.0;
  double x_max_mm = 300.0;
  double z_top_mm = -35.0;
  double z_bottom_mm = -330.0;
  bool IsValid(std::string* error) const;
};

// The ROI resampled on a square grid of `px_per_mm`: pixel (c, r) has its centre at
//   x = x_min_mm + (c + 0.5) / px_per_mm,   z = z_top_mm - (r + 0.5) / px_per_mm.
struct RectifiedBoard {
  cv::Mat bgr;    // CV_8UC3.
  cv::Mat valid;  // CV_8U, 255 where the pixel maps inside the photograph.
  double px_per_mm = 2.0;
  RegionOfInterest roi;

  double XAt(double col) const { return roi.x_min_mm + (col + 0.5) / px_per_mm; }
  double ZAt(double row) const { return roi.z_top_mm - (row + 0.5) / px_per_mm; }
};

Result<RectifiedBoard> RectifyBoard(const cv::Mat& image, const BoardCalibration& calibration,
                                    const RegionOfInterest& roi, double px_per_mm);

}  // namespace soilbin::imaging

#endif  // SOILBIN_IMAGING_BOARD_H_
