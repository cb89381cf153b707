#include "soilbin/diagnose/plan.h"

#include <fmt/format.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>

#include "soilbin/core/logging.h"
#include "soilbin/core/process.h"
#include "soilbin/core/progress.h"

namespace soilbin::diagnose {

std::string RunBudget::ToText() const {
  std::string s =
      fmt::format("DEM run budget ({} conditions, {} extra seed(s), {} candidate(s)):\n",
                  conditions, seeds, candidates);
  s += fmt::format("  baseline            {:5d} runs\n", baseline_runs);
  s += fmt::format("  extra seeds         {:5d} runs  ({} x {})\n", seed_runs, seeds, conditions);
  if (screening_conditions > 0) {
    s += fmt::format("  fingerprints        {:5d} runs  (screening {} x {} + completing {} x {})\n",
                     fingerprint_runs, candidates, screening_conditions, leading,
                     conditions - screening_conditions);
  } else if (fingerprint_seeds > 1) {
    s += fmt::format("  fingerprints        {:5d} runs  ({} x {} paired seeds x {})\n",
                     fingerprint_runs, candidates, fingerprint_seeds, conditions);
  } else {
    s += fmt::format("  fingerprints        {:5d} runs  ({} x {})\n", fingerprint_runs, candidates,
                     conditions);
  }
  s += fmt::format("  confirmation        {:5d} runs\n", confirmation_runs);
  s += fmt::format("  total               {:5d} runs  (+{} if one secant correction is needed)\n",
                   total, correction_runs);
  return s;
}

RunBudget ComputeRunBudget(int conditions, int seeds, int candidates, int screening_conditions,
                           int leading, int fingerprint_seeds) {
  RunBudget b;
  b.fingerprint_seeds = std::max(1, fingerprint_seeds);
  b.conditions = conditions;
  b.seeds = seeds;
  b.candidates = candidates;
  b.screening_conditions =
      screening_conditions > 0 && screening_conditions < conditions ? screening_conditions : 0;
  b.leading = leading < 0 ? candidates : std::min(leading, candidates);
  b.baseline_runs = conditions;
  b.seed_runs = seeds * conditions;
  b.fingerprint_runs =
      b.screening_conditions > 0
          ? candidates * b.screening_conditions + b.leading * (conditions - b.screening_conditions)
          : candidates * conditions;
  b.fingerprint_runs *= b.fingerprint_seeds;
  b.confirmation_runs = candidates > 0 ? conditions : 0;
  b.correction_runs = candidates > 0 ? conditions : 0;
  b.total = b.baseline_runs + b.seed_runs + b.fingerprint_runs + b.confirmation_runs;
  return b;
}

std::vector<int> ScreeningConditions(const std::vector<Condition>& conditions) {
  const int n = static_cast<int>(conditions.size());
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  if (n == 0) return all;
  const std::size_t nf = conditions[0].factor_numbers.size();
  std::vector<double> lo(nf, std::numeric_limits<double>::infinity()), hi(nf, -lo[0]);
  for (const auto& c : conditions)
    for (std::size_t f = 0; f < nf; ++f) {
      if (!std::isfinite(c.factor_numbers[f])) return all;
      lo[f] = std::min(lo[f], c.factor_numbers[f]);
      hi[f] = std::max(hi[f], c.factor_numbers[f]);
    }
  std::vector<int> picked;
  auto add = [&](int i) {
    if (i >= 0 && std::find(picked.begin(), picked.end(), i) == picked.end()) picked.push_back(i);
  };
  // Each corner of the box: the nearest condition in range-normalised distance.
  auto nearest = [&](const std::vector<double>& target) {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      double d = 0.0;
      for (std::size_t f = 0; f < nf; ++f) {
        const double span = hi[f] > lo[f] ? hi[f] - lo[f] : 1.0;
        const double u = (conditions[i].factor_numbers[f] - target[f]) / span;
        d += u * u;
      }
      if (d < best_d - 1e-12) {
        best_d = d;
        best = i;
      }
    }
    return best;
  };
  for (unsigned mask = 0; mask < (1u << nf); ++mask) {
    std::vector<double> t(nf);
    for (std::size_t f = 0; f < nf; ++f) t[f] = (mask >> f) & 1u ? hi[f] : lo[f];
    add(nearest(t));
  }
  std::vector<double> mid(nf);
  for (std::size_t f = 0; f < nf; ++f) mid[f] = 0.5 * (lo[f] + hi[f]);
  add(nearest(mid));
  std::sort(picked.begin(), picked.end());
  return picked;
}

std::string ExpandTemplate(const std::string& t, const PlannedRun& run) {
  std::string out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] == '{') {
      const std::size_t j = t.find('}', i);
      if (j != std::string::npos) {
        const std::string key = t.substr(i + 1, j - i - 1);
        std::string value;
        bool known = true;
        if (key == "table") {
          value = run.table;
        } else if (key == "conditions") {
          value = run.conditions;
        } else if (key == "seed") {
          value = std::to_string(run.seed);
        } else if (key == "override") {
          value = run.override_file;
        } else if (key == "name") {
          value = run.name;
        } else if (key == "scenario") {
          value = run.scenario;
        } else {
          known = false;
        }
        if (known) {
          out += value;
          i = j;
          continue;
        }
      }
    }
    out += t[i];
  }
  return out;
}

}  // namespace soilbin::diagnose

