#include "soilbin/imaging/board.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/aruco.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "soilbin/core/file_util.h"
#include "soilbin/core/text_position.h"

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

double MeanSide(const std::vector<cv::Point2f>& c) {
  double s = 0;
  for (int j = 0; j < 4; ++j) s += cv::norm(c[static_cast<std::size_t>(j)] - c[(j + 1) % 4]);
  return 0.25 * s;
}

// RMS residual of the best affine image of the unit square through the four corners, over the
// mean side. A square seen by a pinhole camera is a near-parallelogram (perspective across one
// marker is a fraction of a percent); a hidden or clipped corner is not.
double SquareResidual(const std::vector<cv::Point2f>& c) {
  // Affine u = a + b s + c t over (s, t) in {(0,0), (1,0), (1,1), (0,1)}: the least-squares fit
  // has residuals +-e with e = (P0 - P1 + P2 - P3) / 4 at every corner.
  const cv::Point2f e = 0.25f * (c[0] - c[1] + c[2] - c[3]);
  return cv::norm(e) / std::max(MeanSide(c), 1e-9);
}

// Board and image points of the listed markers.
void Collect(const std::vector<const DetectedMarker*>& ms, const ArucoLayout& layout,
             const std::vector<std::vector<cv::Point2f>>& ideal, std::vector<cv::Point2d>* board,
             std::vector<cv::Point2f>* image, const std::vector<std::size_t>& which) {
  board->clear();
  image->clear();
  for (std::size_t k : which) {
    const auto mm = layout.CornersMm(ms[k]->id);
    for (int j = 0; j < 4; ++j) {
      board->push_back(mm[static_cast<std::size_t>(j)]);
      image->push_back(ideal[k][static_cast<std::size_t>(j)]);
    }
  }
}

