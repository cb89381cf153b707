#include "soilbin/imaging/board.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace soilbin::imaging {
namespace {

constexpr int kNumBoardMarkers = 4;

cv::Mat ToGray(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat gray;
  cv::cvtColor(image, gray, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return gray;
}

cv::Point2d Apply(const cv::Matx33d& h, double x, double y) {
  const cv::Vec3d p = h * cv::Vec3d(x, y, 1.0);
  return {p[0] / p[2], p[1] / p[2]};
}

// Least-squares homography board -> image and its RMS reprojection error.
Result<std::pair<cv::Matx33d, double>> FitHomography(const std::vector<cv::Point2d>& board,
                                                     const std::vector<cv::Point2f>& image) {
  std::vector<cv::Point2f> b(board.begin(), board.end());
  cv::Mat h = cv::findHomography(b, image, 0);
  if (h.empty()) return DataError("the board targets do not define a homography (degenerate)");
  cv::Matx33d hm;
  h.convertTo(cv::Mat(3, 3, CV_64F, hm.val), CV_64F);
  double sse = 0.0;
  for (std::size_t i = 0; i < board.size(); ++i) {
    const cv::Point2d p = Apply(hm, board[i].x, board[i].y);
    sse += std::pow(p.x - image[i].x, 2) + std::pow(p.y - image[i].y, 2);
  }
  return std::make_pair(hm, std::sqrt(sse / static_cast<double>(board.size())));
}

double LocalMmPerPx(const cv::Matx33d& image_from_board) {
  const cv::Point2d o = Apply(image_from_board, 0, 0);
  const cv::Point2d px = Apply(image_from_board, 1, 0);
  const cv::Point2d pz = Apply(image_from_board, 0, 1);
  const double px_per_mm = 0.5 * (cv::norm(px - o) + cv::norm(pz - o));
  return 1.0 / px_per_mm;
}

// Downscale factor (<= 1) so the image is at most `max_width` wide.
double DetectScale(const cv::Mat& image, int max_width) {
  if (max_width <= 0 || image.cols <= max_width) return 1.0;
  return static_cast<double>(max_width) / image.cols;
}

Result<BoardCalibration> CalibrateAruco(const cv::Mat& gray, const CalibrationOptions& options) {
  const ArucoLayout& layout = options.aruco;
  const double scale = DetectScale(gray, layout.detect_max_width_px);
  cv::Mat small = gray;
  if (scale < 1.0) cv::resize(gray, small, cv::Size(), scale, scale, cv::INTER_AREA);
  const cv::Ptr<cv::aruco::Dictionary> dict =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(small, dict, corners, ids, params);

  BoardCalibration cal;
  cal.method = CalibrationMethod::kAruco;
  std::vector<int> board_ids_found;
  std::vector<int> other_ids;
  std::vector<cv::Point2d> board_pts;
  std::vector<cv::Point2f> image_pts;
  // Refinement window at full resolution: the detection error is about 1 / scale pixels.
  const int win = std::clamp(static_cast<int>(std::lround(2.0 / scale)), 3, 12);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    DetectedMarker m;
    m.id = ids[k];
    for (const auto& c : corners[k]) {
      m.corners.emplace_back(static_cast<float>((c.x + 0.5) / scale - 0.5),
                             static_cast<float>((c.y + 0.5) / scale - 0.5));
    }
    if (m.id >= 0 && m.id < kNumBoardMarkers) {
      if (std::find(board_ids_found.begin(), board_ids_found.end(), m.id) !=
          board_ids_found.end()) {
        return DataError(
            fmt::format("marker id {} appears twice; expected each of 0..3 once", m.id));
      }
      cv::cornerSubPix(gray, m.corners, cv::Size(win, win), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 30, 0.01));
      board_ids_found.push_back(m.id);
      const auto mm = layout.CornersMm(m.id);
      for (int j = 0; j < 4; ++j) {
        board_pts.push_back(mm[static_cast<std::size_t>(j)]);
        image_pts.push_back(m.corners[static_cast<std::size_t>(j)]);
      }
    } else {
      other_ids.push_back(m.id);
    }
    cal.markers.push_back(std::move(m));
  }
  std::sort(board_ids_found.begin(), board_ids_found.end());
  std::sort(other_ids.begin(), other_ids.end());
  if (static_cast<int>(board_ids_found.size()) < layout.min_markers) {
    std::vector<int> missing;
    for (int id = 0; id < kNumBoardMarkers; ++id) {
      if (std::find(board_ids_found.begin(), board_ids_found.end(), id) == board_ids_found.end())
        missing.push_back(id);
    }
    std::string seen = board_ids_found.empty() ? "none" : fmt::format("{}", board_ids_found);
    std::string other =
        other_ids.empty() ? "" : fmt::format("; other DICT_4X4_50 ids seen: {}", other_ids);
    return NotFoundError(fmt::format(
        "ArUco markers not found: expected ids 0,1,2,3 (DICT_4X4_50, at least {}), found board "
        "ids {}, missing {}{}",
        layout.min_markers, seen, fmt::format("{}", missing), other));
  }
  SOILBIN_ASSIGN_OR_RETURN(auto fit, FitHomography(board_pts, image_pts));
  cal.image_from_board = fit.first;
  cal.reprojection_rms_px = fit.second;
  cal.mm_per_px = LocalMmPerPx(cal.image_from_board);
  if (cal.reprojection_rms_px > options.max_reprojection_rms_px) {
    return DataError(fmt::format(
        "the detected marker corners do not fit the layout in the settings (RMS {:.1f} px > "
        "{:.1f} px): check marker_side_mm, marker_dx_mm, marker_dy_mm and the marker positions",
        cal.reprojection_rms_px, options.max_reprojection_rms_px));
  }
  return cal;
}

