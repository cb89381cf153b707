#include "soilbin/sweep/slurm.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/process.h"
#include "soilbin/core/strings.h"

namespace soilbin::sweep {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kTaskFormatVersion = 1;

fs::path Absolute(const fs::path& p) { return fs::absolute(p).lexically_normal(); }

// Slurm's job names and option values are written on #SBATCH lines: no line breaks.
bool OneLine(const std::string& s) { return s.find_first_of("\r\n") == std::string::npos; }

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// True while `job_id` still has tasks in the queue (pending, running, completing).
Result<bool> JobInQueue(const std::string& job_id, const SlurmOptions& o) {
  // squeue exits non-zero for a job id the controller has already purged: that is "not queued".
  SOILBIN_ASSIGN_OR_RETURN(const ProcessResult r, RunProcess({o.squeue, "--noheader", "--jobs",
                                                              job_id, "--format", "%i"}));
  if (!r.ok()) {
    if (r.stderr_text.find("Invalid job id") != std::string::npos) return false;
    return FailedPreconditionError(
        fmt::format("{} --jobs {} failed: {}", o.squeue, job_id, r.Describe()));
  }
  return !Trim(r.stdout_text).empty();
}

Status WaitForJob(const std::string& job_id, const SlurmOptions& o) {
  int errors = 0;
  for (;;) {
    auto queued = JobInQueue(job_id, o);
    if (!queued.ok()) {
      // A controller that is briefly unreachable is common on a busy cluster: retry a few times.
      if (++errors >= 5) return queued.status();
      LogWarning("slurm: {} (retrying)", queued.status().message());
    } else if (!*queued) {
      return Status::Ok();
    } else {
      errors = 0;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(o.poll_seconds));
  }
}

// The job id in JOB_DIRECTORY/job.json; empty when nothing was submitted there.
Result<std::string> RecordedJob(const fs::path& job_directory) {
  const fs::path job_file = job_directory / "job.json";
  std::error_code ec;
  if (!fs::exists(job_file, ec)) return std::string();
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(job_file));
  try {
    return json::parse(text).at("job_id").get<std::string>();
  } catch (const json::exception& e) {
    return ParseError(job_file.string() + ": expected {\"job_id\": \"...\"}: " + e.what());
  }
}

}  // namespace

const char* ToString(Scheduler s) {
  switch (s) {
    case Scheduler::kLocal:
      return "local";
    case Scheduler::kSlurm:
      return "slurm";
  }
  return "?";
}

Result<Scheduler> SchedulerFromString(const std::string& s) {
  for (Scheduler k : {Scheduler::kLocal, Scheduler::kSlurm}) {
    if (s == ToString(k)) return k;
  }
  return InvalidArgumentError("--scheduler: expected local or slurm, found '" + s + "'");
}

bool SlurmOptions::IsValid(std::string* error) const {
  std::string e;
  if (cpus_per_task < 1) {
    e = fmt::format("cpus_per_task must be >= 1 (got {})", cpus_per_task);
  } else if (ntasks < 1) {
    e = fmt::format("ntasks must be >= 1 (got {})", ntasks);
  } else if (max_concurrent < 0) {
    e = fmt::format("max_concurrent must be >= 0 (got {})", max_concurrent);
  } else if (units_per_task < 0) {
    e = fmt::format("units_per_task must be >= 0 (got {})", units_per_task);
  } else if (max_array_tasks < 1) {
    e = fmt::format("max_array_tasks must be >= 1 (got {})", max_array_tasks);
  } else if (!(poll_seconds > 0) || !std::isfinite(poll_seconds)) {
    e = fmt::format("poll_seconds must be > 0 (got {})", poll_seconds);
  } else if (sbatch.empty() || squeue.empty()) {
    e = "the sbatch and squeue commands must be named";
  } else if (job_name.empty() || !OneLine(job_name) ||
             job_name.find_first_of(" \t'\"") != std::string::npos) {
    e = fmt::format("job_name '{}' must be one word", job_name);
  } else {
    for (const auto* s : {&partition, &account, &time_limit, &memory}) {
      if (!OneLine(*s) || s->find_first_of(" \t") != std::string::npos) {
        e = fmt::format("'{}' is not a single Slurm option value", *s);
        break;
      }
    }
    for (const auto& line : extra_sbatch) {
      if (e.empty() && (!OneLine(line) || Trim(line).empty())) {
        e = fmt::format("extra sbatch line '{}' must be one non-empty line", line);
      }
    }
  }
  if (!e.empty() && error) *error = e;
  return e.empty();
}

