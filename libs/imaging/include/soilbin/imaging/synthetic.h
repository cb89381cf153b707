// Synthetic photographs of a furrow cross-section against the profile board, with the true
// rupture boundary and area known, for tests, benchmarks and the docs.
//
// Scene (board mm, see board.h): a light matte board with the four DICT_4X4_50 markers (or a
// checkerboard), the undisturbed soil surface z_s(x) = surface_z_mm + surface_slope x, and a
// cavity of depth
//   d(x) = D (1 - |u|^p) (1 + (a / D) sin(2 pi x / 23 mm + phi)),  u = (x - x_c) / h, |u| < 1,
// so the true area is A = integral d dx (for a = 0 and p = 2: A = 4/3 h D), width 2h, depth D.
// Soil is brown with multi-scale texture, grains and clods lying on the undisturbed surface
// (outliers for the surface fit); the board carries a soft shadow inside the cavity. The board
// plane is photographed by a pinhole camera at `distance_mm`, turned by yaw/pitch/roll about the
// look-at point (up to ~20 degrees off square), with a lighting gradient, vignetting, optical
// blur, Gaussian sensor noise and JPEG compression.
#ifndef SOILBIN_IMAGING_SYNTHETIC_H_
#define SOILBIN_IMAGING_SYNTHETIC_H_

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/imaging/board.h"
#include "soilbin/profile/rupture.h"

namespace soilbin::imaging {

struct SyntheticFrameOptions {
  int width_px = 1600;
  int height_px = 1067;
  ArucoLayout layout;
  // Ids printed at the TL, TR, BR, BL marker positions; -1 leaves a position blank.
  std::vector<int> marker_ids = {0, 1, 2, 3};
  bool checkerboard = false;  // Print a checkerboard instead of the markers.
  CheckerboardLayout checker;
  double checker_bottom_z_mm = 0.0;  // z of the checkerboard's bottom row of inner corners.

  double surface_z_mm = -70.0;
  double surface_slope = 0.0;
  bool soil = true;  // false: the board alone, no soil in view.
  double rupture_center_x_mm = 0.0;
  double rupture_half_width_mm = 75.0;
  double rupture_depth_mm = 114.0;
  double shape_exponent = 2.0;
  double boundary_roughness_mm = 1.0;
  double clods_per_m = 12.0;

  double distance_mm = 1000.0;
  double yaw_deg = 0.0;    // About the vertical axis.
  double pitch_deg = 0.0;  // About the horizontal axis.
  double roll_deg = 0.0;   // About the optical axis.
  double focal_px = 0.0;   // 0: the 700 mm scene fills 92 % of the width at 1000 mm.
  double look_at_x_mm = 0.0;
  double look_at_z_mm = -70.0;

  double light_gradient = 0.3;  // Relative brightness change across the frame.
  double vignette = 0.15;
  double shadow_strength = 0.35;
  double blur_px = 0.7;
  double noise_sd = 2.5;  // 8-bit levels.
  int jpeg_quality = 88;  // 0: no JPEG round trip.
  std::uint32_t seed = 1;

  bool IsValid(std::string* error) const;
};

struct SyntheticFrame {
  cv::Mat image;        // 8-bit BGR, as decoded from `encoded` when JPEG is on.
  std::string encoded;  // The JPEG bytes (empty without JPEG).
  profile::SurfaceLine true_surface;
  std::vector<profile::ProfilePoint> true_boundary;  // Dense, surface to surface.
  double true_area_mm2 = 0.0;
  double true_width_mm = 0.0;
  double true_depth_mm = 0.0;
  cv::Matx33d image_from_board = cv::Matx33d::eye();
};

Result<SyntheticFrame> RenderSyntheticFrame(const SyntheticFrameOptions& options);

// Horizontal motion blur over `length_px` pixels (camera shake in synthetic video frames).
cv::Mat MotionBlur(const cv::Mat& image, double length_px);

}  // namespace soilbin::imaging

#endif  // SOILBIN_IMAGING_SYNTHETIC_H_