Result<BoardCalibration> CalibrateCheckerboard(const cv::Mat& gray,
                                               const CalibrationOptions& options) {
  const CheckerboardLayout& cb = options.checkerboard;
  const cv::Size pattern(cb.inner_corners_x, cb.inner_corners_y);
  const double scale = DetectScale(gray, 1600);
  cv::Mat small = gray;
  if (scale < 1.0) cv::resize(gray, small, cv::Size(), scale, scale, cv::INTER_AREA);
  std::vector<cv::Point2f> corners;
  const bool found = cv::findChessboardCorners(
      small, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
  if (!found) {
    return NotFoundError(
        fmt::format("checkerboard not found: expected {} x {} inner corners ({} mm squares)",
                    cb.inner_corners_x, cb.inner_corners_y, cb.square_mm));
  }
  for (auto& c : corners) {
    c = cv::Point2f(static_cast<float>((c.x + 0.5) / scale - 0.5),
                    static_cast<float>((c.y + 0.5) / scale - 0.5));
  }
  const int win = std::clamp(static_cast<int>(std::lround(2.0 / scale)), 3, 12);
  cv::cornerSubPix(gray, corners, cv::Size(win, win), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 30, 0.01));
  // OpenCV may return the grid rotated by 180 degrees; put corner 0 at the top left.
  if (corners.front().y + corners.front().x > corners.back().y + corners.back().x) {
    std::reverse(corners.begin(), corners.end());
  }
  std::vector<cv::Point2d> board;
  for (int j = 0; j < cb.inner_corners_y; ++j) {
    for (int i = 0; i < cb.inner_corners_x; ++i) {
      board.emplace_back((i - 0.5 * (cb.inner_corners_x - 1)) * cb.square_mm,
                         (cb.inner_corners_y - 1 - j) * cb.square_mm);
    }
  }
  SOILBIN_ASSIGN_OR_RETURN(auto fit, FitHomography(board, corners));
  BoardCalibration cal;
  cal.method = CalibrationMethod::kCheckerboard;
  cal.image_from_board = fit.first;
  cal.reprojection_rms_px = fit.second;
  cal.mm_per_px = LocalMmPerPx(cal.image_from_board);
  cal.checkerboard_corners = std::move(corners);
  return cal;
}

}  // namespace

const char* ToString(CalibrationMethod m) {
  switch (m) {
    case CalibrationMethod::kAruco:
      return "aruco";
    case CalibrationMethod::kCheckerboard:
      return "checkerboard";
    case CalibrationMethod::kManualScale:
      return "scale";
  }
  return "?";
}

