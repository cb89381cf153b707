#include "soilbin/imaging/synthetic.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/aruco.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "soilbin/core/check.h"

namespace soilbin::imaging {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRoughnessWavelengthMm = 23.0;
constexpr double kMaxRasterPixels = 6.0e6;

cv::Matx33d Rotation(double yaw, double pitch, double roll) {
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cr = std::cos(roll), sr = std::sin(roll);
  const cv::Matx33d ry(cy, 0, sy, 0, 1, 0, -sy, 0, cy);
  const cv::Matx33d rx(1, 0, 0, 0, cp, -sp, 0, sp, cp);
  const cv::Matx33d rz(cr, -sr, 0, sr, cr, 0, 0, 0, 1);
  return rz * rx * ry;
}

// Smooth noise with features of about `feature_px`, zero mean and unit SD, `rows` x `cols`.
cv::Mat SmoothNoise(int rows, int cols, double feature_px, std::mt19937& rng) {
  const int sr = std::max(2, static_cast<int>(rows / std::max(feature_px, 1.0)) + 2);
  const int sc = std::max(2, static_cast<int>(cols / std::max(feature_px, 1.0)) + 2);
  cv::Mat small(sr, sc, CV_32F);
  std::normal_distribution<float> n(0.f, 1.f);
  for (int r = 0; r < sr; ++r) {
    for (int c = 0; c < sc; ++c) small.at<float>(r, c) = n(rng);
  }
  cv::Mat big;
  cv::resize(small, big, cv::Size(cols, rows), 0, 0, cv::INTER_CUBIC);
  return big;
}

}  // namespace

bool SyntheticFrameOptions::IsValid(std::string* error) const {
  if (width_px < 64 || height_px < 64 || width_px > 12000 || height_px > 12000) {
    *error = fmt::format("frame size must be 64..12000 px, got {} x {}", width_px, height_px);
    return false;
  }
  if (!layout.IsValid(error)) return false;
  if (marker_ids.size() != 4) {
    *error = "marker_ids must list 4 ids (TL, TR, BR, BL), -1 for none";
    return false;
  }
  if (checkerboard && !checker.IsValid(error)) return false;
  if (charuco && !charuco_board.IsValid(error)) return false;
  if (soil) {
    if (!(rupture_half_width_mm >= 0) || !(rupture_depth_mm >= 0)) {
      *error = "rupture half width and depth must be >= 0";
      return false;
    }
    if (!(shape_exponent >= 1.0)) {
      *error = fmt::format("shape_exponent must be >= 1, got {}", shape_exponent);
      return false;
    }
    if (!(boundary_roughness_mm >= 0) ||
        (rupture_depth_mm > 0 && boundary_roughness_mm >= rupture_depth_mm)) {
      *error = "boundary_roughness_mm must be in [0, rupture_depth_mm)";
      return false;
    }
  }
  if (!(distance_mm > 100)) {
    *error = fmt::format("distance_mm must be > 100, got {}", distance_mm);
    return false;
  }
  if (std::abs(yaw_deg) > 60 || std::abs(pitch_deg) > 60 || std::abs(roll_deg) > 60) {
    *error = "yaw, pitch and roll must be within +-60 degrees";
    return false;
  }
  if (!(noise_sd >= 0) || !(blur_px >= 0) || jpeg_quality < 0 || jpeg_quality > 100) {
    *error = "noise_sd and blur_px must be >= 0, jpeg_quality in 0..100";
    return false;
  }
  if (clip_marker < -1 || clip_marker > 3 || hide_marker < -1 || hide_marker > 3) {
    *error = "clip_marker and hide_marker must be -1 or a marker position 0..3";
    return false;
  }
  if (!(clip_fraction > -0.5 && clip_fraction < 1) || !(hide_fraction > 0 && hide_fraction < 1)) {
    *error = "clip_fraction must be in (-0.5, 1), hide_fraction in (0, 1)";
    return false;
  }
  if (!(undercut_mm >= 0) || !(motion_blur_px >= 0) || crumbs < 0 ||
      !(side_light >= 0 && side_light <= 1) ||
      !(board_reflectance > 0.05 && board_reflectance <= 1.2)) {
    *error =
        "undercut_mm, motion_blur_px and crumbs must be >= 0, side_light in [0, 1], "
        "board_reflectance in (0.05, 1.2]";
    return false;
  }
  for (double d : distortion) {
    if (!std::isfinite(d) || std::abs(d) > 2) {
      *error = "distortion coefficients must be finite and within +-2";
      return false;
    }
  }
  if (!(light_gradient >= 0 && light_gradient < 1) || !(vignette >= 0 && vignette < 1) ||
      !(shadow_strength >= 0 && shadow_strength < 1)) {
    *error = "light_gradient, vignette and shadow_strength must be in [0, 1)";
    return false;
  }
  return true;
}

