// soilbin-diagnose: where the model fails, which physical effect is missing, and how far adding
// it cuts the error. Works on tables (docs/diagnose.md):
//   plan     prints the DEM run budget and writes the runs (a script over soilbin-dem sweep);
//            --execute runs them, here or (--scheduler slurm) as Slurm job arrays
//   analyze  residual maps, candidate scores, posterior, leave-one-out, confirmation, report
#include <boost/program_options.hpp>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "soilbin/archive/archive.h"
#include "soilbin/cli/cli.h"
#include "soilbin/cli/scheduler_flags.h"
#include "soilbin/core/cli.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/progress.h"
#include "soilbin/core/strings.h"
#include "soilbin/core/version.h"
#include "soilbin/diagnose/diagnosis.h"
#include "soilbin/diagnose/manifest.h"
#include "soilbin/diagnose/outputs.h"
#include "soilbin/diagnose/plan.h"
#include "soilbin/io/csv_table.h"

namespace fs = std::filesystem;
namespace po = boost::program_options;

namespace soilbin {
namespace {

constexpr char kTool[] = "soilbin-diagnose";

struct ExperimentFlags {
  std::string experiment;  // Overrides the manifest's.
  std::string archive;
  std::string archive_sessions;
  std::string archive_soil;
  std::string archive_tool;
};

void AddExperimentFlags(po::options_description& desc, ExperimentFlags* f) {
  // clang-format off
  desc.add_options()
      ("experiment", po::value(&f->experiment),
       "experiment table (CSV: factor columns, R_mean, R_sd, R_n); overrides the manifest's")
      ("experiment-archive", po::value(&f->archive),
       "take the experiment from this soilbin-archive database instead")
      ("archive-session", po::value(&f->archive_sessions),
       "with --experiment-archive: comma-separated session ids (default: all)")
      ("archive-soil", po::value(&f->archive_soil), "with --experiment-archive: soil name")
      ("archive-tool", po::value(&f->archive_tool), "with --experiment-archive: tool id");
  // clang-format on
}

Result<io::CsvTable> LoadExperiment(const ExperimentFlags& f, const diagnose::Manifest& m) {
  if (!f.archive.empty()) {
    if (!f.experiment.empty())
      return InvalidArgumentError("give at most one of --experiment and --experiment-archive");
    SOILBIN_ASSIGN_OR_RETURN(archive::Archive db,
                             archive::Archive::Open(f.archive, archive::Archive::Mode::kReadOnly));
    archive::ExportOptions options;
    options.filter.session_ids = SplitList(f.archive_sessions);
    options.filter.soil = f.archive_soil;
    options.filter.tool = f.archive_tool;
    options.responses = m.outputs;
    std::string error;
    if (!options.IsValid(&error)) return InvalidArgumentError(error);
    SOILBIN_ASSIGN_OR_RETURN(archive::ConditionTable table, db.ExportConditions(options));
    LogInfo("experiment: {} condition(s) from {}", table.rows.size(), f.archive);
    return io::ParseCsv(archive::FormatConditionTableCsv(table, ""), f.archive + " (archive)");
  }
  const fs::path path = f.experiment.empty() ? m.experiment : fs::path(f.experiment);
  if (path.empty())
    return InvalidArgumentError(
        "no experiment: give --experiment, --experiment-archive, or 'experiment' in the manifest");
  return io::ReadCsvFile(path);
}

// ---- plan --------------------------------------------------------------------------------------

struct PlanFlags {
  std::string manifest;
  ExperimentFlags experiment;
  std::string out_dir = "diagnose_plan";
  std::string command_template;
  int seeds = 2;
  bool screening = false;
  bool execute = false;
  cli::SchedulerFlagValues scheduler_values;  // --scheduler slurm, --slurm-*, --no-wait, ...
  cli::SchedulerFlags scheduler;              // ... as checked by ResolveSchedulerFlags.
};

Status RunPlan(const PlanFlags& flags) {
  SOILBIN_ASSIGN_OR_RETURN(diagnose::Manifest m, diagnose::ReadManifest(flags.manifest));
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable experiment, LoadExperiment(flags.experiment, m));
  if (flags.seeds < 0) return InvalidArgumentError("--seeds must be ≥ 0");
  // The conditions are the experiment's: a baseline is not needed to plan.
  std::vector<diagnose::Condition> conditions;
  std::vector<std::size_t> cols;
  for (const auto& f : m.factors) {
    SOILBIN_ASSIGN_OR_RETURN(std::size_t col, experiment.ColumnIndex(f));
    cols.push_back(col);
  }
  for (std::size_t r = 0; r < experiment.num_rows(); ++r) {
    diagnose::Condition c;
    for (std::size_t f = 0; f < cols.size(); ++f) {
      c.factor_values.push_back(std::string(Trim(experiment.cell(r, cols[f]))));
      c.factor_numbers.push_back(
          ParseDouble(c.factor_values.back()).value_or(std::numeric_limits<double>::quiet_NaN()));
    }
    conditions.push_back(std::move(c));
  }
  const std::vector<int> screen =
      flags.screening ? diagnose::ScreeningConditions(conditions) : std::vector<int>{};
  const int n = static_cast<int>(conditions.size());
  const int k = static_cast<int>(m.candidates.size());
  const diagnose::RunBudget budget = diagnose::ComputeRunBudget(
      n, flags.seeds, k, static_cast<int>(screen.size()), flags.screening ? std::min(k, 2) : -1);
  std::cerr << budget.ToText();
  if (flags.screening)
    std::cerr << fmt::format(
        "  (screening assumes the 2 leading candidates are completed; analyze says which)\n");

