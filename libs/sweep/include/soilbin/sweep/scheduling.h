// Where a command's sweeps run and in which role, as the libraries that run sweeps for a tool
// (soil_bin's `soilbin-dem sweep`, calib's DEM model) take it: the scheduler and its Slurm
// options, a dry run, collecting an earlier --no-wait job, and, inside a Slurm array task, the
// task file and index. libs/cli's SchedulerFlags (the flags of docs/scale-out.md) convert to it
// (cli/scheduling.h), so that these libraries need no command-line layer.
#ifndef SOILBIN_SWEEP_SCHEDULING_H_
#define SOILBIN_SWEEP_SCHEDULING_H_

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "soilbin/sweep/slurm.h"

namespace soilbin::sweep {

struct SchedulingOptions {
  Scheduler scheduler = Scheduler::kLocal;
  SlurmOptions slurm;  // slurm.wait is false for a --no-wait submission.
  bool dry_run = false;
  // Wait for the job an earlier (no-wait) submission left and assemble what its tasks stored;
  // submit nothing.
  bool collect = false;
  // Set in a Slurm array task: its task file and index (the batch script passes them).
  std::optional<std::filesystem::path> task_file;
  int task = -1;
  // The program's absolute path and its arguments: what each array task runs again.
  std::vector<std::string> command_line;

  bool task_mode() const { return task_file.has_value(); }
};

}  // namespace soilbin::sweep

#endif  // SOILBIN_SWEEP_SCHEDULING_H_