Result<BoardCalibration> CalibrateAruco(const cv::Mat& gray, const CalibrationOptions& options) {
  const ArucoLayout& layout = options.aruco;
  const MarkerQualityOptions& q = options.marker_quality;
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
  cal.camera = options.camera;
  std::vector<int> board_ids_found;
  std::vector<int> other_ids;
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
    } else {
      other_ids.push_back(m.id);
    }
    cal.markers.push_back(std::move(m));
  }

  // Quality of each board marker on its own: border, square.
  std::vector<const DetectedMarker*> usable;
  std::vector<std::vector<cv::Point2f>> ideal;
  for (const DetectedMarker& m : cal.markers) {
    if (m.id < 0 || m.id >= kNumBoardMarkers) continue;
    const double side = MeanSide(m.corners);
    const double margin = std::max(2.0, q.border_margin_cells * side / 6.0);
    double edge = 1e9;
    for (const auto& c : m.corners) {
      edge = std::min({edge, static_cast<double>(c.x), static_cast<double>(c.y),
                       gray.cols - 1.0 - c.x, gray.rows - 1.0 - c.y});
    }
    if (edge < margin) {
      cal.notes.push_back(fmt::format(
          "marker {} dropped: it touches the image border (a corner {:.0f} px from the edge, its "
          "quiet zone needs {:.0f} px)",
          m.id, edge, margin));
      continue;
    }
    const double sq = SquareResidual(m.corners);
    if (sq > q.max_square_residual) {
      cal.notes.push_back(fmt::format(
          "marker {} dropped: its corners do not fit a square (residual {:.1f} % of the side > "
          "{:.1f} %; partly hidden or damaged?)",
          m.id, 100 * sq, 100 * q.max_square_residual));
      continue;
    }
    std::vector<cv::Point2f> id_pts = m.corners;
    if (cal.camera) {
      for (auto& c : id_pts) {
        const cv::Point2d u = cal.camera->Undistort(cv::Point2d(c.x, c.y));
        c = cv::Point2f(static_cast<float>(u.x), static_cast<float>(u.y));
      }
    }
    usable.push_back(&m);
    ideal.push_back(std::move(id_pts));
  }
  auto all_of = [](std::size_t n) {
    std::vector<std::size_t> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = i;
    return v;
  };
  auto side_of = [&](const std::vector<std::size_t>& which) {
    double s = 0;
    for (std::size_t k : which) s += MeanSide(ideal[k]);
    return s / std::max<std::size_t>(1, which.size());
  };
  auto limit_for = [&](double side) {
    return std::max(q.poor_fit_floor_px, q.max_relative_rms * side);
  };
  std::vector<cv::Point2d> board_pts;
  std::vector<cv::Point2f> image_pts;
  std::vector<std::size_t> used = all_of(usable.size());

  // With four markers and a poor fit, the marker whose removal leaves the best-fitting three is
  // dropped when those three fit well: one clipped, hidden or lifted marker bends the
  // homography (a leave-one-out prediction would blame the wrong one, since the bad marker
  // bends the fits that include it).
  if (used.size() == 4) {
    Collect(usable, layout, ideal, &board_pts, &image_pts, used);
    auto all_fit = FitHomography(board_pts, image_pts);
    const double all_rms = all_fit.ok() ? all_fit->second : 1e9;
    const double all_side = side_of(used);
    if (all_rms > limit_for(all_side) || all_rms > q.max_outlier_fraction * all_side) {
      double best = 1e18;
      std::size_t best_k = 0;
      for (std::size_t k = 0; k < 4; ++k) {
        std::vector<std::size_t> others;
        for (std::size_t j = 0; j < 4; ++j) {
          if (j != k) others.push_back(j);
        }
        Collect(usable, layout, ideal, &board_pts, &image_pts, others);
        auto fit = FitHomography(board_pts, image_pts);
        if (fit.ok() && fit->second < best) {
          best = fit->second;
          best_k = k;
        }
      }
      std::vector<std::size_t> others;
      for (std::size_t j = 0; j < 4; ++j) {
        if (j != best_k) others.push_back(j);
      }
      if (best <= limit_for(side_of(others)) && best < 0.5 * all_rms) {
        cal.notes.push_back(fmt::format(
            "marker {} dropped: with it the corners fit the board with RMS {:.2f} px, without it "
            "{:.2f} px (partly hidden, clipped or not flat?)",
            usable[best_k]->id, all_rms, best));
        used = others;
      }
    }
  }
  for (std::size_t k : used) cal.marker_ids_used.push_back(usable[k]->id);
  std::sort(cal.marker_ids_used.begin(), cal.marker_ids_used.end());
  std::sort(board_ids_found.begin(), board_ids_found.end());
  std::sort(other_ids.begin(), other_ids.end());
  const std::string notes =
      cal.notes.empty() ? "" : fmt::format(" ({})", fmt::join(cal.notes, "; "));
  if (static_cast<int>(cal.marker_ids_used.size()) < layout.min_markers) {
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
        "ids {}, missing {}{}{}",
        layout.min_markers, seen, fmt::format("{}", missing), other,
        cal.notes.empty() ? "" : fmt::format("; usable {}{}", cal.marker_ids_used, notes)));
  }
  Collect(usable, layout, ideal, &board_pts, &image_pts, used);
  SOILBIN_ASSIGN_OR_RETURN(auto fit, FitHomography(board_pts, image_pts));
  cal.image_from_board = fit.first;
  cal.reprojection_rms_px = fit.second;
  cal.mm_per_px = LocalMmPerPx(cal.image_from_board);
  cal.marker_side_px = side_of(used);
  cal.poor_fit_limit_px = limit_for(cal.marker_side_px);
  cal.poor_fit = cal.reprojection_rms_px > cal.poor_fit_limit_px;
  if (cal.reprojection_rms_px > options.max_reprojection_rms_px) {
    return DataError(fmt::format(
        "the detected marker corners do not fit the layout in the settings (RMS {:.1f} px > "
        "{:.1f} px): check marker_side_mm, marker_dx_mm, marker_dy_mm and the marker "
        "positions{}",
        cal.reprojection_rms_px, options.max_reprojection_rms_px, notes));
  }
  return cal;
}

// Inner corners of the checkerboard, row by row from the top left, refined at full size.
Result<std::vector<cv::Point2f>> FindCheckerboard(const cv::Mat& gray,
                                                  const CheckerboardLayout& cb) {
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
  return corners;
}

// Board mm of the inner corners in FindCheckerboard's order.
std::vector<cv::Point2d> CheckerboardMm(const CheckerboardLayout& cb) {
  std::vector<cv::Point2d> board;
  for (int j = 0; j < cb.inner_corners_y; ++j) {
    for (int i = 0; i < cb.inner_corners_x; ++i) {
      board.emplace_back((i - 0.5 * (cb.inner_corners_x - 1)) * cb.square_mm,
                         (cb.inner_corners_y - 1 - j) * cb.square_mm);
    }
  }
  return board;
}

