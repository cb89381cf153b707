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
//
// Hard cases for the tests (issue 23), each with the truth unchanged: a marker cut by the image
// border (`clip_marker`), a marker with a corner hidden under a clod (`hide_marker`), undercut
// walls (`undercut_mm`: each wall bulges outwards at mid-depth, the boundary is then no function
// of x; the truth is the polygon's area, shoelace against the surface line), barrel distortion
// with known coefficients (`distortion`, OpenCV's model, see board.h CameraModel), motion blur,
// soil crumbs on the board inside the cavity, strong side light (a steep gradient and the hard
// shadow of the lit-side wall on the board) and a wet, dark board (`board_reflectance`).
#ifndef SOILBIN_IMAGING_SYNTHETIC_H_
#define SOILBIN_IMAGING_SYNTHETIC_H_

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/imaging/board.h"
#include "soilbin/imaging/frame.h"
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
  // Print a ChArUco board instead of the markers, centred at x = 0, its bottom edge one square
  // below checker_bottom_z_mm.
  bool charuco = false;
  CharucoLayout charuco_board;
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

  // Marker position (0 TL, 1 TR, 2 BR, 3 BL; -1 none) cut by the image border: the frame is
  // shifted up (0, 1) or down (2, 3) so `clip_fraction` of the marker's height lies outside.
  int clip_marker = -1;
  double clip_fraction = 0.3;
  // Marker position with a soil clod over its outer corner, covering `hide_fraction` of its side.
  int hide_marker = -1;
  double hide_fraction = 0.35;
  // Outward bulge of each wall at mid-depth (mm); > 0 undercuts the walls below the surface.
  double undercut_mm = 0.0;
  // Lens distortion of the camera: k1, k2, p1, p2, k3 (k1 < 0: barrel).
  std::array<double, 5> distortion{};
  // Motion blur: a line kernel of this length (px) at this angle (degrees from horizontal).
  double motion_blur_px = 0.0;
  double motion_blur_deg = 0.0;
  // Soil crumbs (2-8 mm) stuck on the board inside the cavity, away from its boundary.
  int crumbs = 0;
  // Strong light from the left, 0..1: a gradient of this strength across the frame and the hard
  // shadow of the left wall on the board inside the cavity (up to 25 mm wide at 1).
  double side_light = 0.0;
  // Board reflectance relative to the light board (0.35: wet and dark); wet soil darkens too.
  // Below 1 the markers get their own white paper margin.
  double board_reflectance = 1.0;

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
  cv::Matx33d image_from_board = cv::Matx33d::eye();  // Board mm -> ideal pixels.
  CameraModel camera;  // The true camera matrix and distortion (zero without a lens model).
};

Result<SyntheticFrame> RenderSyntheticFrame(const SyntheticFrameOptions& options);

// The hard cases of the validation set, each applied to a frame's options at a fixed strength:
//   clipped-marker  marker 0 at the frame's top edge, roll 4     (drop it: 3 markers calibrate)
//   hidden-marker   a clod over 10 % of marker 1's outer corner  (drop it)
//   undercut        p >= 3, walls bulge 0.25 h out at mid-depth  (follow the contour)
//   barrel          k1 = -0.08, k2 = 0.02 (kBarrelK1, kBarrelK2) (undistort with the camera)
//   motion-blur     a 2 mm streak at 30 degrees                  (correct area, or flagged)
//   crumbs          8 crumbs on the board inside the cavity      (ignored)
//   side-light      side_light 0.8                               (correct area, or flagged)
//   dark-board      board_reflectance 0.35                       (correct area, or flagged)
enum class SyntheticCase {
  kClean,
  kClippedMarker,
  kHiddenMarker,
  kUndercut,
  kBarrel,
  kMotionBlur,
  kCrumbs,
  kSideLight,
  kDarkBoard,
};
inline constexpr double kBarrelK1 = -0.08;
inline constexpr double kBarrelK2 = 0.02;
const char* ToString(SyntheticCase c);
std::optional<SyntheticCase> SyntheticCaseFromString(std::string_view s);
std::vector<SyntheticCase> AllSyntheticCases();
void ApplySyntheticCase(SyntheticCase c, SyntheticFrameOptions* options);

