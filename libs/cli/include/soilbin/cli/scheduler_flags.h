// The flags that send a tool's DEM runs to a cluster scheduler (docs/scale-out.md), shared by
// every tool that runs sweeps (soilbin-dem sweep, soilbin-calibrate):
//   --scheduler local|slurm, --slurm-partition, --slurm-account, --slurm-time, --slurm-mem,
//   --slurm-cpus-per-task, --slurm-max-concurrent, --slurm-units-per-task, --slurm-sbatch LINE...,
//   --dry-run, --no-wait and --slurm-collect (where the tool offers them), and the two flags a
//   Slurm task's own command line carries: --slurm-task-file FILE --slurm-task N.
#ifndef SOILBIN_CLI_SCHEDULER_FLAGS_H_
#define SOILBIN_CLI_SCHEDULER_FLAGS_H_

#include <boost/program_options.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/sweep/slurm.h"

namespace soilbin::cli {

// The flags as parsed (bound by AddSchedulerFlags); ResolveSchedulerFlags checks and types them.
struct SchedulerFlagValues {
  std::string scheduler = "local";
  std::string partition, account, time_limit, memory;
  int cpus_per_task = 1;
  int max_concurrent = 0;
  int units_per_task = 0;
  std::vector<std::string> extra_sbatch;
  bool no_wait = false;
  bool collect = false;
  bool dry_run = false;
  std::string task_file;
  int task = -1;
};

struct SchedulerFlags {
  sweep::Scheduler scheduler = sweep::Scheduler::kLocal;
  sweep::SlurmOptions slurm;  // slurm.wait is false with --no-wait.
  bool dry_run = false;
  // --slurm-collect: wait for the job an earlier (--no-wait) command submitted and assemble what
  // its tasks stored; submit nothing (the next run without it resubmits what is missing).
  bool collect = false;
  // Set in a Slurm task (the batch script adds them): the task file and this task's index.
  std::optional<std::filesystem::path> task_file;
  int task = -1;
  // The flags of `values` that describe the cluster (--scheduler and every --slurm-* option that
  // differs from its default), as arguments to hand on to another tool's command line; without
  // --no-wait, --slurm-collect, --dry-run and the task flags, which the caller adds as it needs.
  std::vector<std::string> SchedulerArguments(const SchedulerFlagValues& values);

  // This program's absolute path and its arguments: what a task runs again.
  std::vector<std::string> command_line;

  bool task_mode() const { return task_file.has_value(); }
};

// Adds the flags to `desc`, bound to `values`; `with_no_wait` adds --no-wait and --slurm-collect
// too (the tools whose command ends at one submission: soilbin-dem sweep, soilbin-diagnose plan).
void AddSchedulerFlags(boost::program_options::options_description* desc,
                       SchedulerFlagValues* values, bool with_no_wait);

// Checks and types the parsed flags; `command_line` is what a task runs again (ThisProgram() and
// the arguments after it). InvalidArgument (a usage error) for an unknown scheduler, a --slurm-*
// flag, --no-wait or --dry-run without --scheduler slurm, an invalid option value, or a task file
// without its index.
Result<SchedulerFlags> ResolveSchedulerFlags(const SchedulerFlagValues& values,
                                             std::vector<std::string> command_line);

// The flags of `values` that describe the cluster (--scheduler and every --slurm-* option that
// differs from its default), as arguments to hand on to another tool's command line; without
// --no-wait, --slurm-collect, --dry-run and the task flags, which the caller adds as it needs.
std::vector<std::string> SchedulerArguments(const SchedulerFlagValues& values);

// This program's absolute path (/proc/self/exe; `argv0` made absolute where that is missing).
std::string ThisProgram(const char* argv0);

}  // namespace soilbin::cli

#endif  // SOILBIN_CLI_SCHEDULER_FLAGS_H_