Result<SyntheticFrame> RenderSyntheticFrame(const SyntheticFrameOptions& o) {
  std::string error;
  if (!o.IsValid(&error)) return InvalidArgumentError("synthetic frame options: " + error);
  std::mt19937 rng(o.seed);
  SyntheticFrame out;

  // --- Camera: board (x, z, 1) -> image (u, v, 1). -----------------------------------------
  const double f = o.focal_px > 0 ? o.focal_px : 0.92 * o.width_px * 1000.0 / 700.0;
  cv::Matx33d k(f, 0, 0.5 * o.width_px - 0.5, 0, f, 0.5 * o.height_px - 0.5, 0, 0, 1);
  const cv::Matx33d rot =
      Rotation(o.yaw_deg * kDegToRad, o.pitch_deg * kDegToRad, o.roll_deg * kDegToRad);
  const cv::Vec3d e1 = rot * cv::Vec3d(1, 0, 0);
  const cv::Vec3d e2 = rot * cv::Vec3d(0, -1, 0);
  const cv::Vec3d t = cv::Vec3d(0, 0, o.distance_mm) - o.look_at_x_mm * e1 - o.look_at_z_mm * e2;
  const cv::Matx33d rt(e1[0], e2[0], t[0], e1[1], e2[1], t[1], e1[2], e2[2], t[2]);
  if (o.clip_marker >= 0 && !o.checkerboard) {
    // Shift the principal point so the marker sticks out of the top (positions 0, 1) or bottom
    // (2, 3) of the frame by clip_fraction of its height (a roll keeps its neighbour inside).
    double v0 = 1e9, v1 = -1e9;
    for (const auto& c : o.layout.CornersMm(o.clip_marker)) {
      const cv::Vec3d p = k * rt * cv::Vec3d(c.x, c.y, 1);
      v0 = std::min(v0, p[1] / p[2]);
      v1 = std::max(v1, p[1] / p[2]);
    }
    const bool top = o.clip_marker == 0 || o.clip_marker == 1;
    const double h = v1 - v0;
    k(1, 2) += top ? (-o.clip_fraction * h - v0) : (o.height_px - 1 + o.clip_fraction * h - v1);
  }
  out.image_from_board = k * rt;
  out.camera.image_width_px = o.width_px;
  out.camera.image_height_px = o.height_px;
  out.camera.camera_matrix = k;
  out.camera.distortion = o.distortion;
  const cv::Matx33d board_from_image = out.image_from_board.inv();

  // --- Truth. --------------------------------------------------------------------------------
  out.true_surface.intercept_mm = o.surface_z_mm;
  out.true_surface.slope = o.surface_slope;
  const double phase = std::uniform_real_distribution<double>(0, 2 * std::numbers::pi)(rng);
  auto depth_at = [&](double x) {
    if (!o.soil || o.rupture_half_width_mm <= 0) return 0.0;
    const double u = (x - o.rupture_center_x_mm) / o.rupture_half_width_mm;
    if (std::abs(u) >= 1.0) return 0.0;
    const double base = o.rupture_depth_mm * (1.0 - std::pow(std::abs(u), o.shape_exponent));
    const double rough =
        o.rupture_depth_mm > 0
            ? 1.0 + o.boundary_roughness_mm / o.rupture_depth_mm *
                        std::sin(2 * std::numbers::pi * x / kRoughnessWavelengthMm + phase)
            : 1.0;
    return base * rough;
  };
  auto boundary_z = [&](double x) { return out.true_surface.ZAt(x) - depth_at(x); };
  if (o.soil && o.rupture_half_width_mm > 0 && o.rupture_depth_mm > 0) {
    const double x0 = o.rupture_center_x_mm - o.rupture_half_width_mm;
    const int n = std::max(200, static_cast<int>(2 * o.rupture_half_width_mm / 0.02));
    double max_d = 0.0;
    for (int i = 0; i <= n; ++i) {
      double x = x0 + 2 * o.rupture_half_width_mm * i / n;
      const double d = depth_at(x);
      const double z = boundary_z(x);
      if (o.undercut_mm > 0) {
        // Walls pushed outwards, most at mid-depth: x no longer increases along the boundary.
        const double side = x < o.rupture_center_x_mm ? -1.0 : 1.0;
        x += side * o.undercut_mm *
             std::sin(std::numbers::pi * std::clamp(d / o.rupture_depth_mm, 0.0, 1.0));
      }
      out.true_boundary.push_back({x, z});
      max_d = std::max(max_d, d);
    }
    out.true_area_mm2 = profile::TrapezoidArea(out.true_boundary, out.true_surface);
    out.true_width_mm = 2 * o.rupture_half_width_mm;
    out.true_depth_mm = max_d;
  }

  // --- Board-plane raster covering the visible part of the plane. -----------------------------
  double bx0 = 1e9, bx1 = -1e9, bz0 = 1e9, bz1 = -1e9;
  for (const auto& c : {cv::Point2d(0, 0), cv::Point2d(o.width_px, 0),
                        cv::Point2d(o.width_px, o.height_px), cv::Point2d(0, o.height_px)}) {
    const cv::Vec3d p = board_from_image * cv::Vec3d(c.x, c.y, 1);
    if (p[2] == 0) return InvalidArgumentError("synthetic camera sees the board edge-on");
    bx0 = std::min(bx0, p[0] / p[2]);
    bx1 = std::max(bx1, p[0] / p[2]);
    bz0 = std::min(bz0, p[1] / p[2]);
    bz1 = std::max(bz1, p[1] / p[2]);
  }
  bx0 = std::max(bx0 - 5, -3000.0);
  bx1 = std::min(bx1 + 5, 3000.0);
  bz0 = std::max(bz0 - 5, -3000.0);
  bz1 = std::min(bz1 + 5, 3000.0);
  const double cam_mm_per_px = o.distance_mm / f;
  double ppm = 1.3 / cam_mm_per_px;
  const double area_mm2 = (bx1 - bx0) * (bz1 - bz0);
  ppm = std::min(ppm, std::sqrt(kMaxRasterPixels / area_mm2));
  const int rcols = static_cast<int>(std::ceil((bx1 - bx0) * ppm));
  const int rrows = static_cast<int>(std::ceil((bz1 - bz0) * ppm));
  auto rx = [&](int c) { return bx0 + (c + 0.5) / ppm; };
  auto rz = [&](int r) { return bz1 - (r + 0.5) / ppm; };

  // Board extent.
  const ArucoLayout& L = o.layout;
  const double board_x0 = -0.5 * L.marker_dx_mm - 1.2 * L.marker_side_mm - 30;
  const double board_x1 = -board_x0;
  const double board_z1 = L.marker_dy_mm + 0.5 * L.marker_side_mm + 40;

  cv::Mat raster(rrows, rcols, CV_32FC3);
  const cv::Mat wall_noise = SmoothNoise(rrows, rcols, 30 * ppm, rng);
  const cv::Mat board_noise = SmoothNoise(rrows, rcols, 60 * ppm, rng);
  const cv::Mat soil_n1 = SmoothNoise(rrows, rcols, 25 * ppm, rng);
  const cv::Mat soil_n2 = SmoothNoise(rrows, rcols, 6 * ppm, rng);
  const cv::Mat soil_n3 = SmoothNoise(rrows, rcols, 1.5 * ppm, rng);
  cv::Mat grain(rrows, rcols, CV_32F);
  cv::RNG grain_rng(o.seed * 2246822519u + 7);
  grain_rng.fill(grain, cv::RNG::NORMAL, 0.0, 1.0);
  const float refl = static_cast<float>(o.board_reflectance);
  const cv::Vec3f board_col = cv::Vec3f(222, 226, 229) * refl;  // BGR, near neutral, warm.
  const cv::Vec3f wall_col(70, 75, 80);
  // Sandy loam brown; wet soil (with the wet board) darker.
  const cv::Vec3f soil_col = cv::Vec3f(62, 92, 128) * std::min(1.0f, 0.55f + 0.45f * refl);
  // Left wall of the (unperturbed) cavity at depth d below the surface, for the side light.
  auto left_wall_x = [&](double d) {
    const double u = std::pow(std::clamp(1.0 - d / std::max(o.rupture_depth_mm, 1e-9), 0.0, 1.0),
                              1.0 / o.shape_exponent);
    return o.rupture_center_x_mm - u * o.rupture_half_width_mm;
  };
  const double side_shadow_mm = 25.0 * o.side_light;

  for (int r = 0; r < rrows; ++r) {
    const double z = rz(r);
    cv::Vec3f* row = raster.ptr<cv::Vec3f>(r);
    for (int c = 0; c < rcols; ++c) {
      const double x = rx(c);
      const bool on_board = x >= board_x0 && x <= board_x1 && z <= board_z1;
      cv::Vec3f col;
      if (on_board) {
        col = board_col * (1.0f + 0.015f * board_noise.at<float>(r, c)) +
              cv::Vec3f::all(1.2f * grain.at<float>(r, c));
        if (o.soil) {
          // Soft shadow on the board above the soil, deeper inside the cavity.
          const double above = z - boundary_z(x);
          if (above > 0) {
            const bool in_cavity = depth_at(x) > 0;
            const double s = in_cavity ? o.shadow_strength * std::exp(-above / 18.0) *
                                             std::min(1.0, depth_at(x) / 20.0)
                                       : 0.3 * o.shadow_strength * std::exp(-above / 4.0);
            col *= static_cast<float>(1.0 - s);
            if (in_cavity && side_shadow_mm > 0) {
              // Hard shadow of the left wall (light from the left), a 1 mm penumbra.
              const double dx = x - left_wall_x(out.true_surface.ZAt(x) - z);
              const double in_shadow = std::clamp((side_shadow_mm - dx) / 1.0 + 0.5, 0.0, 1.0);
              col *= static_cast<float>(1.0 - 0.55 * o.side_light * in_shadow);
            }
          }
        }
      } else {
        col = wall_col * (1.0f + 0.1f * wall_noise.at<float>(r, c));
      }
      row[c] = col;
    }
  }

  // Printed targets.
  if (o.charuco) {
    // OpenCV's own drawing of the board at the raster's resolution, its black pasted on the board.
    const auto& cb = o.charuco_board;
    const auto board = cv::aruco::CharucoBoard::create(
        cb.squares_x, cb.squares_y, static_cast<float>(cb.square_mm),
        static_cast<float>(cb.marker_mm),
        cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50));
    const double w_mm = cb.squares_x * cb.square_mm, h_mm = cb.squares_y * cb.square_mm;
    const double z_top = o.checker_bottom_z_mm - cb.square_mm + h_mm;
    const cv::Point2d tl((-0.5 * w_mm - bx0) * ppm, (bz1 - z_top) * ppm);
    const cv::Size size(static_cast<int>(std::lround(w_mm * ppm)),
                        static_cast<int>(std::lround(h_mm * ppm)));
    cv::Mat print;
    board->draw(size, print, 0, 1);
    const int x0 = static_cast<int>(std::lround(tl.x)), y0 = static_cast<int>(std::lround(tl.y));
    for (int r = std::max(0, -y0); r < print.rows && y0 + r < raster.rows; ++r) {
      const std::uint8_t* in = print.ptr<std::uint8_t>(r);
      cv::Vec3f* row = raster.ptr<cv::Vec3f>(y0 + r);
      for (int c = std::max(0, -x0); c < print.cols && x0 + c < raster.cols; ++c) {
        if (in[c] < 128) row[x0 + c] = cv::Vec3f(25, 25, 25);
      }
    }
  } else if (o.checkerboard) {
    const auto& cb = o.checker;
    const double sq = cb.square_mm;
    // Squares: (inner_x + 1) x (inner_y + 1); inner corner (i, j) at x = (i - (nx-1)/2) sq,
    // z = bottom + (ny - 1 - j) sq.
    for (int j = -1; j < cb.inner_corners_y; ++j) {
      for (int i = -1; i < cb.inner_corners_x; ++i) {
        if (((i + j) & 1) != 0) continue;
        const double x0 = (i - 0.5 * (cb.inner_corners_x - 1)) * sq;
        const double zt = o.checker_bottom_z_mm + (cb.inner_corners_y - 1 - j) * sq;
        const cv::Point2d a((x0 - bx0) * ppm, (bz1 - zt) * ppm);
        const cv::Point2d b((x0 + sq - bx0) * ppm, (bz1 - (zt - sq)) * ppm);
        cv::rectangle(raster, cv::Point(static_cast<int>(a.x * 16), static_cast<int>(a.y * 16)),
                      cv::Point(static_cast<int>(b.x * 16), static_cast<int>(b.y * 16)),
                      cv::Scalar(25, 25, 25), cv::FILLED, cv::LINE_AA, 4);
      }
    }
  } else {
    const auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
    for (int pos = 0; pos < 4; ++pos) {
      const int id = o.marker_ids[static_cast<std::size_t>(pos)];
      if (id < 0) continue;
      if (id >= 50) return InvalidArgumentError(fmt::format("marker id {} not in DICT_4X4_50", id));
      const auto corners = L.CornersMm(pos);  // TL TR BR BL of position `pos`.
      if (o.board_reflectance != 1.0) {
        // Printed on white paper with a one-cell margin, glued on the (dark) board.
        const double m = L.marker_side_mm / 6.0;
        const cv::Point a(static_cast<int>((corners[0].x - m - bx0) * ppm * 16),
                          static_cast<int>((bz1 - corners[0].y - m) * ppm * 16));
        const cv::Point b(static_cast<int>((corners[2].x + m - bx0) * ppm * 16),
                          static_cast<int>((bz1 - corners[2].y + m) * ppm * 16));
        cv::rectangle(raster, a, b, cv::Scalar(226, 229, 231), cv::FILLED, cv::LINE_AA, 4);
      }
      // Marker bitmap at 8 px per bit, placed with sub-pixel precision (affine warp).
      constexpr int kBits = 6;  // 4 x 4 data bits and a 1-bit black border.
      constexpr int kPxPerBit = 8;
      cv::Mat m;
      cv::aruco::drawMarker(dict, id, kBits * kPxPerBit, m, 1);
      cv::Mat mf;
      m.convertTo(mf, CV_32F, (228.0 - 22.0) / 255.0, 22.0);
      const double scale = L.marker_side_mm * ppm / m.cols;
      const double c0 = (corners[0].x - bx0) * ppm, r0 = (bz1 - corners[0].y) * ppm;
      const cv::Rect box(static_cast<int>(std::floor(c0)) - 2, static_cast<int>(std::floor(r0)) - 2,
                         static_cast<int>(std::ceil(L.marker_side_mm * ppm)) + 5,
                         static_cast<int>(std::ceil(L.marker_side_mm * ppm)) + 5);
      const cv::Rect clipped = box & cv::Rect(0, 0, rcols, rrows);
      if (clipped.area() == 0) continue;
      // Marker pixel (i, j) centre -> raster (c0 + (i + 0.5) scale - 0.5, ...), minus the box.
      const cv::Matx23d a(scale, 0, c0 + 0.5 * scale - 0.5 - clipped.x, 0, scale,
                          r0 + 0.5 * scale - 0.5 - clipped.y);
      cv::Mat warped, cover;
      cv::warpAffine(mf, warped, cv::Mat(a), clipped.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                     cv::Scalar(0));
      cv::warpAffine(cv::Mat(m.size(), CV_32F, cv::Scalar(1.0)), cover, cv::Mat(a), clipped.size(),
                     cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
      for (int r = 0; r < clipped.height; ++r) {
        for (int c = 0; c < clipped.width; ++c) {
          const float w = cover.at<float>(r, c);
          if (w <= 0) continue;
          cv::Vec3f& px = raster.at<cv::Vec3f>(clipped.y + r, clipped.x + c);
          const float v = warped.at<float>(r, c);  // Already premultiplied by the coverage.
          px = px * (1 - w) + cv::Vec3f(v, v, v);
        }
      }
    }
  }

  // Soil below the boundary, with sub-pixel vertical coverage for a clean truth.
  if (o.soil) {
    // With undercut walls the cavity is a polygon (anti-aliased coverage) cut out of the soil
    // below the surface line.
    cv::Mat cavity;  // CV_32F coverage, 4 x 4 supersampled.
    if (o.undercut_mm > 0 && !out.true_boundary.empty()) {
      cavity = cv::Mat::zeros(rrows, rcols, CV_32F);
      constexpr int kSub = 4;
      double c0 = 1e9, c1 = -1e9, r0 = 1e9, r1 = -1e9;
      for (const auto& p : out.true_boundary) {
        c0 = std::min(c0, (p.x_mm - bx0) * ppm - 0.5);
        c1 = std::max(c1, (p.x_mm - bx0) * ppm - 0.5);
        r0 = std::min(r0, (bz1 - p.z_mm) * ppm - 0.5);
        r1 = std::max(r1, (bz1 - p.z_mm) * ppm - 0.5);
      }
      const cv::Rect box =
          cv::Rect(static_cast<int>(std::floor(c0)) - 2, static_cast<int>(std::floor(r0)) - 2,
                   static_cast<int>(c1 - c0) + 6, static_cast<int>(r1 - r0) + 6) &
          cv::Rect(0, 0, rcols, rrows);
      cv::Mat fine = cv::Mat::zeros(box.height * kSub, box.width * kSub, CV_8U);
      // Raster coordinate u of sub-pixel j: u = (j + 0.5) / kSub - 0.5.
      std::vector<cv::Point> poly;
      for (const auto& p : out.true_boundary) {
        const double u = (p.x_mm - bx0) * ppm - 0.5 - box.x, v = (bz1 - p.z_mm) * ppm - 0.5 - box.y;
        poly.emplace_back(static_cast<int>(std::lround((kSub * (u + 0.5) - 0.5) * 256)),
                          static_cast<int>(std::lround((kSub * (v + 0.5) - 0.5) * 256)));
      }
      cv::fillPoly(fine, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(255), cv::LINE_8, 8);
      cv::Mat coarse;
      cv::resize(fine, coarse, box.size(), 0, 0, cv::INTER_AREA);
      coarse.convertTo(cavity(box), CV_32F, 1.0 / 255.0);
    }
    for (int c = 0; c < rcols; ++c) {
      const double x = rx(c);
      const double zb = cavity.empty() ? boundary_z(x) : out.true_surface.ZAt(x);
      for (int r = 0; r < rrows; ++r) {
        const double z = rz(r);
        double cover = std::clamp(0.5 + (zb - z) * ppm, 0.0, 1.0);
        if (!cavity.empty()) cover *= 1.0 - cavity.at<float>(r, c);
        if (cover <= 0) continue;
        const float tex = 1.0f + 0.12f * soil_n1.at<float>(r, c) + 0.10f * soil_n2.at<float>(r, c) +
                          0.08f * soil_n3.at<float>(r, c) + 0.06f * grain.at<float>(r, c);
        const cv::Vec3f sc = soil_col * std::max(0.3f, tex);
        cv::Vec3f& px = raster.at<cv::Vec3f>(r, c);
        px = px * static_cast<float>(1 - cover) + sc * static_cast<float>(cover);
      }
    }
    // Clods lying on the undisturbed surface, away from the cavity edges.
    const double width_m = (bx1 - bx0) / 1000.0;
    std::poisson_distribution<int> count(o.clods_per_m * width_m);
    std::uniform_real_distribution<double> ux(bx0, bx1), u01(0, 1);
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
      const double x = ux(rng);
      const double rad = 3.0 + 8.0 * u01(rng);
      if (std::abs(x - o.rupture_center_x_mm) < o.rupture_half_width_mm + rad + 25) continue;
      const double zc = out.true_surface.ZAt(x) + (u01(rng) - 0.2) * rad * 0.8;
      const cv::Point centre(static_cast<int>((x - bx0) * ppm * 16),
                             static_cast<int>((bz1 - zc) * ppm * 16));
      const cv::Size axes(static_cast<int>(rad * ppm * 16),
                          static_cast<int>(rad * (0.6 + 0.3 * u01(rng)) * ppm * 16));
      const float shade = static_cast<float>(0.75 + 0.4 * u01(rng));
      cv::ellipse(raster, centre, axes, 360 * u01(rng), 0, 360,
                  cv::Scalar(soil_col[0] * shade, soil_col[1] * shade, soil_col[2] * shade),
                  cv::FILLED, cv::LINE_AA, 4);
    }
    // Crumbs stuck on the board inside the cavity, clear of its boundary.
    for (int i = 0, tries = 0; i < o.crumbs && tries < 200 * (o.crumbs + 1); ++tries) {
      const double rad = 1.0 + 3.0 * u01(rng);
      const double x = o.rupture_center_x_mm + (2 * u01(rng) - 1) * 0.7 * o.rupture_half_width_mm;
      const double zs = out.true_surface.ZAt(x);
      const double zc = zs - u01(rng) * depth_at(x);
      if (zc - rad - 6 < boundary_z(x) || zc + rad + 3 > zs) continue;
      bool clear = true;
      for (const auto& p : out.true_boundary) {
        if (std::hypot(p.x_mm - x, p.z_mm - zc) < rad + 6) {
          clear = false;
          break;
        }
      }
      if (!clear) continue;
      const float shade = static_cast<float>(0.8 + 0.3 * u01(rng));
      cv::ellipse(raster,
                  cv::Point(static_cast<int>((x - bx0) * ppm * 16),
                            static_cast<int>((bz1 - zc) * ppm * 16)),
                  cv::Size(static_cast<int>(rad * ppm * 16),
                           static_cast<int>(rad * (0.6 + 0.4 * u01(rng)) * ppm * 16)),
                  360 * u01(rng), 0, 360,
                  cv::Scalar(soil_col[0] * shade, soil_col[1] * shade, soil_col[2] * shade),
                  cv::FILLED, cv::LINE_AA, 4);
      ++i;
    }
  }
  if (o.hide_marker >= 0 && !o.checkerboard) {
    // A clod over the marker's outer bottom corner.
    const auto c = L.CornersMm(o.hide_marker);
    const cv::Point2d corner = (o.hide_marker == 0 || o.hide_marker == 3) ? c[3] : c[2];
    const double rad = o.hide_fraction * L.marker_side_mm;
    cv::ellipse(raster,
                cv::Point(static_cast<int>((corner.x - bx0) * ppm * 16),
                          static_cast<int>((bz1 - corner.y) * ppm * 16)),
                cv::Size(static_cast<int>(rad * ppm * 16), static_cast<int>(rad * ppm * 16)), 0, 0,
                360, cv::Scalar(soil_col[0] * 0.8, soil_col[1] * 0.8, soil_col[2] * 0.8),
                cv::FILLED, cv::LINE_AA, 4);
  }

  // --- Photograph: warp the raster into the camera. ------------------------------------------
  const cv::Matx33d board_from_raster(1.0 / ppm, 0, bx0 + 0.5 / ppm, 0, -1.0 / ppm, bz1 - 0.5 / ppm,
                                      0, 0, 1);
  const cv::Matx33d raster_from_image = board_from_raster.inv() * board_from_image;
  cv::Mat img;
  const bool lens =
      std::any_of(o.distortion.begin(), o.distortion.end(), [](double d) { return d != 0.0; });
  if (!lens) {
    cv::warpPerspective(raster, img, cv::Mat(raster_from_image), cv::Size(o.width_px, o.height_px),
                        cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT,
                        cv::Scalar(60, 62, 65));
  } else {
    // Observed pixel -> ideal pixel (the lens inverted) -> raster, every 8th pixel, interpolated.
    constexpr int kStep = 8;
    const int crow = o.height_px / kStep + 2, ccol = o.width_px / kStep + 2;
    cv::Mat coarse(crow, ccol, CV_32FC2);
    for (int r = 0; r < crow; ++r) {
      for (int c = 0; c < ccol; ++c) {
        const cv::Point2d u = out.camera.Undistort(cv::Point2d(c * kStep, r * kStep));
        const cv::Vec3d p = raster_from_image * cv::Vec3d(u.x, u.y, 1);
        coarse.at<cv::Vec2f>(r, c) =
            cv::Vec2f(static_cast<float>(p[0] / p[2]), static_cast<float>(p[1] / p[2]));
      }
    }
    cv::Mat map(o.height_px, o.width_px, CV_32FC2);
    for (int r = 0; r < o.height_px; ++r) {
      const int r0 = r / kStep;
      const float tr = static_cast<float>(r - r0 * kStep) / kStep;
      cv::Vec2f* m = map.ptr<cv::Vec2f>(r);
      for (int c = 0; c < o.width_px; ++c) {
        const int c0 = c / kStep;
        const float tc = static_cast<float>(c - c0 * kStep) / kStep;
        m[c] = (1 - tr) * ((1 - tc) * coarse.at<cv::Vec2f>(r0, c0) +
                           tc * coarse.at<cv::Vec2f>(r0, c0 + 1)) +
               tr * ((1 - tc) * coarse.at<cv::Vec2f>(r0 + 1, c0) +
                     tc * coarse.at<cv::Vec2f>(r0 + 1, c0 + 1));
      }
    }
    cv::remap(raster, img, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
              cv::Scalar(60, 62, 65));
  }
  raster.release();
  // Lighting: a linear gradient across the frame (light from the left and above) and vignetting.
  const double ang = std::uniform_real_distribution<double>(-0.6, 0.6)(rng);
  const double gx = std::cos(ang), gy = std::sin(ang);
  for (int r = 0; r < img.rows; ++r) {
    const double v = (r - 0.5 * img.rows) / img.rows;
    cv::Vec3f* row = img.ptr<cv::Vec3f>(r);
    for (int c = 0; c < img.cols; ++c) {
      const double u = (c - 0.5 * img.cols) / img.cols;
      const double gain = (1.0 - o.light_gradient * (gx * u + gy * v)) *
                          (1.0 - o.vignette * 2.0 * (u * u + v * v)) *
                          (1.0 - 1.4 * o.side_light * u);
      row[c] *= static_cast<float>(gain);
    }
  }
  if (o.blur_px > 0.2) cv::GaussianBlur(img, img, cv::Size(), o.blur_px);
  if (o.motion_blur_px >= 1.0) {
    // Line kernel (camera shake during the exposure), anti-aliased, normalised.
    const int n = static_cast<int>(std::ceil(o.motion_blur_px)) | 1;
    cv::Mat kernel = cv::Mat::zeros(n + 2, n + 2, CV_32F);
    const double a = o.motion_blur_deg * kDegToRad, h = 0.5 * o.motion_blur_px;
    const double c0 = 0.5 * (n + 1);
    cv::line(kernel,
             cv::Point(static_cast<int>((c0 - h * std::cos(a)) * 16),
                       static_cast<int>((c0 - h * std::sin(a)) * 16)),
             cv::Point(static_cast<int>((c0 + h * std::cos(a)) * 16),
                       static_cast<int>((c0 + h * std::sin(a)) * 16)),
             cv::Scalar(1.0), 1, cv::LINE_AA, 4);
    kernel /= cv::sum(kernel)[0];
    cv::filter2D(img, img, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
  }
  if (o.noise_sd > 0) {
    cv::Mat noise(img.size(), CV_32FC3);
    cv::RNG cv_rng(o.seed * 2654435761u + 1);
    cv_rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(o.noise_sd));
    img += noise;
  }
  img.convertTo(out.image, CV_8UC3);
  if (o.jpeg_quality > 0) {
    std::vector<uchar> buf;
    cv::imencode(".jpg", out.image, buf, {cv::IMWRITE_JPEG_QUALITY, o.jpeg_quality});
    out.encoded.assign(buf.begin(), buf.end());
    out.image = cv::imdecode(buf, cv::IMREAD_COLOR);
  }
  return out;
}

