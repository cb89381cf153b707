// Angle of repose by the lifted-cylinder method: a vertical tube (diameter
// `bed.container_diameter`, the column `bed.bed_height` high, prepared as in bed.h) stands on a
// floor; it is lifted at `lift_speed` until its bottom edge clears the column top by one particle
// diameter, then stops, and the soil slumps into a pile that is left to come to rest (mean speed
// below `bed.settle_speed`). A lifted cylinder instead of the article's funnel: it has one
// geometric parameter fewer, no funnel-wall friction, and it is the usual DEM repose test; the pile
// angle is measured the same way as on the lab pile (from its surface).
//
// The floor has the soil material by default (`floor_material`): the lab heap sits on soil, and a
// smooth steel floor lets the toe of the pile run out. A square retaining wall `retaining_width`
// wide keeps particles that run away inside the domain.
//
// Surface fit (documented in docs/angle-of-repose.md):
//  1. the floor is split into `sectors` azimuthal sectors about the axis and radial bins of width
//     `bin_width` d (d the mean particle diameter; default 1); the surface height of a (sector,
//     bin) cell is the highest particle top z + r among the particles whose centres lie in it (0 if
//     empty);
//  2. the pile radius R_p is the first radius (bin centre, outward from the axis) at which the
//     sector-averaged surface height falls below `toe_height` d;
//  3. in every sector a straight line h = a + b r is fitted by least squares to the cells with
//     bin centres in [fit_from R_p, fit_to R_p] (default 20 % .. 80 %); the sector's angle is
//     atan(-b);
//  4. the result is the mean over sectors; its uncertainty is the standard error of that mean
//     (sector-to-sector SD / sqrt(sectors)); the pooled fit over all sectors, with its regression
//     standard error, is reported too.
// `fit_window` = kHeight replaces the radius window of step 3 by a height window on the flank:
// the bins outward of the sector-averaged profile's highest bin (height H_p) whose
// sector-averaged height lies in [fit_from H_p, fit_to H_p], and R_p is searched outward from that
// bin. For cohesive piles whose core stands as a plateau (the radius window then fits part of the
// plateau) and for small piles whose sparse central bin dips below the toe height.
// A pile too flat to give 3 bins in the fit range (a frictionless bed spreads to a few layers)
// gets the "flat" estimate atan(h_peak / R_95) instead: h_peak the highest surface above the
// floor, R_95 the radius holding 95 % of the particles; `method` says which was used.
#ifndef SOILBIN_CALIBRATION_TESTS_REPOSE_H_
#define SOILBIN_CALIBRATION_TESTS_REPOSE_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "soilbin/calibration_tests/bed.h"
#include "soilbin/core/status.h"
#include "soilbin/dem/scenario.h"

namespace soilbin::calibration_tests {

// Which cells the surface fit uses (step 3 above).
enum class FitWindow {
  kRadius,  // Bin centres in [fit_from R_p, fit_to R_p].
  kHeight,  // Flank bins with heights in [fit_from H_p, fit_to H_p] (H_p the profile's peak).
};
std::string ToString(FitWindow w);
Result<FitWindow> FitWindowFromString(const std::string& s);

struct ReposeOptions {
  MaterialRoles roles;
  std::string floor_material;  // Empty: roles.soil.
  BedOptions bed;              // Tube diameter and fill height; defaults set in the constructor.
  NumericsOptions numerics;
  double lift_speed = 0.05;    // m/s.
  double retaining_width = 0;  // Square wall side (m); 0: 6 x the tube diameter.
  double max_time = 3.0;       // s after the lift stops; not at rest by then is an error.
  int sectors = 8;
  double toe_height = 1.5;  // In particle diameters.
  double fit_from = 0.2, fit_to = 0.8;
  FitWindow fit_window = FitWindow::kRadius;
  double bin_width = 1.0;  // Radial bin width in particle diameters (step 1).
  std::filesystem::path
      output_directory;  // repose_profile.csv, repose_result.csv/.json, repose.png
  bool write_figure = true;

  ReposeOptions();  // Tube 50 mm x 100 mm of 3 mm spheres.
  // 5 mm spheres, a 40 mm x 60 mm tube lifted at 0.1 m/s.
  static ReposeOptions Reduced();
  bool IsValid(std::string* error) const;
};

struct ReposeSummary {
  double repose_deg = 0;           // Mean over sectors (or the flat estimate).
  double repose_se_deg = 0;        // Standard error of that mean.
  double repose_sd_deg = 0;        // Sector-to-sector SD.
  double pooled_deg = 0;           // Pooled fit over all sectors ...
  double pooled_se_deg = 0;        // ... and its regression standard error.
  std::string method;              // "sector_fit" or "flat".
  std::vector<double> sector_deg;  // Per sector (sector_fit).
  double pile_radius = 0;          // R_p (m).
  double pile_height = 0;          // Highest surface above the floor (m).
  // Profile: bin centre radius (m), sector-averaged surface height (m), and per sector.
  std::vector<double> radius, mean_height;
  std::vector<std::vector<double>> sector_height;
  double fit_intercept = 0, fit_slope = 0;        // Pooled line h = a + b r (m, -).
  double fit_radius_from = 0, fit_radius_to = 0;  // Bin centres the fit used (m).
  std::size_t particles = 0;
  double time_step = 0;
  std::int64_t steps = 0, bed_steps = 0;
  double simulated_time = 0;    // s, of the lift and slump.
  bool at_rest = false;         // Mean speed fell below bed.settle_speed before max_time.
  double final_mean_speed = 0;  // m/s.
  double wall_seconds = 0;
  bool bed_from_cache = false;
  std::vector<std::filesystem::path> outputs;
  std::string ToString() const;
};

Result<ReposeSummary> RunAngleOfRepose(const dem::Scenario& soil_model,
                                       const ReposeOptions& options);

// The surface fit alone, on particles resting on a floor at z = 0 around the axis x = y = 0
// (steps 1-4 above); `particle_diameter` is d. Exposed for tests on synthetic piles.
ReposeSummary FitPileSurface(const std::vector<dem::ParticleSpec>& particles,
                             double particle_diameter, const ReposeOptions& options);

Status WriteReposeOutputs(const ReposeSummary& summary, const ReposeOptions& options,
                          const std::filesystem::path& directory,
                          std::vector<std::filesystem::path>* written);

}  // namespace soilbin::calibration_tests

#endif  // SOILBIN_CALIBRATION_TESTS_REPOSE_H_