Result<BoardCalibration> CalibrateCheckerboard(const cv::Mat& gray,
                                               const CalibrationOptions& options) {
  SOILBIN_ASSIGN_OR_RETURN(std::vector<cv::Point2f> corners,
                           FindCheckerboard(gray, options.checkerboard));
  std::vector<cv::Point2f> ideal = corners;
  if (options.camera) {
    for (auto& c : ideal) {
      const cv::Point2d u = options.camera->Undistort(cv::Point2d(c.x, c.y));
      c = cv::Point2f(static_cast<float>(u.x), static_cast<float>(u.y));
    }
  }
  SOILBIN_ASSIGN_OR_RETURN(auto fit, FitHomography(CheckerboardMm(options.checkerboard), ideal));
  BoardCalibration cal;
  cal.method = CalibrationMethod::kCheckerboard;
  cal.camera = options.camera;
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
  if (!marker_quality.IsValid(error)) return false;
  if (camera && !camera->IsValid(error)) return false;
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
  const cv::Point2d p = Apply(image_from_board, x_mm, z_mm);
  return camera ? camera->Distort(p) : p;
}

cv::Point2d BoardCalibration::BoardFromImage(double u_px, double v_px) const {
  const cv::Point2d p = camera ? camera->Undistort({u_px, v_px}) : cv::Point2d(u_px, v_px);
  return Apply(image_from_board.inv(), p.x, p.y);
}

bool MarkerQualityOptions::IsValid(std::string* error) const {
  if (!(border_margin_cells >= 0) || !(max_square_residual > 0) || !(max_outlier_fraction > 0) ||
      !(max_relative_rms > 0) || !(poor_fit_floor_px > 0)) {
    *error = "marker quality limits must be > 0 (border_margin_cells >= 0)";
    return false;
  }
  return true;
}

bool CameraModel::IsValid(std::string* error) const {
  const auto& k = camera_matrix;
  if (image_width_px < 16 || image_height_px < 16) {
    *error = fmt::format("camera image size must be at least 16 x 16 px, got {} x {}",
                         image_width_px, image_height_px);
    return false;
  }
  if (!(k(0, 0) > 0) || !(k(1, 1) > 0) || !std::isfinite(k(0, 2)) || !std::isfinite(k(1, 2))) {
    *error = "camera matrix needs fx, fy > 0 and a finite principal point";
    return false;
  }
  for (double d : distortion) {
    if (!std::isfinite(d)) {
      *error = "distortion coefficients must be finite";
      return false;
    }
  }
  return true;
}

cv::Point2d CameraModel::Distort(const cv::Point2d& p) const {
  const auto& k = camera_matrix;
  const double x = (p.x - k(0, 2)) / k(0, 0), y = (p.y - k(1, 2)) / k(1, 1);
  const auto& d = distortion;
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  const double xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
  return {k(0, 0) * xd + k(0, 2), k(1, 1) * yd + k(1, 2)};
}

cv::Point2d CameraModel::Undistort(const cv::Point2d& p) const {
  const auto& k = camera_matrix;
  const double xd = (p.x - k(0, 2)) / k(0, 0), yd = (p.y - k(1, 2)) / k(1, 1);
  const auto& d = distortion;
  double x = xd, y = yd;
  for (int it = 0; it < 20; ++it) {
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
    const double dx = 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
    const double dy = d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
    const double nx = (xd - dx) / radial, ny = (yd - dy) / radial;
    const bool done = std::abs(nx - x) + std::abs(ny - y) < 1e-12;
    x = nx;
    y = ny;
    if (done) break;
  }
  return {k(0, 0) * x + k(0, 2), k(1, 1) * y + k(1, 2)};
}

Result<CameraModel> CameraModel::ForImageSize(int width_px, int height_px) const {
  if (width_px == image_width_px && height_px == image_height_px) return *this;
  const double sx = static_cast<double>(width_px) / image_width_px;
  const double sy = static_cast<double>(height_px) / image_height_px;
  if (std::abs(sx / sy - 1) > 0.01) {
    return DataError(fmt::format(
        "the camera calibration is for {} x {} px frames, this frame is {} x {} px (another "
        "aspect: a crop or another camera); calibrate this camera setting",
        image_width_px, image_height_px, width_px, height_px));
  }
  CameraModel c = *this;
  c.image_width_px = width_px;
  c.image_height_px = height_px;
  // Pixel centres: u' + 0.5 = s (u + 0.5).
  c.camera_matrix(0, 0) *= sx;
  c.camera_matrix(0, 2) = sx * (camera_matrix(0, 2) + 0.5) - 0.5;
  c.camera_matrix(1, 1) *= sy;
  c.camera_matrix(1, 2) = sy * (camera_matrix(1, 2) + 0.5) - 0.5;
  return c;
}