std::optional<CalibrationMethod> CalibrationMethodFromString(std::string_view s) {
  if (s == "aruco") return CalibrationMethod::kAruco;
  if (s == "checkerboard") return CalibrationMethod::kCheckerboard;
  if (s == "scale") return CalibrationMethod::kManualScale;
  return std::nullopt;
}

std::vector<cv::Point2d> ArucoLayout::CornersMm(int id) const {
  SOILBIN_CHECK(id >= 0 && id < kNumBoardMarkers) << "board marker id " << id;
  const double cx = (id == 0 || id == 3) ? -0.5 * marker_dx_mm : 0.5 * marker_dx_mm;
  const double cz = (id == 0 || id == 1) ? marker_dy_mm : 0.0;
  const double h = 0.5 * marker_side_mm;
  return {{cx - h, cz + h}, {cx + h, cz + h}, {cx + h, cz - h}, {cx - h, cz - h}};
}

bool ArucoLayout::IsValid(std::string* error) const {
  if (!(marker_side_mm > 0)) {
    *error = fmt::format("marker_side_mm must be > 0, got {}", marker_side_mm);
    return false;
  }
  if (!(marker_dx_mm > marker_side_mm) || !(marker_dy_mm > marker_side_mm)) {
    *error = fmt::format(
        "marker_dx_mm ({}) and marker_dy_mm ({}) must exceed marker_side_mm ({}): markers must "
        "not overlap",
        marker_dx_mm, marker_dy_mm, marker_side_mm);
    return false;
  }
  if (min_markers < 3 || min_markers > 4) {
    *error = fmt::format("min_markers must be 3 or 4, got {}", min_markers);
    return false;
  }
  if (detect_max_width_px < 0) {
    *error = "detect_max_width_px must be >= 0";
    return false;
  }
  return true;
}

bool CheckerboardLayout::IsValid(std::string* error) const {
  if (inner_corners_x < 2 || inner_corners_y < 2) {
    *error = fmt::format("checkerboard needs at least 2 x 2 inner corners, got {} x {}",
                         inner_corners_x, inner_corners_y);
    return false;
  }
  if (!(square_mm > 0)) {
    *error = fmt::format("square_mm must be > 0, got {}", square_mm);
    return false;
  }
  return true;
}

bool ManualScale::IsValid(std::string* error) const {
  if (!(mm_per_px > 0) || !std::isfinite(mm_per_px)) {
    *error = fmt::format("mm_per_px must be > 0, got {}", mm_per_px);
    return false;
  }
  return true;
}

bool CalibrationOptions::IsValid(std::string* error) const {
  switch (method) {
    case CalibrationMethod::kAruco:
      if (!aruco.IsValid(error)) return false;
      break;
    case CalibrationMethod::kCheckerboard:
      if (!checkerboard.IsValid(error)) return false;
      break;
    case CalibrationMethod::kManualScale:
      if (!scale.IsValid(error)) return false;
      break;
  }
  if (!(max_reprojection_rms_px > 0)) {
    *error = "max_reprojection_rms_px must be > 0";
    return false;
  }
  return true;
}

bool RegionOfInterest::IsValid(std::string* error) const {
  if (!(x_max_mm > x_min_mm) || !(z_top_mm > z_bottom_mm)) {
    *error = fmt::format(
        "region of interest needs x_max_mm > x_min_mm and z_top_mm > z_bottom_mm, got x [{}, {}] "
        "z [{}, {}]",
        x_min_mm, x_max_mm, z_bottom_mm, z_top_mm);
    return false;
  }
  return true;
}

cv::Point2d BoardCalibration::ImageFromBoard(double x_mm, double z_mm) const {
  return Apply(image_from_board, x_mm, z_mm);
}

cv::Point2d BoardCalibration::BoardFromImage(double u_px, double v_px) const {
  return Apply(image_from_board.inv(), u_px, v_px);
}