std::string SlurmSubmission::ToString() const {
  if (pending_units == 0) return "nothing to submit: every unit has a result";
  if (job_id.empty())
    return fmt::format("{} units in {} tasks (not submitted)", pending_units, tasks);
  return fmt::format("job {}: {} units in {} tasks, {}", job_id, pending_units, tasks,
                     waited ? "finished" : "submitted");
}

std::vector<TaskUnit> PendingUnits(const std::vector<SlurmSweep>& sweeps) {
  std::vector<TaskUnit> pending;
  for (const auto& s : sweeps) {
    const fs::path state = Absolute(s.options.state_directory);
    for (const auto& u : s.units) {
      if (!HasValidStoredResult(state, u, s.options.fingerprint)) pending.push_back({state, u.id});
    }
  }
  return pending;
}

std::vector<std::vector<TaskUnit>> PartitionTasks(const std::vector<TaskUnit>& pending,
                                                  const SlurmOptions& o) {
  std::vector<std::vector<TaskUnit>> tasks;
  if (pending.empty()) return tasks;
  const std::size_t n = pending.size();
  std::size_t per = o.units_per_task > 0 ? static_cast<std::size_t>(o.units_per_task) : 1;
  const std::size_t cap = static_cast<std::size_t>(std::max(1, o.max_array_tasks));
  if ((n + per - 1) / per > cap) per = (n + cap - 1) / cap;
  for (std::size_t i = 0; i < n; i += per) {
    tasks.emplace_back(pending.begin() + i, pending.begin() + std::min(n, i + per));
  }
  return tasks;
}

std::string SlurmScript(int tasks, const std::vector<std::string>& worker_argv,
                        const fs::path& working_directory, const fs::path& job_directory,
                        const SlurmOptions& o) {
  std::string s = "#!/bin/bash\n";
  s += "# Written by soilbin (docs/scale-out.md): one array task per share of the sweep's units;\n";
  s += "# tasks.json beside this script says which units are whose.\n";
  s += fmt::format("#SBATCH --job-name={}\n", o.job_name);
  s += fmt::format("#SBATCH --array=0-{}{}\n", tasks - 1,
                   o.max_concurrent > 0 ? fmt::format("%{}", o.max_concurrent) : "");
  s += fmt::format("#SBATCH --output={}\n",
                   (Absolute(job_directory) / "logs" / "%A_%a.out").string());
  s += fmt::format("#SBATCH --ntasks={}\n", o.ntasks);
  s += fmt::format("#SBATCH --cpus-per-task={}\n", o.cpus_per_task);
  if (!o.partition.empty()) s += fmt::format("#SBATCH --partition={}\n", o.partition);
  if (!o.account.empty()) s += fmt::format("#SBATCH --account={}\n", o.account);
  if (!o.time_limit.empty()) s += fmt::format("#SBATCH --time={}\n", o.time_limit);
  if (!o.memory.empty()) s += fmt::format("#SBATCH --mem={}\n", o.memory);
  for (const auto& line : o.extra_sbatch) {
    const std::string t(Trim(line));
    s += t.rfind("#SBATCH", 0) == 0 ? t + "\n" : "#SBATCH " + t + "\n";
  }
  s += "set -euo pipefail\n";
  s += "cd " + ShellQuote(Absolute(working_directory).string()) + "\n";
  s += "exec";
  for (const auto& a : worker_argv) s += " " + ShellQuote(a);
  s += " --slurm-task-file " + ShellQuote((Absolute(job_directory) / "tasks.json").string());
  s += " --slurm-task \"$SLURM_ARRAY_TASK_ID\"\n";
  return s;
}