Result<CameraModel> ReadCameraModel(const std::filesystem::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  const std::string src = path.string();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    return ParseError(fmt::format("{}: not valid JSON: {}", src, e.what()));
  } catch (const nlohmann::json::exception& e) {
    // out_of_range.406: a number past the range of a double ("1e999"), which nlohmann reports
    // without a position; the quoted token locates it.
    return ParseError(fmt::format("{}{}: not valid JSON ({}): expected a camera calibration file",
                                  src, WhereQuotedTokenIs(text, e.what()), e.what()));
  }
  CameraModel c;
  try {
    c.image_width_px = j.at("image_width_px").get<int>();
    c.image_height_px = j.at("image_height_px").get<int>();
    const auto& k = j.at("camera_matrix");
    if (!k.is_array() || k.size() != 3) throw std::runtime_error("camera_matrix: expected 3 rows");
    for (int r = 0; r < 3; ++r) {
      const auto& row = k.at(static_cast<std::size_t>(r));
      if (!row.is_array() || row.size() != 3) {
        throw std::runtime_error("camera_matrix: expected 3 numbers per row");
      }
      for (int col = 0; col < 3; ++col) {
        c.camera_matrix(r, col) = row.at(static_cast<std::size_t>(col)).get<double>();
      }
    }
    const auto& d = j.at("distortion");
    const char* names[5] = {"k1", "k2", "p1", "p2", "k3"};
    for (std::size_t i = 0; i < 5; ++i) {
      if (d.contains(names[i])) c.distortion[i] = d.at(names[i]).get<double>();
    }
    if (j.contains("reprojection_rms_px")) {
      c.reprojection_rms_px = j.at("reprojection_rms_px").get<double>();
    }
    if (j.contains("frames_used")) c.frames_used = j.at("frames_used").get<int>();
  } catch (const std::exception& e) {
    return ParseError(fmt::format(
        "{}: not a camera calibration file ({}); expected image_width_px, image_height_px, "
        "camera_matrix (3 x 3) and distortion {{k1, k2, p1, p2, k3}} as written by "
        "soilbin-rupture calibrate-camera",
        src, e.what()));
  }
  std::string error;
  if (!c.IsValid(&error)) return DataError(fmt::format("{}: {}", src, error));
  return c;
}

std::string CameraModelToJson(const CameraModel& c) {
  nlohmann::ordered_json j;
  j["description"] =
      "Camera matrix and lens distortion (OpenCV model) from soilbin-rupture calibrate-camera";
  j["image_width_px"] = c.image_width_px;
  j["image_height_px"] = c.image_height_px;
  nlohmann::ordered_json k = nlohmann::ordered_json::array();
  for (int r = 0; r < 3; ++r) {
    k.push_back({c.camera_matrix(r, 0), c.camera_matrix(r, 1), c.camera_matrix(r, 2)});
  }
  j["camera_matrix"] = k;
  j["distortion"] = {{"k1", c.distortion[0]},
                     {"k2", c.distortion[1]},
                     {"p1", c.distortion[2]},
                     {"p2", c.distortion[3]},
                     {"k3", c.distortion[4]}};
  j["reprojection_rms_px"] = c.reprojection_rms_px;
  j["frames_used"] = c.frames_used;
  return j.dump(2) + "\n";
}

bool CameraCalibrationOptions::IsValid(std::string* error) const {
  if (target == CalibrationTarget::kCharuco) {
    if (!charuco.IsValid(error)) return false;
    if (min_charuco_corners < 6) {
      *error = fmt::format("min_charuco_corners must be >= 6, got {}", min_charuco_corners);
      return false;
    }
  } else if (!board.IsValid(error)) {
    return false;
  }
  if (min_frames < 3) {
    *error = fmt::format("min_frames must be >= 3, got {}", min_frames);
    return false;
  }
  return true;
}

bool CharucoLayout::IsValid(std::string* error) const {
  if (squares_x < 3 || squares_y < 3 || squares_x * squares_y / 2 > 50) {
    *error = fmt::format(
        "ChArUco board: expected at least 3 x 3 squares and at most 50 markers (DICT_4X4_50), "
        "got {} x {}",
        squares_x, squares_y);
    return false;
  }
  if (!(square_mm > 0) || !(marker_mm > 0) || !(marker_mm < square_mm)) {
    *error = fmt::format("ChArUco board: expected 0 < marker_mm < square_mm, got {} and {}",
                         marker_mm, square_mm);
    return false;
  }
  return true;
}