  const fs::path dir(flags.out_dir);
  auto conditions_csv = [&](const std::vector<int>& idx) {
    std::vector<std::vector<std::string>> rows;
    for (int i : idx) rows.push_back(conditions[i].factor_values);
    return io::FormatCsv(m.factors, rows);
  };
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(dir / "conditions_all.csv", conditions_csv(all)));
  if (flags.screening)
    SOILBIN_RETURN_IF_ERROR(
        WriteFileAtomically(dir / "conditions_screening.csv", conditions_csv(screen)));
  std::vector<diagnose::PlannedRun> runs;
  const std::string all_path = (dir / "conditions_all.csv").string();
  // The baseline runs get an override with no effects, so that every command has the same form.
  const fs::path none_ov = dir / "override_baseline.json";
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(
      none_ov, fmt::format("{{\n  \"format\": \"soilbin-effect-override/1\",\n  "
                           "\"baseline_scenario\": \"{}\",\n  \"status\": \"baseline\",\n  "
                           "\"effects\": []\n}}\n",
                           m.baseline_scenario)));
  runs.push_back({"baseline", (dir / "baseline.csv").string(), all_path, none_ov.string(), 1, n, "",
                  m.baseline_scenario});
  for (int s = 0; s < flags.seeds; ++s)
    runs.push_back({fmt::format("seed_{}", s + 2),
                    (dir / fmt::format("baseline_seed{}.csv", s + 2)).string(), all_path,
                    none_ov.string(), s + 2, n, "", m.baseline_scenario});
  for (const auto& spec : m.candidates) {
    const auto& c = spec.candidate;
    // The override of the fingerprint run: the effect at its reference strength.
    const fs::path ov = dir / ("override_" + c.name + ".json");
    // A recalibration runs its own bin file (the baseline with the parameter perturbed) with no
    // effect added; an effect runs the baseline's with the effect at its reference strength.
    const bool recal = c.kind == diagnose::CandidateKind::kRecalibration;
    const std::string json = recal ? fmt::format(
                                         "{{\n  \"format\": \"soilbin-effect-override/1\",\n  "
                                         "\"baseline_scenario\": \"{}\",\n  "
                                         "\"status\": \"baseline\",\n  \"effects\": []\n}}\n",
                                         spec.scenario)
                                   : fmt::format(
                                         "{{\n  \"format\": \"soilbin-effect-override/1\",\n  "
                                         "\"baseline_scenario\": \"{}\",\n  "
                                         "\"status\": \"fingerprint\",\n  \"effects\": "
                                         "[{{\"name\": \"{}\", \"effect\": \"{}\", "
                                         "\"pair\": \"{}\", \"parameter\": \"{}\", \"unit\": "
                                         "\"{}\", \"value\": {}}}]\n}}\n",
                                         m.baseline_scenario, c.name, c.effect, c.pair, c.parameter,
                                         c.unit, FormatDoubleRoundTrip(c.reference_value));
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(ov, json));
    runs.push_back({"fp_" + c.name, (dir / ("fp_" + c.name + ".csv")).string(),
                    flags.screening ? (dir / "conditions_screening.csv").string() : all_path,
                    ov.string(), 1, flags.screening ? static_cast<int>(screen.size()) : n, "",
                    recal && !spec.scenario.empty() ? spec.scenario : m.baseline_scenario});
  }
  const std::string tmpl =
      flags.command_template.empty() ? m.command_template : flags.command_template;
  std::vector<std::vector<std::string>> rows;
  std::string script =
      "#!/bin/sh\n# Written by soilbin-diagnose plan: the DEM runs of a diagnosis.\n"
      "# The confirmation run follows from 'soilbin-diagnose analyze' "
      "(next_runs.csv, effect_override.json).\nset -e\n";
  for (auto& r : runs) {
    r.command = tmpl.empty() ? "" : diagnose::ExpandTemplate(tmpl, r);
    rows.push_back({r.name, r.table, r.conditions, r.override_file, std::to_string(r.seed),
                    std::to_string(r.num_conditions), r.command});
    if (!r.command.empty()) script += r.command + "\n";
  }
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(
      dir / "runs.csv",
      io::FormatCsv(
          {"name", "table", "conditions", "override", "seed", "num_conditions", "command"}, rows)));
  if (!tmpl.empty()) SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(dir / "run_plan.sh", script));
  LogInfo("wrote {} (runs.csv{})", dir.string(), tmpl.empty() ? "" : ", run_plan.sh");
  if (!flags.execute) return Status::Ok();
  if (tmpl.empty()) return InvalidArgumentError("--execute needs a command template");
  diagnose::ExecuteOptions eo;
  eo.slurm = flags.scheduler.scheduler == sweep::Scheduler::kSlurm;
  eo.scheduler_arguments = cli::SchedulerArguments(flags.scheduler_values);
  eo.wait = flags.scheduler.slurm.wait;
  eo.dry_run = flags.scheduler.dry_run;
  eo.progress = GetVerbosity() != Verbosity::kQuiet;
  SOILBIN_ASSIGN_OR_RETURN(const diagnose::ExecuteSummary done, diagnose::ExecutePlan(runs, eo));
  LogInfo("{}", done.ToString());
  if (!done.failed.empty()) {
    return DataError(fmt::format("{} of {} DEM runs failed", done.failed.size(), runs.size()));
  }
  return Status::Ok();
}

