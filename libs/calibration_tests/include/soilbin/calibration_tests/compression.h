// Uniaxial confined compression, the article's apparatus: a flat plunger (21 mm diameter, 33 mm
// thick) driven 10 mm into the confined soil column at 5 mm/s, the force on it recorded against
// its displacement.
//
// Displacement x is the depth of the plunger's face below the bed surface (bed.h: the mean of
// the column maxima of the particle tops), so x = 0 is the surface and the plunger starts
// `start_gap` (2 mm, as the article's DEM) above the highest particle under it. The force F(x)
// is the vertical force of the particles on the plunger averaged over each `sample_spacing` of
// travel. Results, in the form of the lab measurement:
//   compaction energy  W = integral_0^travel F dx   (trapezoid over the samples, F(0) interpolated;
//   J) maximum force      F_max = max F over 0 <= x <= travel (N) maximum stress     sigma_max =
//   F_max / (pi D^2 / 4)   (kPa)
//
// Speed-up: the plunger moves at speed x speed_up. The test is quasi-static when the inertial
// number I = (v / D) d sqrt(rho_s / sigma) (bed.h InertialNumber, sigma the mean plunger stress
// over the travel) is below about 1e-3 (rate-independent to a few per cent up to 1e-2); the
// Summary reports I so that a speed-up can be checked, and docs/confined-compression.md shows
// the measured effect of the speed-up on W.
#ifndef SOILBIN_CALIBRATION_TESTS_COMPRESSION_H_
#define SOILBIN_CALIBRATION_TESTS_COMPRESSION_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "soilbin/calibration_tests/bed.h"
#include "soilbin/core/status.h"
#include "soilbin/dem/scenario.h"

namespace soilbin::calibration_tests {

struct CompressionOptions {
  MaterialRoles roles;
  BedOptions bed;  // Defaults: the article's DEM column (76.5 mm x 206 mm, 3 mm spheres).
  NumericsOptions numerics;
  double plunger_diameter = 0.021;   // m.
  double plunger_thickness = 0.033;  // m.
  double speed = 0.005;              // Lab plunger speed (m/s).
  double speed_up = 1.0;             // The DEM plunger moves at speed x speed_up.
  double travel = 0.010;             // Plunger displacement into the soil (m).
  double start_gap = 0.002;          // m.
  double sample_spacing = 1e-4;      // Travel per recorded sample (m).
  // When set: compression_curve.csv, compression_result.csv/.json and compression.png/.svg.
  std::filesystem::path output_directory;
  bool write_figure = true;

  // A reduced configuration: 5 mm spheres in a 50 mm x 40 mm column (~700 particles, ~10 s of
  // CPU), the plunger at 20x the lab speed (inertial number 0.012 for the sample soil; see
  // docs/confined-compression.md).
  static CompressionOptions Reduced();
  bool IsValid(std::string* error) const;
};

struct CompressionSummary {
  // Curve: time (s), displacement x (m, < 0 before contact), force F (N), stress F / A (kPa).
  std::vector<double> time, displacement, force, stress_kpa;
  double compaction_energy_j = 0;
  double max_force_n = 0;
  double max_stress_kpa = 0;
  double inertial_number = 0;  // At the mean stress over the travel.
  double plunger_speed = 0;    // Speed used (m/s).
  // Bed and cost.
  std::size_t particles = 0;
  double bulk_density = 0, solid_fraction = 0, bed_surface_height = 0;
  bool bed_from_cache = false;
  double time_step = 0;
  std::int64_t steps = 0;  // Of the plunger run (the bed's are in bed_steps).
  std::int64_t bed_steps = 0;
  double wall_seconds = 0;  // Bed (unless cached) + plunger run + outputs.
  std::vector<std::filesystem::path> outputs;
  std::string ToString() const;  // One paragraph for humans.
};

// Prepares (or reuses) the bed and runs the test.
Result<CompressionSummary> RunConfinedCompression(const dem::Scenario& soil_model,
                                                  const CompressionOptions& options);
// On a bed prepared by the caller (e.g. shared with the cone test).
Result<CompressionSummary> RunConfinedCompression(const dem::Scenario& soil_model,
                                                  const CompressionOptions& options,
                                                  const PreparedBed& bed);

// Writes the outputs listed in CompressionOptions::output_directory into `directory`.
Status WriteCompressionOutputs(const CompressionSummary& summary, const CompressionOptions& options,
                               const std::filesystem::path& directory,
                               std::vector<std::filesystem::path>* written);

}  // namespace soilbin::calibration_tests

#endif  // SOILBIN_CALIBRATION_TESTS_COMPRESSION_H_