const char* ToString(CalibrationTarget t) {
  return t == CalibrationTarget::kCharuco ? "charuco" : "checkerboard";
}

std::optional<CalibrationTarget> CalibrationTargetFromString(std::string_view s) {
  for (auto t : {CalibrationTarget::kCheckerboard, CalibrationTarget::kCharuco})
    if (s == ToString(t)) return t;
  return std::nullopt;
}

namespace {

// The identified inner corners of a ChArUco board and their board positions (mm, z = 0).
Status FindCharuco(const cv::Mat& gray, const CharucoLayout& layout, int min_corners,
                   std::vector<cv::Point2f>* image, std::vector<cv::Point3f>* object) {
  const auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  const auto board = cv::aruco::CharucoBoard::create(layout.squares_x, layout.squares_y,
                                                     static_cast<float>(layout.square_mm),
                                                     static_cast<float>(layout.marker_mm), dict);
  std::vector<std::vector<cv::Point2f>> marker_corners;
  std::vector<int> marker_ids;
  cv::aruco::detectMarkers(gray, dict, marker_corners, marker_ids);
  if (marker_ids.empty()) return NotFoundError("no ChArUco markers (DICT_4X4_50) found");
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, gray, board, corners, ids);
  if (static_cast<int>(ids.size()) < min_corners) {
    return NotFoundError(
        fmt::format("{} ChArUco corners identified ({} markers), expected at least {}", ids.size(),
                    marker_ids.size(), min_corners));
  }
  image->clear();
  object->clear();
  for (std::size_t i = 0; i < ids.size(); ++i) {
    image->push_back(corners[i]);
    object->push_back(board->chessboardCorners[static_cast<std::size_t>(ids[i])]);
  }
  return Status::Ok();
}

}  // namespace