Result<BoardCalibration> CalibrateBoard(const cv::Mat& image, const CalibrationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError("calibration options: " + error);
  if (image.empty()) return InvalidArgumentError("empty image");
  if (options.method == CalibrationMethod::kManualScale) {
    const ManualScale& s = options.scale;
    const double u0 = s.origin_u_px >= 0 ? s.origin_u_px : 0.5 * (image.cols - 1);
    const double v0 = s.origin_v_px >= 0 ? s.origin_v_px : 0.5 * (image.rows - 1);
    BoardCalibration cal;
    cal.method = CalibrationMethod::kManualScale;
    cal.image_from_board =
        cv::Matx33d(1.0 / s.mm_per_px, 0, u0, 0, -1.0 / s.mm_per_px, v0, 0, 0, 1);
    cal.mm_per_px = s.mm_per_px;
    return cal;
  }
  const cv::Mat gray = ToGray(image);
  if (options.method == CalibrationMethod::kCheckerboard) {
    return CalibrateCheckerboard(gray, options);
  }
  return CalibrateAruco(gray, options);
}

Result<RectifiedBoard> RectifyBoard(const cv::Mat& image, const BoardCalibration& calibration,
                                    const RegionOfInterest& roi, double px_per_mm) {
  std::string error;
  if (!roi.IsValid(&error)) return InvalidArgumentError(error);
  if (!(px_per_mm > 0.05 && px_per_mm <= 50)) {
    return InvalidArgumentError(fmt::format("px_per_mm must be in (0.05, 50], got {}", px_per_mm));
  }
  if (image.empty()) return InvalidArgumentError("empty image");
  const int cols = static_cast<int>(std::ceil((roi.x_max_mm - roi.x_min_mm) * px_per_mm));
  const int rows = static_cast<int>(std::ceil((roi.z_top_mm - roi.z_bottom_mm) * px_per_mm));
  if (static_cast<double>(cols) * rows > 60e6) {
    return InvalidArgumentError(
        fmt::format("rectified grid of {} x {} px is too large; lower px_per_mm", cols, rows));
  }
  // Grid (c, r) -> board mm.
  const double g = 1.0 / px_per_mm;
  const cv::Matx33d board_from_grid(g, 0, roi.x_min_mm + 0.5 * g, 0, -g, roi.z_top_mm - 0.5 * g, 0,
                                    0, 1);
  cv::Matx33d image_from_grid = calibration.image_from_board * board_from_grid;

  // Average the photograph down first when its pixels are much finer than the grid, so the
  // bilinear warp does not alias soil texture (and is cheaper).
  cv::Mat src = image;
  const double ratio = g / std::max(calibration.mm_per_px, 1e-9);  // Image px per grid px.
  if (ratio > 2.0) {
    const double f = 1.5 / ratio;
    cv::resize(image, src, cv::Size(), f, f, cv::INTER_AREA);
    const double fx = static_cast<double>(src.cols) / image.cols;
    const double fy = static_cast<double>(src.rows) / image.rows;
    const cv::Matx33d s(fx, 0, 0.5 * fx - 0.5, 0, fy, 0.5 * fy - 0.5, 0, 0, 1);
    image_from_grid = s * image_from_grid;
  }
  if (src.channels() == 1) {
    cv::Mat bgr;
    cv::cvtColor(src, bgr, cv::COLOR_GRAY2BGR);
    src = bgr;
  }
  RectifiedBoard out;
  out.px_per_mm = px_per_mm;
  out.roi = roi;
  cv::warpPerspective(src, out.bgr, cv::Mat(image_from_grid), cv::Size(cols, rows),
                      cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  // The photograph's outline in grid coordinates, shrunk by a pixel, is the valid region.
  const cv::Matx33d grid_from_image = image_from_grid.inv();
  std::vector<cv::Point> poly;
  const double w = src.cols - 1.5, h = src.rows - 1.5;
  for (const auto& c :
       {cv::Point2d(0.5, 0.5), cv::Point2d(w, 0.5), cv::Point2d(w, h), cv::Point2d(0.5, h)}) {
    const cv::Vec3d p = grid_from_image * cv::Vec3d(c.x, c.y, 1);
    if (p[2] <= 0) {
      return DataError("the region of interest lies behind the camera (bad calibration)");
    }
    poly.emplace_back(static_cast<int>(std::lround(p[0] / p[2])),
                      static_cast<int>(std::lround(p[1] / p[2])));
  }
  out.valid = cv::Mat::zeros(rows, cols, CV_8U);
  cv::fillConvexPoly(out.valid, poly, cv::Scalar(255));
  return out;
}

}  // namespace soilbin::imaging
