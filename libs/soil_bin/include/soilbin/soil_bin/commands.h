// soilbin-dem's soil-bin commands (docs/soilbin-dem.md, docs/soil-bin.md, docs/sweep.md,
// docs/scale-out.md, docs/resolution.md), each over its typed flags:
//   bin BIN              one condition (speed, depth): forces, steady draft, rupture, figures
//   export liggghts BIN  one condition as a LIGGGHTS 3.8 deck from the same bed; with ranks, run
//                        over MPI and the draft read back
//   sweep SCENARIO       the bin over speed x depth (x variants), parallel and resumable, or as a
//                        Slurm job array; the simulation table soilbin-validate reads
//   resolution BIN       one condition at a ladder of particle sizes and seeds, with a verdict
// Every input is read and checked before a bed is prepared, so that a bad flag or file costs no
// DEM time. A flag error is InvalidArgument (a usage error); failed runs are a DataError after
// every output that can be written is written.
#ifndef SOILBIN_SOIL_BIN_COMMANDS_H_
#define SOILBIN_SOIL_BIN_COMMANDS_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/sweep/scheduling.h"

namespace soilbin::soil_bin {

// The flags that change the DEM model of bin, export liggghts and sweep, and where its bed is.
struct ModelFlags {
  std::optional<std::string> seed;             // A non-negative integer: the bed's packing.
  std::optional<std::string> effect_override;  // soilbin-effect-override/1 JSON.
  std::optional<std::string> output_dir;
  std::optional<std::string> bed_cache;  // Default: OUTPUT_DIR/beds.
};

struct BinFlags {
  std::string bin;
  std::optional<double> speed_mm_s, depth_mm;  // Both required.
  std::optional<int> threads;
  double checkpoint_every_s = 0;  // Mid-run checkpoints (RunBinOptions); 0: none.
  ModelFlags model;
};
Status RunBinCommand(const BinFlags& flags);

struct ExportLiggghtsFlags {
  std::string bin;
  std::optional<double> speed_mm_s, depth_mm;  // Both required.
  std::optional<int> ranks;                    // Also run the deck with mpirun -np N.
  ModelFlags model;
};
// DataError when the LIGGGHTS run's draft has no steady state.
Status RunExportLiggghtsCommand(const ExportLiggghtsFlags& flags);

struct SweepFlags {
  std::string scenario;                   // A sweep file, or a bin file with `conditions`.
  std::optional<std::string> conditions;  // CSV (speed_mm_s, depth_mm) replacing the grid.
  std::optional<std::string> table;       // Also the simulation table here (one variant).
  std::optional<int> max_parallel;        // Conditions at once; 0: the cores.
  std::optional<int> threads;             // DEM threads per condition.
  std::optional<std::string> engine;      // soilbin (default) or liggghts.
  std::optional<int> ranks;               // --engine liggghts: MPI ranks per condition.
  double checkpoint_every_s = 0;          // Each condition's mid-run checkpoints; 0: none.
  ModelFlags model;
  // Where the units run (local, Slurm, a task's share); its error is a usage error.
  std::function<Result<sweep::SchedulingOptions>()> scheduling;
};
// DataError when conditions failed (the tables of the rest are written).
Status RunSweepCommand(const SweepFlags& flags);

struct ResolutionFlags {
  std::string bin;
  double speed_mm_s = 0, depth_mm = 0;
  std::vector<double> diameters_mm;
  std::vector<std::uint64_t> seeds = {1, 2, 3};
  double tolerance_percent = 5;
  double target_draft_cv_percent = 2, target_rupture_cv_percent = 5;
  std::string output_dir, bed_cache;
  int threads = 1;
  double checkpoint_every_s = 0;  // Each run's mid-run checkpoints; 0: none.
  bool no_figure = false;
};
Status RunResolutionCommand(const ResolutionFlags& flags);

}  // namespace soilbin::soil_bin

#endif  // SOILBIN_SOIL_BIN_COMMANDS_H_