Result<CameraCalibrationSummary> CalibrateCamera(const std::vector<cv::Mat>& images,
                                                 const std::vector<std::string>& names,
                                                 const CameraCalibrationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError("camera calibration: " + error);
  SOILBIN_CHECK_EQ(images.size(), names.size());
  CameraCalibrationSummary out;
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  cv::Size size;
  std::vector<cv::Point3f> obj;
  for (const auto& p : CheckerboardMm(options.board)) {
    obj.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y), 0.f);
  }
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (images[i].empty()) {
      out.notes.push_back(fmt::format("{}: skipped (empty image)", names[i]));
      continue;
    }
    if (size.area() == 0) size = images[i].size();
    if (images[i].size() != size) {
      out.notes.push_back(fmt::format("{}: skipped ({} x {} px, the first frame is {} x {} px)",
                                      names[i], images[i].cols, images[i].rows, size.width,
                                      size.height));
      continue;
    }
    if (options.target == CalibrationTarget::kCharuco) {
      std::vector<cv::Point2f> corners;
      std::vector<cv::Point3f> board_mm;
      const Status found = FindCharuco(ToGray(images[i]), options.charuco,
                                       options.min_charuco_corners, &corners, &board_mm);
      if (!found.ok()) {
        out.notes.push_back(fmt::format("{}: skipped ({})", names[i], found.message()));
        continue;
      }
      object.push_back(std::move(board_mm));
      image.push_back(std::move(corners));
      continue;
    }
    auto corners = FindCheckerboard(ToGray(images[i]), options.board);
    if (!corners.ok()) {
      out.notes.push_back(fmt::format("{}: skipped ({})", names[i], corners.status().message()));
      continue;
    }
    object.push_back(obj);
    image.push_back(std::move(*corners));
  }
  if (static_cast<int>(image.size()) < options.min_frames) {
    const std::string target =
        options.target == CalibrationTarget::kCharuco
            ? fmt::format("{} x {} ChArUco board", options.charuco.squares_x,
                          options.charuco.squares_y)
            : fmt::format("{} x {} checkerboard", options.board.inner_corners_x,
                          options.board.inner_corners_y);
    return NotFoundError(
        fmt::format("camera calibration needs the {} in at least {} frames, found it in {} of {}",
                    target, options.min_frames, image.size(), images.size()));
  }
  cv::Mat k, d;
  std::vector<cv::Mat> rvecs, tvecs;
  const int flags = options.fit_k3 ? 0 : cv::CALIB_FIX_K3;
  const double rms = cv::calibrateCamera(object, image, size, k, d, rvecs, tvecs, flags);
  CameraModel& c = out.camera;
  c.image_width_px = size.width;
  c.image_height_px = size.height;
  k.convertTo(cv::Mat(3, 3, CV_64F, c.camera_matrix.val), CV_64F);
  d = d.reshape(1, 1);
  for (int i = 0; i < std::min(5, d.cols); ++i) {
    c.distortion[static_cast<std::size_t>(i)] = d.at<double>(0, i);
  }
  c.reprojection_rms_px = rms;
  c.frames_used = static_cast<int>(image.size());
  for (std::size_t i = 0; i < image.size(); ++i) {
    std::vector<cv::Point2f> proj;
    cv::projectPoints(object[i], rvecs[i], tvecs[i], k, d, proj);
    double sse = 0;
    for (std::size_t j = 0; j < proj.size(); ++j)
      sse += std::pow(cv::norm(proj[j] - image[i][j]), 2);
    out.per_frame_rms_px.push_back(std::sqrt(sse / static_cast<double>(proj.size())));
  }
  if (!c.IsValid(&error)) return DataError("camera calibration failed: " + error);
  return out;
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
  CalibrationOptions o = options;
  if (o.camera) {
    SOILBIN_ASSIGN_OR_RETURN(o.camera, o.camera->ForImageSize(image.cols, image.rows));
  }
  if (options.method == CalibrationMethod::kCheckerboard) {
    return CalibrateCheckerboard(gray, o);
  }
  return CalibrateAruco(gray, o);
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
  if (calibration.camera) {
    // Grid -> ideal pixel (H) -> observed pixel (lens) -> the averaged-down copy: the frame is
    // undistorted on the grid only. The lens is smooth, so the maps are computed every 4th
    // grid pixel and interpolated (error far below 0.01 px).
    const CameraModel& cam = *calibration.camera;
    const cv::Matx33d full_from_grid = calibration.image_from_board * board_from_grid;
    const double fx = static_cast<double>(src.cols) / image.cols;
    const double fy = static_cast<double>(src.rows) / image.rows;
    constexpr int kStep = 4;
    const int crow = rows / kStep + 2, ccol = cols / kStep + 2;
    cv::Mat coarse(crow, ccol, CV_32FC2);
    for (int r = 0; r < crow; ++r) {
      for (int c = 0; c < ccol; ++c) {
        const cv::Vec3d p = full_from_grid * cv::Vec3d(c * kStep, r * kStep, 1);
        cv::Point2d q(std::nan(""), std::nan(""));
        if (p[2] > 0) q = cam.Distort({p[0] / p[2], p[1] / p[2]});
        coarse.at<cv::Vec2f>(r, c) = cv::Vec2f(static_cast<float>(fx * (q.x + 0.5) - 0.5),
                                               static_cast<float>(fy * (q.y + 0.5) - 0.5));
      }
    }
    cv::Mat map(rows, cols, CV_32FC2);
    for (int r = 0; r < rows; ++r) {
      const int r0 = r / kStep;
      const float tr = static_cast<float>(r - r0 * kStep) / kStep;
      cv::Vec2f* m = map.ptr<cv::Vec2f>(r);
      for (int c = 0; c < cols; ++c) {
        const int c0 = c / kStep;
        const float tc = static_cast<float>(c - c0 * kStep) / kStep;
        m[c] = (1 - tr) * ((1 - tc) * coarse.at<cv::Vec2f>(r0, c0) +
                           tc * coarse.at<cv::Vec2f>(r0, c0 + 1)) +
               tr * ((1 - tc) * coarse.at<cv::Vec2f>(r0 + 1, c0) +
                     tc * coarse.at<cv::Vec2f>(r0 + 1, c0 + 1));
      }
    }
    cv::remap(src, out.bgr, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    out.valid = cv::Mat::zeros(rows, cols, CV_8U);
    const float w = static_cast<float>(src.cols) - 1.5f, h = static_cast<float>(src.rows) - 1.5f;
    for (int r = 0; r < rows; ++r) {
      const cv::Vec2f* m = map.ptr<cv::Vec2f>(r);
      uchar* v = out.valid.ptr<uchar>(r);
      for (int c = 0; c < cols; ++c) {
        v[c] = (m[c][0] >= 0.5f && m[c][0] <= w && m[c][1] >= 0.5f && m[c][1] <= h) ? 255 : 0;
      }
    }
    return out;
  }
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