// ---- analyze -----------------------------------------------------------------------------------

struct AnalyzeFlags {
  std::string manifest;
  ExperimentFlags experiment;
  std::string out_dir = "diagnosis";
  std::string candidates;
  std::string prior = "half-normal";
  double prior_scale = 1.0;
  double gate_alpha = 0.05;
  double similarity = 0.9;
  double fingerprint_correlation = 1.0;
  bool reference_is_dem = false;
  bool no_shared_offset = false;
  double preparation_cv = -1.0;
  double detect_power = 0.8;
  int max_steps = 3;
  bool no_pool_cv = false;
  bool no_dem_scatter = false;
  bool no_report = false;
  bool no_loo = false;
};

Status RunAnalyze(const AnalyzeFlags& flags) {
  SOILBIN_ASSIGN_OR_RETURN(diagnose::Manifest m, diagnose::ReadManifest(flags.manifest));
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable experiment, LoadExperiment(flags.experiment, m));
  diagnose::DiagnosisOptions options;
  SOILBIN_ASSIGN_OR_RETURN(options.prior, diagnose::ThetaPriorFromString(flags.prior));
  options.prior_scale = flags.prior_scale;
  options.gate_alpha = flags.gate_alpha;
  options.similarity_threshold = flags.similarity;
  options.fingerprint_correlation = flags.fingerprint_correlation;
  options.uncertainty.reference_is_dem = flags.reference_is_dem;
  options.uncertainty.shared_offset = !flags.no_shared_offset;
  options.uncertainty.preparation_cv = flags.preparation_cv;
  options.detect_power = flags.detect_power;
  options.max_steps = flags.max_steps;
  options.uncertainty.pool_cv = !flags.no_pool_cv;
  options.uncertainty.include_dem_scatter = !flags.no_dem_scatter;
  options.leave_one_out = !flags.no_loo;
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  SOILBIN_ASSIGN_OR_RETURN(diagnose::Dataset ds,
                           diagnose::LoadDataset(m, experiment, SplitList(flags.candidates)));
  for (const auto& n : ds.notes) LogWarning("{}", n);
  // The runs this diagnosis stands on.
  int screen = 0;
  for (const auto& c : ds.candidates) {
    int covered = 0;
    for (int i = 0; i < ds.num_conditions(); ++i) covered += std::isfinite(c.simulated[0][i]);
    if (covered < ds.num_conditions()) screen = std::max(screen, covered);
  }
  SOILBIN_ASSIGN_OR_RETURN(diagnose::Diagnosis d, diagnose::Diagnose(ds, options));
  // After a screening pass only the leading candidates are completed (next_runs.csv).
  const diagnose::RunBudget budget =
      diagnose::ComputeRunBudget(ds.num_conditions(), static_cast<int>(ds.baseline_seeds.size()),
                                 static_cast<int>(ds.candidates.size()), screen,
                                 screen > 0 ? static_cast<int>(d.leading.size()) : -1);
  std::cerr << budget.ToText();
  diagnose::WriteOptions wo;
  wo.out_dir = flags.out_dir;
  wo.generator = VersionString();
  wo.baseline_scenario = m.baseline_scenario;
  wo.html = !flags.no_report;
  wo.experiment = &experiment;
  wo.inputs = {m.path, m.baseline};
  if (!m.experiment.empty()) wo.inputs.push_back(m.experiment);
  for (const auto& s : m.baseline_seeds) wo.inputs.push_back(s);
  for (const auto& c : m.candidates)
    if (!c.table.empty()) wo.inputs.push_back(c.table);
  if (m.confirmation) wo.inputs.push_back(m.confirmation->table);
  if (!m.baseline_scenario.empty()) wo.inputs.push_back(m.path.parent_path() / m.baseline_scenario);
  SOILBIN_ASSIGN_OR_RETURN(diagnose::WriteSummary written,
                           diagnose::WriteDiagnosis(ds, d, budget, wo));
  LogInfo("wrote {} files to {}{}", written.files.size(), flags.out_dir,
          written.html.empty() ? "" : "; report: " + written.html.string());
  std::cout << "verdict: " << diagnose::ToString(d.verdict) << "\n" << d.summary << "\n";
  return Status::Ok();
}