namespace soilbin::diagnose {
namespace {

bool HasTable(const PlannedRun& r) {
  std::error_code ec;
  return std::filesystem::exists(r.table, ec);
}

// `command` with `arguments` appended, each quoted for the shell.
std::string WithArguments(std::string command, const std::vector<std::string>& arguments) {
  for (const auto& a : arguments) command += " " + ShellQuote(a);
  return command;
}

// Runs one command through the shell; its exit status (-1 when it could not be run).
int RunShell(const std::string& name, const std::string& command) {
  LogDebug("{}: {}", name, command);
  const int rc = std::system(command.c_str());
  if (rc == -1) return -1;
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + (WIFSIGNALED(rc) ? WTERMSIG(rc) : 0);
}

}  // namespace

std::string ExecuteSummary::ToString() const {
  std::string s = fmt::format("{} runs: {} with a table", runs, finished);
  if (submitted > 0) s += fmt::format(", {} submitted", submitted);
  if (!failed.empty()) {
    s += fmt::format(", {} failed (", failed.size());
    for (std::size_t k = 0; k < failed.size(); ++k) s += (k ? ", " : "") + failed[k];
    s += ")";
  }
  return s;
}

Result<ExecuteSummary> ExecutePlan(const std::vector<PlannedRun>& runs, const ExecuteOptions& o) {
  for (const auto& r : runs) {
    if (r.command.empty()) return InvalidArgumentError(r.name + ": no command to execute");
  }
  ExecuteSummary sum;
  sum.runs = static_cast<int>(runs.size());
  std::vector<const PlannedRun*> pending;
  for (const auto& r : runs) {
    if (HasTable(r)) {
      LogInfo("{}: {} exists, not rerun", r.name, r.table);
    } else {
      pending.push_back(&r);
    }
  }
  auto count_finished = [&] {
    sum.finished = 0;
    for (const auto& r : runs) sum.finished += HasTable(r);
  };
  std::optional<ProgressBar> bar;
  if (!o.slurm) {
    // One after the other, here.
    if (o.progress) bar.emplace(static_cast<std::int64_t>(pending.size()), "DEM runs");
    for (const PlannedRun* r : pending) {
      const int rc = RunShell(r->name, r->command);
      if (rc != 0 || !HasTable(*r)) {
        LogError("{}: the command failed (status {}) or wrote no {}", r->name, rc, r->table);
        sum.failed.push_back(r->name);
      }
      if (bar) bar->Advance();
    }
    count_finished();
    return sum;
  }
  if (o.dry_run) {
    for (const PlannedRun* r : pending) {
      std::vector<std::string> a = o.scheduler_arguments;
      a.push_back("--dry-run");
      if (RunShell(r->name, WithArguments(r->command, a)) != 0) sum.failed.push_back(r->name);
    }
    count_finished();
    return sum;
  }
  // 1. Submit every pending run's array at once (--no-wait returns after sbatch).
  std::vector<const PlannedRun*> to_collect;
  for (const PlannedRun* r : pending) {
    std::vector<std::string> a = o.scheduler_arguments;
    a.push_back("--no-wait");
    const int rc = RunShell(r->name, WithArguments(r->command, a));
    if (rc == 0) ++sum.submitted;
    if (HasTable(*r)) continue;  // Every unit had its result: assembled at once.
    if (rc != 0) {
      if (!o.wait) {
        LogError("{}: the submission failed (status {})", r->name, rc);
        sum.failed.push_back(r->name);
        continue;
      }
      LogWarning("{}: not submitted now (status {}); collecting decides", r->name, rc);
    }
    to_collect.push_back(r);
  }
  if (!o.wait) {
    count_finished();
    if (!to_collect.empty()) {
      LogInfo(
          "{} run(s) queued on Slurm: rerun the same command without --no-wait to wait for "
          "them and write their tables",
          to_collect.size());
    }
    return sum;
  }
  // 2. Wait for each job and write its table from what the tasks stored; submit nothing.
  if (o.progress) bar.emplace(static_cast<std::int64_t>(to_collect.size()), "Slurm jobs");
  for (const PlannedRun* r : to_collect) {
    std::vector<std::string> a = o.scheduler_arguments;
    a.push_back("--slurm-collect");
    const int rc = RunShell(r->name, WithArguments(r->command, a));
    if (rc != 0 || !HasTable(*r)) {
      LogError(
          "{}: its Slurm job left units without a result (status {}), no {}; rerun to "
          "resubmit only those",
          r->name, rc, r->table);
      sum.failed.push_back(r->name);
    }
    if (bar) bar->Advance();
  }
  count_finished();
  return sum;
}

}  // namespace soilbin::diagnose
