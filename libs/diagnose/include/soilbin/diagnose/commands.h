// The subcommands of soilbin-diagnose, as library calls (docs/diagnose.md): each takes its typed
// flags (registered with Boost.Program_options by apps/soilbin-diagnose through libs/cli) and
// returns the Status that the tool turns into its exit code (InvalidArgument: a usage error).
//   plan     prints the DEM run budget (stderr) and writes the runs into out_dir: runs.csv,
//            conditions_all.csv (and conditions_screening.csv), override_baseline.json, one
//            override_<candidate>.json per fingerprint run, and run_plan.sh when a command
//            template is given; with `execute` it runs them (ExecutePlan)
//   analyze  the diagnosis (Diagnose) written by WriteDiagnosis into out_dir; the verdict and its
//            summary on `out`
//   size     the DEM work a target needs (SizeDiagnosis, sizing.h) from the pilot the manifest
//            names: sizing.csv and sizing.md into out_dir, the summary on `out`; with
//            `write_plan` the smallest plan's runs (RunPlan) into out_dir/plan
// The experiment table is the flags', else the manifest's, or a lab archive's conditions. The
// archive is read by the caller (libs/diagnose does not depend on libs/archive and SQLite): it
// hands in `ArchiveExperiment`, asked only when ExperimentFlags::archive is set.
#ifndef SOILBIN_DIAGNOSE_COMMANDS_H_
#define SOILBIN_DIAGNOSE_COMMANDS_H_

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/diagnose/manifest.h"
#include "soilbin/diagnose/plan.h"
#include "soilbin/io/csv_table.h"

namespace soilbin::diagnose {

inline constexpr char kTool[] = "soilbin-diagnose";

struct ExperimentFlags {
  std::string experiment;        // Overrides the manifest's.
  std::string archive;           // A soilbin-archive database instead.
  std::string archive_sessions;  // Comma-separated session ids (empty: all).
  std::string archive_soil;
  std::string archive_tool;
};

// The experiment (condition table) of `flags.archive`, with the manifest's outputs as responses.
using ArchiveExperiment = std::function<Result<io::CsvTable>(
    const ExperimentFlags& flags, const std::vector<std::string>& responses)>;

// The experiment table: from the archive (`archive_experiment`, which may be empty when no tool
// offers archives), from flags.experiment or from the manifest's. InvalidArgument when both
// --experiment and --experiment-archive are given, or none of the three.
Result<io::CsvTable> LoadExperiment(const ExperimentFlags& flags, const Manifest& manifest,
                                    const ArchiveExperiment& archive_experiment);

struct PlanFlags {
  std::string manifest;
  ExperimentFlags experiment;
  std::string out_dir = "diagnose_plan";
  std::string command_template;  // Overrides the manifest's.
  int seeds = 2;                 // Extra baseline runs with seeds 2, 3, ...
  // Each fingerprint also on the extra seeds 2..F (paired with those baseline runs, each on its
  // seed's bed): fp_<candidate>_seed<j>; F ≤ 1 + seeds.
  int fingerprint_seeds = 1;
  bool screening = false;  // The fingerprints on the corner and centre conditions first.
  std::string candidates;  // Comma-separated names to plan (empty: every manifest candidate).
  bool execute = false;
  // How `execute` runs the commands (local or Slurm); `progress` is set from the verbosity.
  ExecuteOptions execution;
};
// The runs, in order: baseline (seed 1), seed_2 ..., then fp_<candidate> per candidate (and its
// fp_<candidate>_seed<j>, j = 2..F). A
// recalibration candidate runs its own scenario with no effect; an effect runs the baseline's
// scenario with the effect at its reference strength. DataError when some executed runs failed.
Status RunPlan(const PlanFlags& flags, const ArchiveExperiment& archive_experiment);

struct AnalyzeFlags {
  std::string manifest;
  ExperimentFlags experiment;
  std::string out_dir = "diagnosis";
  std::string candidates;  // Comma-separated names to score (empty: every one with a table).
  std::string prior = "half-normal";
  double prior_scale = 1.0;
  double gate_alpha = 0.05;
  double similarity = 0.9;
  double fingerprint_correlation = 1.0;
  bool reference_is_dem = false;
  bool no_shared_offset = false;
  double preparation_cv = -1.0;
  // The baseline is the mean of its runs (AverageBaselineSeeds): the sizing's plans.
  bool average_seeds = false;
  double detect_power = 0.8;
  int max_steps = 3;
  bool no_pool_cv = false;
  bool no_dem_scatter = false;
  bool no_report = false;
  bool no_loo = false;
};
// Writes the diagnosis into out_dir; "verdict: <verdict>" and the summary go to `out`, the run
// budget the diagnosis stands on to stderr.
Status RunAnalyze(const AnalyzeFlags& flags, const ArchiveExperiment& archive_experiment,
                  std::ostream& out);

struct SizeFlags {
  std::string manifest;
  ExperimentFlags experiment;
  std::string out_dir = "diagnose_sizing";
  std::string candidates;  // Comma-separated names to size (empty: every one with a table).
  double target_change_percent = 0.0;
  std::string target_output;
  double target_theta = 0.0;
  double power = 0.8;
  double gate_alpha = 0.05;
  std::string seeds = "0,1,2,4,8,16,32";      // S to try.
  std::string fingerprint_seeds = "1,2,4,8";  // F to try.
  int lab_replicates = 0;
  double seconds_per_condition = 0.0;
  double min_fingerprint_snr = 1.0;
  bool reference_is_dem = false;
  bool no_shared_offset = false;
  double preparation_cv = -1.0;
  bool no_pool_cv = false;
  bool write_plan = false;       // The chosen plan's runs into out_dir/plan (RunPlan).
  std::string command_template;  // For write_plan; overrides the manifest's.
};
// InvalidArgument for a bad target or list (a usage error); DataError for a pilot that cannot be
// sized (no extra seed).
Status RunSize(const SizeFlags& flags, const ArchiveExperiment& archive_experiment,
               std::ostream& out);

}  // namespace soilbin::diagnose

#endif  // SOILBIN_DIAGNOSE_COMMANDS_H_