int PlanMain(int argc, char** argv) {
  PlanFlags flags;
  po::options_description desc(
      "Usage: soilbin-diagnose plan --manifest FILE [options]\n\nPrints the DEM run budget of a "
      "diagnosis and writes the runs: runs.csv, the condition lists, one effect override per "
      "fingerprint run, and run_plan.sh when a command template is given.\n\nOptions");
  AddExperimentFlags(desc, &flags.experiment);
  // clang-format off
  desc.add_options()
      ("manifest", po::value(&flags.manifest)->required(), "diagnosis manifest (JSON)")
      ("out-dir,o", po::value(&flags.out_dir)->default_value(flags.out_dir), "output directory")
      ("seeds", po::value(&flags.seeds)->default_value(flags.seeds),
       "extra baseline runs with other seeds (the DEM's run-to-run scatter)")
      ("screening", po::bool_switch(&flags.screening),
       "run the fingerprints at the corner and centre conditions first")
      ("command-template", po::value(&flags.command_template),
       "command per run with {table} {conditions} {seed} {override} {name}; overrides the "
       "manifest's")
      ("execute", po::bool_switch(&flags.execute),
       "also run the commands (one at a time, or with --scheduler slurm every soilbin-dem sweep "
       "as a job array; existing tables are kept, so a rerun resumes)");
  // clang-format on
  cli::AddSchedulerFlags(&desc, &flags.scheduler_values, /*with_no_wait=*/true);
  return cli::ParseAndRun(std::string(kTool) + " plan", argc, argv, desc, nullptr, [&] {
    if (flags.scheduler_values.collect || !flags.scheduler_values.task_file.empty()) {
      return InvalidArgumentError(
          "--slurm-collect and the task flags belong to soilbin-dem sweep, not plan");
    }
    SOILBIN_ASSIGN_OR_RETURN(flags.scheduler,
                             cli::ResolveSchedulerFlags(flags.scheduler_values, {}));
    if (flags.scheduler.scheduler == sweep::Scheduler::kSlurm && !flags.execute) {
      return InvalidArgumentError("--scheduler slurm needs --execute");
    }
    return RunPlan(flags);
  });
}