// A validation set: `count` scenes drawn at random (one seed) as the lab photographs them, the
// cases taken in turn. Per frame i (u uniform in [0, 1), drawn in this order): yaw
// (2u - 1) max_tilt, pitch (2u - 1) pitch_fraction max_tilt, roll (2u - 1) 3 degrees, distance
// distance_min + distance_range u, light gradient light_min + light_range u, shape exponent
// p = 1.6 + 1.4 u, cavity centre (2u - 1) 30 mm, area A = area_min + (area_max - area_min) u
// and depth / half-width ratio r = 0.5 + u (the article: 114 mm / 75 mm = 1.5), so that with
// A = 2 h D p / (p + 1) and D = r h the half-width is h = sqrt(A (p + 1) / (2 r p)); frame seed
// seed * 1000 + i. The case is applied last, then the barrel lens when `barrel_lens` (one camera
// for the whole set, as in the lab).
struct SyntheticSetOptions {
  int count = 4;
  int width_px = 1600;
  int height_px = 1067;
  std::uint32_t seed = 1;
  double max_tilt_deg = 20.0;
  double pitch_fraction = 0.6;
  double distance_min_mm = 900.0;
  double distance_range_mm = 400.0;
  double light_min = 0.15;
  double light_range = 0.35;
  double area_min_mm2 = 2000.0;
  double area_max_mm2 = 9000.0;
  int jpeg_quality = 88;  // 0: no JPEG round trip.
  std::vector<SyntheticCase> cases = {SyntheticCase::kClean};
  bool barrel_lens = false;

  bool IsValid(std::string* error) const;
};

struct SyntheticSetFrame {
  SyntheticCase the_case = SyntheticCase::kClean;
  SyntheticFrameOptions options;
};

std::vector<SyntheticSetFrame> SyntheticFrameSet(const SyntheticSetOptions& options);

// Checkerboard frames for the camera calibration (11 x 7 inner corners, 40 mm squares, bottom
// row 100 mm below the board origin; or the default 12 x 8 ChArUco board with 40 mm squares and
// 30 mm markers, its bottom edge 140 mm below) through the barrel lens of the `barrel` case, in
// poses drawn from `pose_seed`: yaw within 20, pitch 15, roll 5 degrees, distance 700-820 mm, aimed
// within 40 mm of the board centre; frame i has seed frame_seed + i.
struct SyntheticCameraSetOptions {
  CalibrationTarget target = CalibrationTarget::kCheckerboard;  // kCharuco: the default layout.
  int count = 8;
  int width_px = 1600;
  int height_px = 1067;
  std::uint32_t pose_seed = 10;
  std::uint32_t frame_seed = 100;
};
inline constexpr int kSyntheticCheckerCornersX = 11;
inline constexpr int kSyntheticCheckerCornersY = 7;
inline constexpr double kSyntheticCheckerSquareMm = 40.0;
std::vector<SyntheticFrameOptions> SyntheticCameraFrameSet(
    const SyntheticCameraSetOptions& options);

// A synthetic frame analysed and judged against its truth: within `tolerance` (relative area
// error) and not flagged; flagged with the reason (the numbers kept); failed with an error; or
// silently off: reported ok but further than `tolerance` from the true area, which must never
// happen.
enum class SyntheticVerdict { kWithin, kFlagged, kError, kSilentlyOff };
const char* ToString(SyntheticVerdict v);  // "ok", "flagged", "error", "SILENTLY-OFF"

struct SyntheticCheck {
  FrameSummary summary;
  double true_area_mm2 = 0.0;
  double area_mm2 = 0.0;    // NaN without a rupture.
  double area_error = 0.0;  // area / true - 1; NaN without a rupture.
  SyntheticVerdict verdict = SyntheticVerdict::kError;
};

SyntheticCheck CheckSyntheticFrame(const SyntheticFrame& frame, const FrameOptions& options,
                                   double tolerance = 0.01);

// Horizontal motion blur over `length_px` pixels (camera shake in synthetic video frames).
cv::Mat MotionBlur(const cv::Mat& image, double length_px);

}  // namespace soilbin::imaging

#endif  // SOILBIN_IMAGING_SYNTHETIC_H_
