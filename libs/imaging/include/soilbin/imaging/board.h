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
// Marker quality (ArUco): a marker whose corners lie within half a marker cell (side / 12, half
// its quiet zone) of the image border, whose four corners do not fit a square seen by a camera (RMS
// residual of the best affine image of a square above `max_square_residual` of its side: a
// corner hidden or clipped), or, of four markers that fit poorly together, the one without
// which the other three fit well (and at least twice as well), is dropped with a note; three
// markers (12 corners) still determine the homography. The fit is *poor* when its RMS exceeds
// max(poor_fit_floor_px, max_relative_rms x marker side px), about 8 x what clean frames give
// (docs/soilbin-rupture.md); the frame is then flagged with the number (see frame.h), never
// silently used.
//
// Lens distortion: with a CameraModel (from CalibrateCamera) the detected corners are
// undistorted before the homography is fitted, so H maps board mm to *ideal* (distortion-free)
// pixels; ImageFromBoard / BoardFromImage include the distortion, and RectifyBoard samples the
// photograph through it (the same as undistorting the frame first, done on the grid only).
//
// OpenCV types appear here because images are this library's API.
#ifndef SOILBIN_IMAGING_BOARD_H_
#define SOILBIN_IMAGING_BOARD_H_

#include <array>
#include <filesystem>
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
  // 3 (12 corners) is enough for the homography, so a marker dropped for its quality (see
  // below) or hidden does not lose the frame; 4 demands all. Fewer is an error.
  int min_markers = 3;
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

// A ChArUco camera-calibration board (OpenCV's aruco module): squares_x x squares_y squares,
// the top-left one black, a DICT_4X4_50 marker (ids 0, 1, ... row by row) in every white square,
// so every inner corner is identified by the markers around it: a board partly outside the frame
// or partly hidden still calibrates, unlike a plain checkerboard. squares_x * squares_y / 2 <= 50.
struct CharucoLayout {
  int squares_x = 12;
  int squares_y = 8;
  double square_mm = 40.0;
  double marker_mm = 30.0;
  bool IsValid(std::string* error) const;
};

// The printed target of the camera calibration.
enum class CalibrationTarget { kCheckerboard, kCharuco };
const char* ToString(CalibrationTarget t);  // "checkerboard", "charuco"
std::optional<CalibrationTarget> CalibrationTargetFromString(std::string_view s);

struct ManualScale {
  double mm_per_px = 0.0;
  // Pixel of the board origin; negative means the image centre.
  double origin_u_px = -1.0;
  double origin_v_px = -1.0;
  bool IsValid(std::string* error) const;
};

// A pinhole camera with OpenCV's radial-tangential lens distortion. With normalised ideal
// coordinates (x, y) = ((u - cx) / fx, (v - cy) / fy) and r^2 = x^2 + y^2 the observed point is
//   x_d = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2)
//   y_d = y (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y^2) + 2 p2 x y
// (k1 < 0: barrel distortion), then (u_d, v_d) = (fx x_d + cx, fy y_d + cy).
struct CameraModel {
  int image_width_px = 0;
  int image_height_px = 0;
  cv::Matx33d camera_matrix = cv::Matx33d::eye();
  std::array<double, 5> distortion{};  // k1, k2, p1, p2, k3.
  double reprojection_rms_px = 0.0;    // Of the calibration that produced it (0: unknown).
  int frames_used = 0;

  bool IsValid(std::string* error) const;
  cv::Point2d Distort(const cv::Point2d& ideal_px) const;
  // Inverse of Distort by fixed-point iteration (converges for the distortion of real lenses).
  cv::Point2d Undistort(const cv::Point2d& observed_px) const;
  // The same camera for a frame of another size with the same aspect (scaled camera matrix);
  // an error when the aspect differs (a crop, or another camera).
  Result<CameraModel> ForImageSize(int width_px, int height_px) const;
};

// The camera calibration file (JSON, data_schema/camera_calibration.schema.json).
Result<CameraModel> ReadCameraModel(const std::filesystem::path& path);
std::string CameraModelToJson(const CameraModel& camera);

