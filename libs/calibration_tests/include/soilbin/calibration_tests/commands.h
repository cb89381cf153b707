// The subcommands of soilbin-labtests, as library calls (docs/soilbin-labtests.md): each takes
// its typed flags (registered with Boost.Program_options by apps/soilbin-labtests through
// libs/cli) and returns the Status that the tool turns into its exit code (InvalidArgument: a
// usage error, exit 2).
//   cone, compression, repose  the virtual test on the soil model scenario file (materials and
//                              pairs), at the reduced size (seconds) or the article's (full);
//                              curves, one-row *_result.csv and figures in out_dir
//   table                      the *_result.csv of result folders gathered into the long table
//                              (measurement, value) soilbin-validate reads with
//                              --factors measurement --responses value
// Units are SI (m, m/s, s) as in the tests' Options.
#ifndef SOILBIN_CALIBRATION_TESTS_COMMANDS_H_
#define SOILBIN_CALIBRATION_TESTS_COMMANDS_H_

#include <string>

#include "soilbin/calibration_tests/repose.h"
#include "soilbin/core/status.h"

namespace soilbin::calibration_tests {

inline constexpr char kLabtestsTool[] = "soilbin-labtests";

// The flags shared by the three tests; a negative or empty value keeps the test's default.
struct CommonFlags {
  std::string scenario;
  std::string out_dir;
  std::string size = "reduced";  // Or "full" (the article's apparatus and speeds).
  std::string soil = "soil", tool = "steel", container;
  std::string bed_cache;
  double particle_diameter = -1, container_diameter = -1, bed_height = -1;
  // The diameter the model was calibrated at: the model is coarse-grained to the run's diameter
  // (dem::CoarseGrain, docs/resolution.md).
  double calibrated_diameter = -1;
  double fill_friction_scale = -1, speed_up = -1, rayleigh_fraction = -1, settle_max_time = -1,
         settle_min_time = -1;
  long long seed = -1;
  int threads = 0;
  bool no_figure = false;
};

struct ConeFlags {
  CommonFlags common;
  double max_depth = -1;      // m.
  std::string report_depths;  // m, comma-separated.
};
Status RunCone(const ConeFlags& flags);

struct CompressionFlags {
  CommonFlags common;
  double travel = -1;  // m.
};
Status RunCompression(const CompressionFlags& flags);

struct ReposeFlags {
  CommonFlags common;
  double lift_speed = -1;                     // m/s.
  double max_time = -1;                       // s.
  std::string floor;                          // Floor material; empty: the soil.
  FitWindow fit_window = FitWindow::kRadius;  // The surface fit's window (repose.h).
  double bin_width = -1;                      // Radial bins in d; <= 0: the default (1).
};
Status RunRepose(const ReposeFlags& flags);

// Gathers compaction_energy_J and max_stress_kPa (compression_result.csv), repose_deg
// (repose_result.csv) and max_cone_index_kPa (cone_result.csv) from each folder of `results`
// (comma-separated) into `output`: measurement,value with %.10g values. A missing file is
// skipped; a result file with other than one row, or a measurement found twice, is a DataError;
// none found is NotFound.
struct TableFlags {
  std::string results;
  std::string output;
};
Status RunResultTable(const TableFlags& flags);

}  // namespace soilbin::calibration_tests

#endif  // SOILBIN_CALIBRATION_TESTS_COMMANDS_H_
