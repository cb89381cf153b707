// The DEM virtual tests (libs/calibration_tests) behind calib::ResponseModel, run through the
// sweep runner (libs/sweep): each point of a batch is one sweep unit (its id a hash of the
// parameter values), run in parallel, resumable (a unit already in the state directory with the
// same fingerprint is reused, not rerun), with progress on stderr. This is soilbin-calibrate's
// `--model dem` (docs/soilbin-calibrate.md).
//
// Each unit applies the calibration's parameters to the soil model (ApplyParameters), runs every
// test a target names (compression, cone, repose; Reduced() size unless the test's options say
// full_size: 1) and stores their outputs: compaction_energy_J, max_stress_kPa,
// compression_particles (compression), max_cone_index_kPa, cone_particles (cone), repose_deg,
// repose_se_deg (repose). A target reads the output of its own name, else its test's main output
// (compaction_energy_J, max_cone_index_kPa, repose_deg).
#ifndef SOILBIN_CALIB_DEM_MODEL_H_
#define SOILBIN_CALIB_DEM_MODEL_H_

#include <filesystem>
#include <memory>
#include <string>

#include "soilbin/calib/calibration_file.h"
#include "soilbin/calib/response_model.h"
#include "soilbin/core/status.h"
#include "soilbin/sweep/scheduling.h"

namespace soilbin::calib {

struct DemModelOptions {
  std::filesystem::path state_directory;
  int max_parallel = 0;  // DEM runs at once; 0: the cores.
  bool progress = true;
  // Slurm: each batch of DEM runs (a design, a sequential round, a verification) is one job array
  // under state_directory/slurm/batch_<k>/ (docs/scale-out.md). A task replays the command:
  // earlier batches from their stored results, its own batch's share run, then the process ends
  // (exit 0, or 1 when one of its runs failed). A dry run prints the first batch that would be
  // submitted on stdout and ends the process (exit 0).
  sweep::SchedulingOptions scheduling;
};

// Loads the file's soil_model and checks that the parameters apply to it at the box centre.
// InvalidArgument without soil_model; FailedPrecondition when a target's test is not one of
// AvailableDemTests().
Result<std::unique_ptr<ResponseModel>> MakeDemModel(const CalibrationFile& file,
                                                    const DemModelOptions& options);

// Names of the virtual tests the DEM model runs: "repose, compression, cone".
std::string AvailableDemTests();

}  // namespace soilbin::calib

#endif  // SOILBIN_CALIB_DEM_MODEL_H_