Result<SlurmSubmission> SubmitToSlurm(const std::vector<SlurmSweep>& sweeps,
                                      const std::vector<std::string>& worker_argv,
                                      const fs::path& job_directory, const SlurmOptions& o,
                                      bool dry_run) {
  std::string error;
  if (!o.IsValid(&error)) return InvalidArgumentError("slurm options: " + error);
  if (worker_argv.empty()) return InvalidArgumentError("slurm: no worker command");
  for (const auto& s : sweeps) {
    if (!s.options.IsValid(&error)) return InvalidArgumentError("sweep options: " + error);
  }
  const fs::path job_file = job_directory / "job.json";
  SlurmSubmission sub;
  // A job of an earlier submission that is still queued: its units would run twice.
  if (!dry_run) {
    SOILBIN_ASSIGN_OR_RETURN(const std::string previous, RecordedJob(job_directory));
    if (!previous.empty()) {
      SOILBIN_ASSIGN_OR_RETURN(const bool queued, JobInQueue(previous, o));
      if (queued) {
        if (!o.wait) {
          return FailedPreconditionError(fmt::format(
              "slurm job {} of an earlier submission of this sweep is still queued or running "
              "({}); wait for it (rerun without --no-wait) or scancel it",
              previous, job_file.string()));
        }
        LogInfo("slurm: waiting for job {} of an earlier submission", previous);
        SOILBIN_RETURN_IF_ERROR(WaitForJob(previous, o));
      }
    }
  }
  const std::vector<TaskUnit> pending = PendingUnits(sweeps);
  sub.pending_units = static_cast<int>(pending.size());
  if (pending.empty()) return sub;
  const auto tasks = PartitionTasks(pending, o);
  sub.tasks = static_cast<int>(tasks.size());

  json jt = json::array();
  for (const auto& t : tasks) {
    json units = json::array();
    for (const auto& u : t) units.push_back({{"state", u.state_directory.string()}, {"id", u.id}});
    jt.push_back(units);
  }
  json jsweeps = json::array();
  for (const auto& s : sweeps) {
    jsweeps.push_back({{"state", Absolute(s.options.state_directory).string()},
                       {"fingerprint", s.options.fingerprint}});
  }
  const json task_file = {
      {"format_version", kTaskFormatVersion}, {"sweeps", jsweeps}, {"tasks", jt}};
  sub.script = job_directory / "job.sh";
  sub.script_text = SlurmScript(sub.tasks, worker_argv, fs::current_path(), job_directory, o);
  if (dry_run) return sub;

  std::error_code ec;
  fs::create_directories(job_directory / "logs", ec);
  if (ec) return IoError(job_directory.string() + ": cannot create: " + ec.message());
  SOILBIN_RETURN_IF_ERROR(
      WriteFileAtomically(job_directory / "tasks.json", task_file.dump(2) + "\n"));
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(sub.script, sub.script_text));
  SOILBIN_ASSIGN_OR_RETURN(const ProcessResult r,
                           RunProcess({o.sbatch, "--parsable", sub.script.string()}));
  if (!r.ok()) {
    return FailedPreconditionError(
        fmt::format("{} {} failed: {}", o.sbatch, sub.script.string(), r.Describe()));
  }
  // --parsable prints "jobid" or "jobid;cluster".
  std::string id(Trim(r.stdout_text));
  if (const auto semi = id.find(';'); semi != std::string::npos) id.resize(semi);
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    return FailedPreconditionError(
        fmt::format("{} printed '{}'; expected a job id", o.sbatch, Trim(r.stdout_text)));
  }
  sub.job_id = id;
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(
      job_file,
      json({{"job_id", id}, {"tasks", sub.tasks}, {"submitted", UtcNow()}}).dump(2) + "\n"));
  LogInfo("slurm: submitted job {} ({} units in {} array tasks; logs in {})", id, sub.pending_units,
          sub.tasks, (job_directory / "logs").string());
  if (o.wait) {
    SOILBIN_RETURN_IF_ERROR(WaitForJob(id, o));
    sub.waited = true;
  }
  return sub;
}

