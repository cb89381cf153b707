// The geometry of a soil-rupture cross-section in board coordinates.
//
// Coordinates: x is lateral (across the direction of travel) in mm, z is up in mm. A *profile* is
// the soil outline across the measuring cross-section, ordered from left to right: the undisturbed
// surface on both sides and, between them, the rupture boundary (the bottom and walls of the
// cavity left after the loosened soil is removed). The same routine serves photographs (see
// soilbin::imaging) and the DEM virtual soil bin (a cavity profile built from particles), so the
// API takes plain point vectors and knows nothing about images.
//
// Steps (docs/profile-area.md gives the equations):
//   1. Fit the original surface z_s(x) = a + b x robustly (least median of squares start, Tukey
//      biweight IRLS) to the outer parts of the profile on both sides (FitSurfaceLine), or take
//      the line through the two end points (SurfaceMode::kEndpoints, for a digitised cavity whose
//      ends lie on the surface).
//   2. Depth below the surface d_i = z_s(x_i) - z_i. The rupture is the run of the profile around
//      its deepest point where d exceeds the noise level tau = edge_sigmas * residual SD; at
//      each end the last segment is extended to d = 0 (linear), which gives the edge points
//      on the surface. (Walking on to d = 0 itself would follow the noisy surface.)
//   3. Area by the trapezoidal rule over the boundary polyline P_0..P_n (P_0, P_n on the surface):
//        A = sum_i (x_{i+1} - x_i) (d_i + d_{i+1}) / 2      [mm^2]
//      which is the exact area of the polygon bounded by the polyline and the surface line, also
//      when the boundary overhangs (x not monotone: the signed strips cancel).
//   4. Disturbed width W = x_n - x_0 at the surface; rupture depth D = max_i d_i (measured
//      vertically from the fitted surface).
//   5. Standard uncertainty of A from the surface fit, W * sd(z_s(x_c)) at the rupture centre
//      x_c, from boundary scatter (the surface residual SD per point, trapezoid weights) and
//      from the digitising resolution r (a common boundary offset, r / sqrt(12) times the
//      boundary length), combined in quadrature. The scale (calibration) uncertainty is not
//      included.
#ifndef SOILBIN_PROFILE_RUPTURE_H_
#define SOILBIN_PROFILE_RUPTURE_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::profile {

// One profile point in board coordinates.
struct ProfilePoint {
  double x_mm = 0.0;
  double z_mm = 0.0;
};

// The original soil surface z = intercept_mm + slope * x_mm, with the covariance of the fit.
struct SurfaceLine {
  double intercept_mm = 0.0;
  double slope = 0.0;  // dz/dx, dimensionless.
  double var_intercept_mm2 = 0.0;
  double var_slope = 0.0;
  double cov_intercept_slope_mm = 0.0;
  double residual_sd_mm = 0.0;  // Robust scale of the residuals of the points used.
  int num_points = 0;           // Points offered to the fit.
  int num_inliers = 0;          // Points with a non-zero final weight.

  double ZAt(double x_mm) const { return intercept_mm + slope * x_mm; }
  // Standard deviation of ZAt(x) from the fit covariance.
  double SdAt(double x_mm) const;
};

enum class SurfaceMode {
  kFitSides,   // Robust line through the undisturbed outer parts of the profile.
  kEndpoints,  // Line through the first and last profile points.
};
const char* ToString(SurfaceMode mode);
std::optional<SurfaceMode> SurfaceModeFromString(std::string_view s);  // "fit-sides", "endpoints"

struct SurfaceFitOptions {
  // Fraction of the profile's x extent used at each end as undisturbed surface, (0, 0.5).
  double side_fraction = 0.2;
  // Each side must offer at least this many points.
  int min_points_per_side = 3;
  // Tukey biweight tuning constant, in units of the robust residual scale.
  double tukey_c = 4.685;
  // Floor of the residual scale (mm): digitising resolution, so a perfect line stays stable.
  double min_scale_mm = 0.05;
  int max_iterations = 30;

  bool IsValid(std::string* error) const;
};

// Robust fit of the surface to the points whose x lies in the outer `side_fraction` of the x
// extent at both ends. Fails (kFailedPrecondition) when a side has too few points.
Result<SurfaceLine> FitSurfaceLine(const std::vector<ProfilePoint>& profile,
                                   const SurfaceFitOptions& options = {});

// The same robust fit to all points offered (no side selection); at least 2 distinct x.
Result<SurfaceLine> FitLineRobust(const std::vector<ProfilePoint>& points,
                                  const SurfaceFitOptions& options = {});

// Trapezoidal area (mm^2) between `surface` and the polyline `boundary` (eq. 3 above), positive
// where the boundary lies below the surface.
double TrapezoidArea(const std::vector<ProfilePoint>& boundary, const SurfaceLine& surface);

struct RuptureOptions {
  SurfaceMode surface_mode = SurfaceMode::kFitSides;
  SurfaceFitOptions surface;
  // A rupture must reach at least max(min_depth_mm, depth_sigmas * residual SD) below the
  // surface; otherwise the profile has no rupture (kDataError).
  double min_depth_mm = 2.0;
  double depth_sigmas = 6.0;
  // The rupture edges: where the profile comes within edge_sigmas * residual SD of the surface
  // (the noise level), extended to the surface along the boundary's last segment.
  double edge_sigmas = 3.0;
  // After a first pass, refit the surface to every point farther than this from the rupture
  // (both sides), so wide frames use all their undisturbed surface. Negative disables.
  double refit_margin_mm = 10.0;
  // Digitising resolution of the boundary (mm; the pixel size for an image, 0 if unknown). A
  // common offset of the boundary, uniform within +-resolution/2, adds
  // (resolution / sqrt(12)) * (boundary length) to the area uncertainty.
  double boundary_resolution_mm = 0.0;

  bool IsValid(std::string* error) const;
};

struct RuptureSummary {
  SurfaceLine surface;
  // From the left surface crossing to the right one, the crossings (on the surface) included.
  std::vector<ProfilePoint> boundary;
  double area_mm2 = 0.0;
  double area_sd_mm2 = 0.0;  // Standard uncertainty (step 5), calibration excluded.
  double x_left_mm = 0.0;
  double x_right_mm = 0.0;
  double width_mm = 0.0;  // x_right_mm - x_left_mm.
  double depth_mm = 0.0;  // Deepest point below the fitted surface.
  double x_deepest_mm = 0.0;
  double z_deepest_mm = 0.0;
  int num_profile_points = 0;

  // "area 4712.0 ± 12.3 mm², width 151.2 mm, depth 113.9 mm".
  std::string BriefReport() const;
};

// Steps 1-5 on a profile ordered from left to right. Errors: too few points or non-finite
// values (kInvalidArgument / kDataError), surface not fittable (kFailedPrecondition), no part of
// the profile deep enough below the surface (kDataError, "no rupture ..."), a rupture that runs
// to an end of the profile without coming back to the surface (kDataError).
Result<RuptureSummary> AnalyzeRupture(const std::vector<ProfilePoint>& profile,
                                      const RuptureOptions& options = {});

}  // namespace soilbin::profile

#endif  // SOILBIN_PROFILE_RUPTURE_H_