struct MarkerQualityOptions {
  // A marker must keep this many marker cells (side / 6) from the image border.
  double border_margin_cells = 0.5;
  // RMS residual of the best affine image of a square through the four corners, over the side.
  double max_square_residual = 0.03;
  // With four markers whose fit is poor (or above this fraction of the side), the marker whose
  // removal leaves the best three is dropped when those fit well and at least twice as well.
  double max_outlier_fraction = 0.015;
  // The fit is poor (the frame is flagged) above max(poor_fit_floor_px, max_relative_rms x the
  // mean marker side in px).
  double max_relative_rms = 0.0025;
  double poor_fit_floor_px = 0.6;
  bool IsValid(std::string* error) const;
};

struct CalibrationOptions {
  CalibrationMethod method = CalibrationMethod::kAruco;
  ArucoLayout aruco;
  CheckerboardLayout checkerboard;
  ManualScale scale;
  MarkerQualityOptions marker_quality;
  // Corners farther than this from the fitted homography mean a wrong layout (an error).
  double max_reprojection_rms_px = 4.0;
  // The lens, when calibrated (CalibrateCamera); scaled to the frame's size.
  std::optional<CameraModel> camera;
  bool IsValid(std::string* error) const;
};

struct DetectedMarker {
  int id = -1;
  std::vector<cv::Point2f> corners;  // Image pixels as observed (distorted), TL TR BR BL.
};

struct BoardCalibration {
  CalibrationMethod method = CalibrationMethod::kAruco;
  // (x_mm, z_mm, 1) -> ideal (u, v, 1); equal to the observed pixels without a camera model.
  cv::Matx33d image_from_board = cv::Matx33d::eye();
  std::vector<DetectedMarker> markers;            // ArUco only: all detected, any id.
  std::vector<int> marker_ids_used;               // ArUco: the markers in the fit.
  std::vector<std::string> notes;                 // Markers dropped, and why.
  std::vector<cv::Point2f> checkerboard_corners;  // Checkerboard only.
  double reprojection_rms_px = 0.0;
  double marker_side_px = 0.0;     // ArUco: mean side of the markers used.
  double poor_fit_limit_px = 0.0;  // ArUco: the RMS above which the fit is poor.
  bool poor_fit = false;           // reprojection_rms_px > poor_fit_limit_px.
  double mm_per_px = 0.0;          // Local scale at the board origin (mean of x and z directions).
  std::optional<CameraModel> camera;  // Scaled to the frame.

  // Observed (distorted) pixels of a board point, and back.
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

// Camera calibration from photographs of a flat checkerboard or ChArUco board in several poses
// (Zhang's method, cv::calibrateCamera): inner corners found to sub-pixel (ChArUco: the markers
// detected, the corners between them interpolated and refined, each with its board position),
// then the camera matrix and k1, k2, p1, p2 (and k3 when `fit_k3`). Frames where the board is not
// found are skipped with a note; at least `min_frames` must remain.
struct CameraCalibrationOptions {
  CalibrationTarget target = CalibrationTarget::kCheckerboard;
  CheckerboardLayout board;      // kCheckerboard.
  CharucoLayout charuco;         // kCharuco.
  int min_charuco_corners = 12;  // A ChArUco frame with fewer identified corners is skipped.
  int min_frames = 4;
  bool fit_k3 = false;
  bool IsValid(std::string* error) const;
};
struct CameraCalibrationSummary {
  CameraModel camera;
  std::vector<double> per_frame_rms_px;  // For the frames used, in order.
  std::vector<std::string> notes;        // Frames skipped, and why.
};
Result<CameraCalibrationSummary> CalibrateCamera(const std::vector<cv::Mat>& images,
                                                 const std::vector<std::string>& names,
                                                 const CameraCalibrationOptions& options);

Result<RectifiedBoard> RectifyBoard(const cv::Mat& image, const BoardCalibration& calibration,
                                    const RegionOfInterest& roi, double px_per_mm);

}  // namespace soilbin::imaging

#endif  // SOILBIN_IMAGING_BOARD_H_
