#include "soilbin/cli/scheduler_flags.h"

#include <fmt/format.h>

namespace soilbin::cli {

namespace po = boost::program_options;
namespace fs = std::filesystem;

void AddSchedulerFlags(po::options_description* desc, SchedulerFlagValues* v, bool with_no_wait) {
  desc->add_options()("scheduler", po::value(&v->scheduler),
                      "where the DEM runs go: local (default) or slurm (one job array)")(
      "slurm-partition", po::value(&v->partition), "--scheduler slurm: sbatch --partition")(
      "slurm-account", po::value(&v->account), "--scheduler slurm: sbatch --account")(
      "slurm-time", po::value(&v->time_limit), "--scheduler slurm: --time per array task")(
      "slurm-mem", po::value(&v->memory), "--scheduler slurm: --mem per array task")(
      "slurm-cpus-per-task", po::value(&v->cpus_per_task),
      "--scheduler slurm: CPUs per task (runs it does at once; default 1)")(
      "slurm-max-concurrent", po::value(&v->max_concurrent),
      "--scheduler slurm: tasks running at once (the array's %K; 0: no limit)")(
      "slurm-units-per-task", po::value(&v->units_per_task),
      "--scheduler slurm: runs per array task (0: one, more past 1000 tasks)")(
      "slurm-sbatch", po::value(&v->extra_sbatch)->composing(),
      "--scheduler slurm: an extra #SBATCH line (repeatable)")(
      "dry-run", po::bool_switch(&v->dry_run),
      "--scheduler slurm: print the batch script, submit nothing")(
      "slurm-task-file", po::value(&v->task_file), "(a Slurm task's own flag: its tasks.json)")(
      "slurm-task", po::value(&v->task), "(a Slurm task's own flag: its array index)");
  if (with_no_wait) {
    desc->add_options()("no-wait", po::bool_switch(&v->no_wait),
                        "--scheduler slurm: return once the job is submitted")(
        "slurm-collect", po::bool_switch(&v->collect),
        "--scheduler slurm: wait for the job a --no-wait run submitted and write the tables "
        "from what its tasks stored; submit nothing");
  }
}

std::vector<std::string> SchedulerArguments(const SchedulerFlagValues& v) {
  const SchedulerFlagValues d;
  std::vector<std::string> a;
  if (v.scheduler != d.scheduler) a.insert(a.end(), {"--scheduler", v.scheduler});
  auto text = [&](const char* flag, const std::string& value) {
    if (!value.empty()) a.insert(a.end(), {flag, value});
  };
  auto number = [&](const char* flag, int value, int default_value) {
    if (value != default_value) a.insert(a.end(), {flag, std::to_string(value)});
  };
  text("--slurm-partition", v.partition);
  text("--slurm-account", v.account);
  text("--slurm-time", v.time_limit);
  text("--slurm-mem", v.memory);
  number("--slurm-cpus-per-task", v.cpus_per_task, d.cpus_per_task);
  number("--slurm-max-concurrent", v.max_concurrent, d.max_concurrent);
  number("--slurm-units-per-task", v.units_per_task, d.units_per_task);
  for (const auto& line : v.extra_sbatch) a.insert(a.end(), {"--slurm-sbatch", line});
  return a;
}

std::string ThisProgram(const char* argv0) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::absolute(argv0 ? argv0 : "").string() : self.string();
}

Result<SchedulerFlags> ResolveSchedulerFlags(const SchedulerFlagValues& v,
                                             std::vector<std::string> command_line) {
  SchedulerFlags f;
  f.command_line = std::move(command_line);
  SOILBIN_ASSIGN_OR_RETURN(f.scheduler, sweep::SchedulerFromString(v.scheduler));
  f.slurm.partition = v.partition;
  f.slurm.account = v.account;
  f.slurm.time_limit = v.time_limit;
  f.slurm.memory = v.memory;
  f.slurm.cpus_per_task = v.cpus_per_task;
  f.slurm.max_concurrent = v.max_concurrent;
  f.slurm.units_per_task = v.units_per_task;
  f.slurm.extra_sbatch = v.extra_sbatch;
  f.slurm.wait = !v.no_wait;
  f.dry_run = v.dry_run;
  const SchedulerFlagValues defaults;
  const bool slurm_flag = !v.partition.empty() || !v.account.empty() || !v.time_limit.empty() ||
                          !v.memory.empty() || v.cpus_per_task != defaults.cpus_per_task ||
                          v.max_concurrent != defaults.max_concurrent ||
                          v.units_per_task != defaults.units_per_task || !v.extra_sbatch.empty() ||
                          v.no_wait || v.collect || v.dry_run;
  if (slurm_flag && f.scheduler != sweep::Scheduler::kSlurm) {
    return InvalidArgumentError(
        "the --slurm-* flags, --no-wait and --dry-run need --scheduler slurm");
  }
  if (v.collect && (v.no_wait || v.dry_run)) {
    return InvalidArgumentError(
        "--slurm-collect waits and submits nothing: not with --no-wait "
        "or --dry-run");
  }
  f.collect = v.collect;
  std::string error;
  if (!f.slurm.IsValid(&error)) return InvalidArgumentError(error);
  if (v.task_file.empty() != (v.task < 0)) {
    return InvalidArgumentError(
        "--slurm-task-file and --slurm-task N (N >= 0) go together (a Slurm task)");
  }
  if (!v.task_file.empty()) {
    f.task_file = v.task_file;
    f.task = v.task;
  }
  return f;
}

}  // namespace soilbin::cli
