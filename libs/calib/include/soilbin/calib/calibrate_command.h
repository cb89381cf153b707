// soilbin-calibrate's subcommands (docs/soilbin-calibrate.md): the calibration file with the
// command line's overrides, the model (the DEM virtual tests or the synthetic model of known
// truth), the method, and every output (CSV tables, JSON summaries, soil-model YAML, figures)
// written atomically under the output folder. A line per result goes to stdout, progress and
// estimates to stderr.
//
//   design      the article's workflow: CCD -> quadratic response surfaces -> desirability D,
//               one verification run (then identify with `identify_after_design`)
//   sequential  Ceres bounded least squares on an RBF surrogate refined by new model runs
//   identify    sequential, then identifiability (sensitivities, SVD, the set that fits equally)
//   compare     design and sequential to the same target error, side by side, then identify
//   evaluate    the model once at one point (the --fix values; the others at the box centre)
#ifndef SOILBIN_CALIB_CALIBRATE_COMMAND_H_
#define SOILBIN_CALIB_CALIBRATE_COMMAND_H_

#include <functional>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/sweep/scheduling.h"

namespace soilbin::calib {

enum class CalibrateCommand { kDesign, kSequential, kIdentify, kCompare, kEvaluate };
const char* ToString(CalibrateCommand c);  // "design", "sequential", ...
Result<CalibrateCommand> CalibrateCommandFromString(const std::string& s);

// The flags of soilbin-calibrate (each subcommand takes those of its own; see the tool's main).
struct CalibrateFlags {
  std::string calibration;  // The calibration file (data_schema/calibration.schema.json).
  std::string out_dir = "calibration_out";
  std::string model = "dem";  // "dem" or "synthetic"; anything else is InvalidArgument.
  std::string state_dir;      // Default: <out_dir>/dem_runs.
  int max_parallel = -1;      // < 0: the file's max_parallel.
  // NAME=VALUE: parameters fixed (they leave the search); for evaluate, the point.
  std::vector<std::string> fix;
  bool figures = true;
  int samples = 200000;              // identify: surrogate samples.
  double tolerance = 0.0;            // > 0 overrides the file.
  int max_runs = 0;                  // > 0 overrides the file (sequential).
  std::string sensitivity = "auto";  // calib::SensitivitySourceFromString's names.
  bool identify = false;             // design: identifiability from the CCD's surfaces after.
  // The --scheduler value: the synthetic model refuses anything but "local".
  std::string scheduler = "local";
  // Where the DEM runs go; called once the calibration file is read, for --model dem only (its
  // error is a usage error).
  std::function<Result<sweep::SchedulingOptions>()> scheduling;
};

// Runs one subcommand. InvalidArgument (a usage error) for bad flags, checked before any model
// run where they can be.
Status RunCalibrateCommand(CalibrateCommand command, const CalibrateFlags& flags);

}  // namespace soilbin::calib

#endif  // SOILBIN_CALIB_CALIBRATE_COMMAND_H_