int AnalyzeMain(int argc, char** argv) {
  AnalyzeFlags flags;
  po::options_description desc(
      "Usage: soilbin-diagnose analyze --manifest FILE [options]\n\nWhere the model fails "
      "(residual "
      "maps in standard errors, χ² gate), which candidate effect is missing (strength, Δχ², "
      "p-value, AICc, Bayes factor, posterior with 'none', groups of look-alike fingerprints, "
      "leave-one-out), and the error before and after adding it. Writes residuals.csv, "
      "candidates.csv, loo.csv, stages.csv, diagnosis.json, next_runs.csv, effect_override.json, "
      "predicted_simulation.csv, validation_*.md and diagnosis.html.\n\nOptions");
  AddExperimentFlags(desc, &flags.experiment);
  // clang-format off
  desc.add_options()
      ("manifest", po::value(&flags.manifest)->required(), "diagnosis manifest (JSON)")
      ("out-dir,o", po::value(&flags.out_dir)->default_value(flags.out_dir), "output directory")
      ("candidates", po::value(&flags.candidates),
       "comma-separated candidate names to score (default: every candidate with a table)")
      ("prior", po::value(&flags.prior)->default_value(flags.prior),
       "prior on the strength θ ≥ 0: 'half-normal' (scale τ) or 'uniform' (on [0, scale])")
      ("prior-scale", po::value(&flags.prior_scale)->default_value(flags.prior_scale),
       "τ of the half-normal prior, or the upper end of the uniform one, in reference strengths")
      ("gate-alpha", po::value(&flags.gate_alpha)->default_value(flags.gate_alpha),
       "the baseline 'agrees' (no effect proposed) when P(χ² ≥ observed) > this")
      ("similarity", po::value(&flags.similarity)->default_value(flags.similarity),
       "fingerprints with a cosine similarity above this form one group")
      ("fingerprint-correlation",
       po::value(&flags.fingerprint_correlation)->default_value(flags.fingerprint_correlation),
       "correlation ρ in [0, 1] of a fingerprint run's DEM noise with the baseline's: 1 = exact "
       "fingerprints (the linear fit), 0 = each diverges like another seed (the strength is "
       "corrected for the fingerprints' noise; for fingerprints well above it)")
      ("reference-is-dem", po::bool_switch(&flags.reference_is_dem),
       "the measurements are themselves one DEM realization (a soilbin-synth session, a DEM "
       "reference): add the seed runs' DEM scatter to their uncertainty")
      ("no-shared-offset", po::bool_switch(&flags.no_shared_offset),
       "treat the cells as independent (no shared bed/preparation offset per output)")
      ("preparation-cv", po::value(&flags.preparation_cv)->default_value(flags.preparation_cv),
       "the lab preparation's shared offset CV (fraction); < 0: from the manifest's "
       "lab_preparations, else the bed's with --reference-is-dem, else 0")
      ("detect-power", po::value(&flags.detect_power)->default_value(flags.detect_power),
       "the probability with which the detectable sizes are found at the gate's level")
      ("max-steps", po::value(&flags.max_steps)->default_value(flags.max_steps),
       "explanations added one after the other at most")
      ("no-pool-cv", po::bool_switch(&flags.no_pool_cv),
       "use each condition's own SD instead of the CV pooled over conditions")
      ("no-dem-scatter", po::bool_switch(&flags.no_dem_scatter),
       "ignore the seed runs' scatter in the standard errors")
      ("no-loo", po::bool_switch(&flags.no_loo), "skip the leave-one-condition-out check")
      ("no-report", po::bool_switch(&flags.no_report),
       "skip diagnosis.html and its figures (no gnuplot needed)");
  // clang-format on
  return cli::ParseAndRun(std::string(kTool) + " analyze", argc, argv, desc, nullptr,
                          [&] { return RunAnalyze(flags); });
}

}  // namespace
}  // namespace soilbin

int main(int argc, char** argv) {
  return soilbin::cli::RunSubcommands(
      soilbin::kTool, argc, argv,
      {{"plan", "print the DEM run budget and write the runs of a diagnosis", soilbin::PlanMain},
       {"analyze", "diagnose: residual maps, candidate effects, posterior, report",
        soilbin::AnalyzeMain}});
}