const char* ToString(SyntheticCase c) {
  switch (c) {
    case SyntheticCase::kClean:
      return "clean";
    case SyntheticCase::kClippedMarker:
      return "clipped-marker";
    case SyntheticCase::kHiddenMarker:
      return "hidden-marker";
    case SyntheticCase::kUndercut:
      return "undercut";
    case SyntheticCase::kBarrel:
      return "barrel";
    case SyntheticCase::kMotionBlur:
      return "motion-blur";
    case SyntheticCase::kCrumbs:
      return "crumbs";
    case SyntheticCase::kSideLight:
      return "side-light";
    case SyntheticCase::kDarkBoard:
      return "dark-board";
  }
  return "?";
}

std::vector<SyntheticCase> AllSyntheticCases() {
  return {SyntheticCase::kClean,    SyntheticCase::kClippedMarker, SyntheticCase::kHiddenMarker,
          SyntheticCase::kUndercut, SyntheticCase::kBarrel,        SyntheticCase::kMotionBlur,
          SyntheticCase::kCrumbs,   SyntheticCase::kSideLight,     SyntheticCase::kDarkBoard};
}

std::optional<SyntheticCase> SyntheticCaseFromString(std::string_view s) {
  for (SyntheticCase c : AllSyntheticCases()) {
    if (s == ToString(c)) return c;
  }
  return std::nullopt;
}