Result<std::string> WaitForSubmittedJob(const fs::path& job_directory, const SlurmOptions& o) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string id, RecordedJob(job_directory));
  if (id.empty()) return id;
  SOILBIN_ASSIGN_OR_RETURN(const bool queued, JobInQueue(id, o));
  if (queued) {
    LogInfo("slurm: waiting for job {}", id);
    SOILBIN_RETURN_IF_ERROR(WaitForJob(id, o));
  }
  return id;
}

Result<std::vector<TaskUnit>> ReadSlurmTask(const fs::path& task_file, int task,
                                            const std::vector<SweepOptions>& sweeps) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(task_file));
  const std::string where = task_file.string();
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    return ParseError(where + ": " + e.what());
  }
  if (!j.is_object() || j.value("format_version", 0) != kTaskFormatVersion ||
      !j.contains("sweeps") || !j["sweeps"].is_array() || !j.contains("tasks") ||
      !j["tasks"].is_array()) {
    return DataError(where + ": expected a soilbin task file (format_version " +
                     std::to_string(kTaskFormatVersion) + ", sweeps, tasks)");
  }
  std::map<std::string, std::string> mine;
  for (const auto& s : sweeps) mine[Absolute(s.state_directory).string()] = s.fingerprint;
  for (std::size_t k = 0; k < j["sweeps"].size(); ++k) {
    const json& s = j["sweeps"][k];
    if (!s.is_object() || !s.contains("state") || !s["state"].is_string() ||
        !s.contains("fingerprint") || !s["fingerprint"].is_string()) {
      return DataError(fmt::format("{}: sweeps[{}]: expected {{state, fingerprint}}", where, k));
    }
    const auto it = mine.find(s["state"].get<std::string>());
    if (it == mine.end()) {
      return DataError(
          fmt::format("{}: sweeps[{}]: this command has no sweep with the state "
                      "folder {}",
                      where, k, s["state"].get<std::string>()));
    }
    if (it->second != s["fingerprint"].get<std::string>()) {
      return DataError(fmt::format(
          "{}: sweeps[{}] ({}): the sweep's fingerprint changed since it was submitted (the "
          "scenario, a flag or the program is not the submitted one)",
          where, k, it->first));
    }
  }
  const json& tasks = j["tasks"];
  if (task < 0 || static_cast<std::size_t>(task) >= tasks.size()) {
    return InvalidArgumentError(fmt::format("{}: task {} does not exist (the file has tasks 0-{})",
                                            where, task, static_cast<long long>(tasks.size()) - 1));
  }
  std::vector<TaskUnit> out;
  const json& units = tasks[static_cast<std::size_t>(task)];
  if (!units.is_array())
    return DataError(fmt::format("{}: tasks[{}]: expected an array", where, task));
  for (std::size_t k = 0; k < units.size(); ++k) {
    const json& u = units[k];
    if (!u.is_object() || !u.contains("state") || !u["state"].is_string() || !u.contains("id") ||
        !u["id"].is_string() || !IsValidUnitId(u["id"].get<std::string>())) {
      return DataError(fmt::format("{}: tasks[{}][{}]: expected {{state, id}}", where, task, k));
    }
    const std::string state = u["state"].get<std::string>();
    if (!mine.count(state)) {
      return DataError(
          fmt::format("{}: tasks[{}][{}]: unknown state folder {}", where, task, k, state));
    }
    out.push_back({state, u["id"].get<std::string>()});
  }
  return out;
}

std::vector<std::string> TaskIdsFor(const std::vector<TaskUnit>& task_units,
                                    const fs::path& state_directory) {
  const fs::path want = Absolute(state_directory);
  std::vector<std::string> ids;
  for (const auto& u : task_units) {
    if (Absolute(u.state_directory) == want) ids.push_back(u.id);
  }
  return ids;
}

}  // namespace soilbin::sweep
