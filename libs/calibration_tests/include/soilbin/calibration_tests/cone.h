// Cone penetrometer, ASABE S313.3: a 30 degree cone (included angle) with a 323 mm^2 base
// (20.27 mm diameter) on a 15.88 mm shaft, pushed into the soil at 8 mm/s. The article's "15.88 mm
// diameter" is the shaft of this large cone.
//
// The cone is a closed triangle mesh (bed.h ConeOnShaft): cone, shoulder, shaft, cap. It starts
// `start_gap` above the highest particle under it and moves down at speed x speed_up. Depth z is
// that of the cone base below the bed surface (ASABE EP542 reads the cone index at the depth of
// the base; the tip is h = r_base / tan 15 deg = 37.8 mm lower). Cone index
//   CI(z) = F(z) / A_base   (kPa)
// with F the vertical force of the particles on the whole mesh (cone and shaft; the shaft is
// thinner than the base, so it touches little), averaged over each `sample_spacing` of travel.
// The result is max CI over 0 <= z <= max_depth, and CI at each of `report_depths`.
// Quasi-static check as in compression.h, with the base diameter as the tool size.
#ifndef SOILBIN_CALIBRATION_TESTS_CONE_H_
#define SOILBIN_CALIBRATION_TESTS_CONE_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "soilbin/calibration_tests/bed.h"
#include "soilbin/core/status.h"
#include "soilbin/dem/scenario.h"

namespace soilbin::calibration_tests {

struct ConeOptions {
  MaterialRoles roles;
  BedOptions bed;  // Defaults: the article's DEM column.
  NumericsOptions numerics;
  double base_area = 323e-6;     // m^2 (20.28 mm diameter).
  double apex_angle_deg = 30.0;  // Included angle.
  double shaft_diameter = 0.01588;
  double shaft_length = 0.1;  // Modelled length above the base (m).
  double speed = 0.008;       // m/s.
  double speed_up = 1.0;
  double max_depth = 0.1;                  // Depth of the base at the end (m).
  double start_gap = 0.002;                // m.
  double sample_spacing = 2.5e-4;          // m.
  std::vector<double> report_depths;       // m; CI interpolated there (e.g. a second target depth).
  std::filesystem::path output_directory;  // cone_curve.csv, cone_result.csv/.json, cone.png/.svg
  bool write_figure = true;

  double BaseDiameter() const;
  // 5 mm spheres in a 60 mm x 70 mm column, base to 25 mm, 25x the lab speed.
  static ConeOptions Reduced();
  bool IsValid(std::string* error) const;
};

struct ConeSummary {
  // Curve: time (s), base depth (m), tip depth (m), force (N), cone index (kPa).
  std::vector<double> time, depth, tip_depth, force, cone_index_kpa;
  double max_cone_index_kpa = 0;
  double depth_at_max = 0;                // m.
  std::vector<double> cone_index_at_kpa;  // At options.report_depths.
  double inertial_number = 0;
  double cone_speed = 0;
  std::size_t particles = 0;
  double bulk_density = 0, solid_fraction = 0, bed_surface_height = 0;
  bool bed_from_cache = false;
  double time_step = 0;
  std::int64_t steps = 0, bed_steps = 0;
  double wall_seconds = 0;
  std::vector<std::filesystem::path> outputs;
  std::string ToString() const;
};

Result<ConeSummary> RunConePenetrometer(const dem::Scenario& soil_model,
                                        const ConeOptions& options);
Result<ConeSummary> RunConePenetrometer(const dem::Scenario& soil_model, const ConeOptions& options,
                                        const PreparedBed& bed);
Status WriteConeOutputs(const ConeSummary& summary, const ConeOptions& options,
                        const std::filesystem::path& directory,
                        std::vector<std::filesystem::path>* written);

}  // namespace soilbin::calibration_tests

#endif  // SOILBIN_CALIBRATION_TESTS_CONE_H_