void ApplySyntheticCase(SyntheticCase c, SyntheticFrameOptions* o) {
  switch (c) {
    case SyntheticCase::kClean:
      break;
    case SyntheticCase::kClippedMarker:
      // The top of marker 0 at the frame's edge (3 % of its height inside: its quiet zone cut;
      // OpenCV finds no marker cut deeper); rolled 4 degrees so marker 1 stays inside.
      o->clip_marker = 0;
      o->clip_fraction = -0.03;
      o->roll_deg = 4;
      break;
    case SyntheticCase::kHiddenMarker:
      o->hide_marker = 1;
      o->hide_fraction = 0.1;
      break;
    case SyntheticCase::kUndercut:
      // Steep walls (a box-like shape) pushed out by a quarter of the half width at mid-depth:
      // they overhang the cavity below the surface.
      o->shape_exponent = std::max(o->shape_exponent, 3.0);
      o->undercut_mm = 0.25 * o->rupture_half_width_mm;
      break;
    case SyntheticCase::kBarrel:
      o->distortion = {kBarrelK1, kBarrelK2, 0, 0, 0};
      break;
    case SyntheticCase::kMotionBlur: {
      // 2 mm on the board: camera mm per px is distance / focal.
      const double f = o->focal_px > 0 ? o->focal_px : 0.92 * o->width_px * 1000.0 / 700.0;
      o->motion_blur_px = 2.0 * f / o->distance_mm;
      o->motion_blur_deg = 30;
      break;
    }
    case SyntheticCase::kCrumbs:
      o->crumbs = 8;
      break;
    case SyntheticCase::kSideLight:
      o->side_light = 0.8;
      break;
    case SyntheticCase::kDarkBoard:
      o->board_reflectance = 0.35;
      break;
  }
}

