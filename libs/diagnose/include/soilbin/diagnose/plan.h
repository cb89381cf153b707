// How many DEM runs a diagnosis costs, which conditions a screening pass runs, and the command
// lines that produce the tables (a script over `soilbin-dem sweep`).
//
// Budget with N conditions, S extra seeds, K candidates:
//   baseline N + seeds S·N + fingerprints K·N + confirmation N (+ N for one correction rerun);
// with screening on M < N conditions and L leading candidates completed:
//   fingerprints K·M + L·(N − M);
// with every fingerprint on F paired seeds (sizing.h), the fingerprint runs times F.
#ifndef SOILBIN_DIAGNOSE_PLAN_H_
#define SOILBIN_DIAGNOSE_PLAN_H_

#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/diagnose/dataset.h"

namespace soilbin::diagnose {

struct RunBudget {
  int conditions = 0;
  int seeds = 0;
  int candidates = 0;
  int screening_conditions = 0;  // 0: no screening.
  int leading = 0;               // Candidates completed after screening.
  int fingerprint_seeds = 1;     // F: each fingerprint on F paired seeds.
  int baseline_runs = 0;
  int seed_runs = 0;
  int fingerprint_runs = 0;
  int confirmation_runs = 0;
  int correction_runs = 0;  // One secant rerun, if the confirmation disagrees.
  int total = 0;            // Without the correction rerun.
  std::string ToText() const;
};

// leading < 0: assume every candidate is completed (the worst case).
RunBudget ComputeRunBudget(int conditions, int seeds, int candidates, int screening_conditions = 0,
                           int leading = -1, int fingerprint_seeds = 1);

// The corners of the numeric factor box and its centre (the condition nearest to the middle of
// every factor's range), as indices into `conditions`; all of them when a factor is not numeric.
std::vector<int> ScreeningConditions(const std::vector<Condition>& conditions);

// A command template with placeholders, e.g.
//   "soilbin-dem sweep --scenario base.yaml --conditions {conditions} --seed {seed}
//    --effect-override {override} --out {table}"
// {table}: the simulation table to write; {conditions}: a CSV of the factor columns;
// {seed}: the seed; {override}: an effect-override JSON (empty for the baseline);
// {name}: the run's name; {scenario}: the bin file (the baseline's, or a recalibration
// candidate's own "scenario": the baseline with one calibrated parameter perturbed).
struct PlannedRun {
  std::string name;        // "baseline", "seed_2", "fp_liquid_bridge", "confirm_liquid_bridge".
  std::string table;       // Output table path.
  std::string conditions;  // Conditions file.
  std::string override_file;
  int seed = 1;
  int num_conditions = 0;
  std::string command;
  std::string scenario;
};
std::string ExpandTemplate(const std::string& command_template, const PlannedRun& run);

// How `plan --execute` runs the planned commands (each through /bin/sh). A run whose table exists
// is finished and never rerun (so a rerun resumes); one failed run does not stop the others.
//
// Local (`slurm` false): the commands one after the other.
// Slurm: every command is a `soilbin-dem sweep` (docs/scale-out.md), given `scheduler_arguments`
// (--scheduler slurm and the --slurm-* options, shell-quoted, appended to the command) and:
//  1. submit: each run without a table with --no-wait: its units without a result become one job
//     array (all the plan's arrays are queued together); a sweep whose units all have results
//     writes its table at once;
//  2. collect (with `wait`): each run still without a table with --slurm-collect: it waits for
//     its job to leave the queue and writes the table from the stored results, byte-identical to
//     a local run's; a unit whose task failed or was cancelled fails that run (no table), and the
//     next execute resubmits only the units without a result.
// A failed submission is not final while waiting (an earlier job of the sweep may still be
// queued, which --no-wait refuses): the collection decides. `dry_run`: each pending command with
// --dry-run (it prints its batch script), nothing submitted or run.
struct ExecuteOptions {
  bool slurm = false;
  std::vector<std::string> scheduler_arguments;
  bool wait = true;
  bool dry_run = false;
  bool progress = true;
};

struct ExecuteSummary {
  int runs = 0;       // Planned runs.
  int finished = 0;   // With their table at the end (including those that had one before).
  int submitted = 0;  // Slurm: runs whose submission returned (a job, or a table at once).
  std::vector<std::string> failed;  // Names of the runs that failed.
  std::string ToString() const;     // "5 runs: 5 with a table" / "..., 1 failed (fp_x)"
};

// Runs `runs` (their `command` and `table`) as above. An error only for options that cannot work
// (a run without a command); the runs' own failures are in the summary.
Result<ExecuteSummary> ExecutePlan(const std::vector<PlannedRun>& runs,
                                   const ExecuteOptions& options);

}  // namespace soilbin::diagnose

#endif  // SOILBIN_DIAGNOSE_PLAN_H_
