// A sweep's units on a Slurm cluster: one `sbatch --array` job whose tasks each run a share of the
// units that have no result yet, then the ordinary sweep assembly (docs/scale-out.md).
//
// How it fits the sweep contract (sweep.h): a task runs the submitting command again, with
// `--slurm-task-file FILE --slurm-task $SLURM_ARRAY_TASK_ID` added, on a node that sees the same
// files. That command builds the same units and fingerprint, reads which units are its own from
// FILE (ReadSlurmTask) and runs exactly those through RunSweep with SweepOptions::only_ids; each
// result is written atomically to state_directory/<id>/result.json as a local run writes it.
// The submitting process waits for the job to leave the queue and then assembles the table with
// RunSweep(run_missing = false): the same stored results in unit order, so the table is
// byte-identical to a local run's. A unit whose task failed, was cancelled or ran out of time has
// no result; it is reported as failed, and the next submission runs only such units.
//
// Files, under the job directory the caller names (one per sweep, e.g. OUTPUT/slurm):
//   tasks.json          {"format_version":1, "fingerprints":[...], "tasks":[[{"state":DIR,
//                        "id":ID}, ...], ...]}   task i's units, in unit order
//   job.sh              the batch script (also what a dry run prints)
//   job.json            {"job_id":"123", "tasks":N, "submitted":"..."}: the job in flight; a
//                        new submission first waits for (or, with wait = false, refuses to
//                        duplicate) a job that is still queued or running
//   logs/%A_%a.out      each task's standard output and error
#ifndef SOILBIN_SWEEP_SLURM_H_
#define SOILBIN_SWEEP_SLURM_H_

#include <filesystem>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/sweep/sweep.h"

namespace soilbin::sweep {

// Where a sweep's units run: here (RunSweep's threads) or as a Slurm job array.
enum class Scheduler { kLocal, kSlurm };
const char* ToString(Scheduler s);                            // "local", "slurm"
Result<Scheduler> SchedulerFromString(const std::string& s);  // the error lists the choices

// What labs set on their cluster. Empty strings leave Slurm's defaults.
struct SlurmOptions {
  std::string partition;   // --partition
  std::string account;     // --account
  std::string time_limit;  // --time, Slurm's forms: "MM", "HH:MM:SS", "D-HH:MM", ...
  std::string memory;      // --mem, e.g. "4G" (per node, i.e. per task here)
  int cpus_per_task = 1;   // --cpus-per-task; the task runs this many units at once
  int ntasks = 1;          // --ntasks: the MPI ranks a unit launches (LIGGGHTS units), else 1
  int max_concurrent = 0;  // the array's %K limit: tasks running at once; 0: no limit
  // Units per array task; 0: one per task up to max_array_tasks tasks, then as many as needed.
  int units_per_task = 0;
  int max_array_tasks = 1000;  // the cluster's MaxArraySize - 1 (Slurm's default is 1001)
  std::string job_name = "soilbin-sweep";
  // Further #SBATCH lines, written as given ("--qos=long", "#SBATCH --constraint=avx2").
  std::vector<std::string> extra_sbatch;
  bool wait = true;         // Wait for the job to finish (else return once it is submitted).
  double poll_seconds = 5;  // How often squeue is asked while waiting.
  // The scheduler's commands (a lab's wrapper, or a path); looked up on PATH.
  std::string sbatch = "sbatch";
  std::string squeue = "squeue";

  bool IsValid(std::string* error) const;
};

// One unit as a task sees it: its sweep's state directory (absolute) and its id.
struct TaskUnit {
  std::filesystem::path state_directory;
  std::string id;
};

// One sweep's share of a submission: its options (state directory, fingerprint) and units.
struct SlurmSweep {
  std::vector<Unit> units;
  SweepOptions options;
};

struct SlurmSubmission {
  std::string job_id;            // Empty for a dry run or when nothing was pending.
  int pending_units = 0;         // Units without a valid stored result.
  int tasks = 0;                 // Array tasks submitted (or that a dry run would submit).
  std::filesystem::path script;  // job.sh
  std::string script_text;
  bool waited = false;           // The job has left the queue.
  std::string ToString() const;  // "job 123: 6 units in 3 tasks (%2), finished"
};

// The units of `sweeps` that have no valid stored result (RunSweep's reuse rule), as task units.
std::vector<TaskUnit> PendingUnits(const std::vector<SlurmSweep>& sweeps);

// Task i's units: consecutive runs of the pending list, `units_per_task` each (see SlurmOptions).
std::vector<std::vector<TaskUnit>> PartitionTasks(const std::vector<TaskUnit>& pending,
                                                  const SlurmOptions& options);

// The batch script for `tasks` array tasks: #SBATCH lines, `cd` to `working_directory`, then
// `worker_argv` (shell-quoted) with --slurm-task-file and --slurm-task "$SLURM_ARRAY_TASK_ID".
std::string SlurmScript(int tasks, const std::vector<std::string>& worker_argv,
                        const std::filesystem::path& working_directory,
                        const std::filesystem::path& job_directory, const SlurmOptions& options);

// Finds the pending units of `sweeps`, writes tasks.json and job.sh under `job_directory`, and
// (unless `dry_run`) submits them with sbatch and, with options.wait, waits until the job has left
// the queue. Nothing pending: nothing is submitted. A job of an earlier submission that is still
// queued is waited for first (options.wait) or makes this an error naming it (no duplicate runs).
// Errors: invalid options, unwritable files, sbatch/squeue failing (their message quoted).
Result<SlurmSubmission> SubmitToSlurm(const std::vector<SlurmSweep>& sweeps,
                                      const std::vector<std::string>& worker_argv,
                                      const std::filesystem::path& job_directory,
                                      const SlurmOptions& options, bool dry_run);

// Waits until the job recorded in JOB_DIRECTORY/job.json (the last submission) has left the
// queue, submitting nothing: what a caller does before assembling the tables of a job that an
// earlier `--no-wait` command submitted. Returns its id (empty when nothing was ever submitted
// there; then there is nothing to wait for). Errors: an unreadable job.json, squeue failing.
Result<std::string> WaitForSubmittedJob(const std::filesystem::path& job_directory,
                                        const SlurmOptions& options);

// The units of array task `task` in tasks.json. `sweeps` are the caller's (the task's command
// rebuilt them): every state directory the file names must be one of theirs with the same
// fingerprint. Errors name the file and what is wrong (a task index out of range, a sweep the
// caller does not have, a fingerprint that changed since the submission: the scenario, a flag or
// the program is not the submitted one).
Result<std::vector<TaskUnit>> ReadSlurmTask(const std::filesystem::path& task_file, int task,
                                            const std::vector<SweepOptions>& sweeps);

// The ids of `task_units` that belong to the sweep with this state directory (an empty list when
// none does), for SweepOptions::only_ids.
std::vector<std::string> TaskIdsFor(const std::vector<TaskUnit>& task_units,
                                    const std::filesystem::path& state_directory);

}  // namespace soilbin::sweep

#endif  // SOILBIN_SWEEP_SLURM_H_