cv::Mat MotionBlur(const cv::Mat& image, double length_px) {
  const int n = std::max(1, static_cast<int>(std::lround(length_px)));
  if (n <= 1) return image.clone();
  cv::Mat kernel = cv::Mat::ones(1, n, CV_32F) / static_cast<float>(n);
  cv::Mat out;
  cv::filter2D(image, out, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
  return out;
}

bool SyntheticSetOptions::IsValid(std::string* error) const {
  if (count < 1 || count > 100000) {
    *error = fmt::format("count must be 1..100000, got {}", count);
    return false;
  }
  if (!(area_min_mm2 > 0) || !(area_max_mm2 >= area_min_mm2)) {
    *error = "the areas must satisfy 0 < area_min <= area_max";
    return false;
  }
  if (!(max_tilt_deg >= 0 && max_tilt_deg <= 30)) {
    *error = "max_tilt_deg must be in [0, 30]";
    return false;
  }
  if (!(pitch_fraction >= 0 && pitch_fraction <= 1) || !(distance_min_mm > 0) ||
      !(distance_range_mm >= 0) || !(light_min >= 0) || !(light_range >= 0)) {
    *error = "pitch_fraction must be in [0, 1], the distance > 0 and the ranges >= 0";
    return false;
  }
  if (cases.empty()) {
    *error = "no cases";
    return false;
  }
  return true;
}

std::vector<SyntheticSetFrame> SyntheticFrameSet(const SyntheticSetOptions& o) {
  std::string error;
  SOILBIN_CHECK(o.IsValid(&error)) << error;
  std::vector<SyntheticSetFrame> out;
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int i = 0; i < o.count; ++i) {
    SyntheticSetFrame f;
    f.the_case = o.cases[static_cast<std::size_t>(i) % o.cases.size()];
    SyntheticFrameOptions& so = f.options;
    so.width_px = o.width_px;
    so.height_px = o.height_px;
    so.look_at_z_mm = -25;
    so.yaw_deg = (2 * u01(rng) - 1) * o.max_tilt_deg;
    so.pitch_deg = (2 * u01(rng) - 1) * o.pitch_fraction * o.max_tilt_deg;
    so.roll_deg = (2 * u01(rng) - 1) * 3.0;
    so.distance_mm = o.distance_min_mm + o.distance_range_mm * u01(rng);
    so.light_gradient = o.light_min + o.light_range * u01(rng);
    so.shape_exponent = 1.6 + 1.4 * u01(rng);
    so.rupture_center_x_mm = (2 * u01(rng) - 1) * 30;
    const double area = o.area_min_mm2 + (o.area_max_mm2 - o.area_min_mm2) * u01(rng);
    const double ratio = 0.5 + u01(rng);
    const double p = so.shape_exponent;
    so.rupture_half_width_mm = std::sqrt(area * (p + 1) / (2 * ratio * p));
    so.rupture_depth_mm = ratio * so.rupture_half_width_mm;
    so.jpeg_quality = o.jpeg_quality;
    so.seed = o.seed * 1000u + static_cast<std::uint32_t>(i);
    ApplySyntheticCase(f.the_case, &so);
    if (o.barrel_lens) ApplySyntheticCase(SyntheticCase::kBarrel, &so);
    out.push_back(std::move(f));
  }
  return out;
}

std::vector<SyntheticFrameOptions> SyntheticCameraFrameSet(const SyntheticCameraSetOptions& o) {
  std::vector<SyntheticFrameOptions> out;
  std::mt19937 rng(o.pose_seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < o.count; ++i) {
    SyntheticFrameOptions so;
    so.width_px = o.width_px;
    so.height_px = o.height_px;
    so.soil = false;
    so.checkerboard = o.target == CalibrationTarget::kCheckerboard;
    so.charuco = o.target == CalibrationTarget::kCharuco;
    so.checker.inner_corners_x = kSyntheticCheckerCornersX;
    so.checker.inner_corners_y = kSyntheticCheckerCornersY;
    so.checker.square_mm = kSyntheticCheckerSquareMm;
    so.checker_bottom_z_mm = -100;
    ApplySyntheticCase(SyntheticCase::kBarrel, &so);
    so.yaw_deg = 20 * u(rng);
    so.pitch_deg = 15 * u(rng);
    so.roll_deg = 5 * u(rng);
    so.distance_mm = 760 + 60 * u(rng);
    so.look_at_x_mm = 40 * u(rng);
    so.look_at_z_mm = 20 + 30 * u(rng);
    so.light_gradient = 0.2;
    so.seed = o.frame_seed + static_cast<std::uint32_t>(i);
    out.push_back(so);
  }
  return out;
}

const char* ToString(SyntheticVerdict v) {
  switch (v) {
    case SyntheticVerdict::kWithin:
      return "ok";
    case SyntheticVerdict::kFlagged:
      return "flagged";
    case SyntheticVerdict::kError:
      return "error";
    case SyntheticVerdict::kSilentlyOff:
      return "SILENTLY-OFF";
  }
  return "?";
}

SyntheticCheck CheckSyntheticFrame(const SyntheticFrame& frame, const FrameOptions& options,
                                   double tolerance) {
  SyntheticCheck c;
  c.summary = AnalyzeFrame(frame.image, options);
  c.true_area_mm2 = frame.true_area_mm2;
  c.area_mm2 = c.summary.rupture ? c.summary.rupture->area_mm2 : std::nan("");
  c.area_error = c.area_mm2 / c.true_area_mm2 - 1;
  if (c.summary.status.ok()) {
    c.verdict = std::abs(c.area_error) <= tolerance ? SyntheticVerdict::kWithin
                                                    : SyntheticVerdict::kSilentlyOff;
  } else {
    c.verdict = c.summary.flagged() ? SyntheticVerdict::kFlagged : SyntheticVerdict::kError;
  }
  return c;
}

}  // namespace soilbin::imaging
