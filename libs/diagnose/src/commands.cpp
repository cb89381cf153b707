#include "soilbin/diagnose/commands.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>

#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
#include "soilbin/core/version.h"
#include "soilbin/diagnose/diagnosis.h"
#include "soilbin/diagnose/outputs.h"
#include "soilbin/diagnose/sizing.h"

namespace soilbin::diagnose {

namespace fs = std::filesystem;

Result<io::CsvTable> LoadExperiment(const ExperimentFlags& f, const Manifest& m,
                                    const ArchiveExperiment& archive_experiment) {
  if (!f.archive.empty()) {
    if (!f.experiment.empty())
      return InvalidArgumentError("give at most one of --experiment and --experiment-archive");
    if (!archive_experiment) return InvalidArgumentError("--experiment-archive is not offered");
    return archive_experiment(f, m.outputs);
  }
  const fs::path path = f.experiment.empty() ? m.experiment : fs::path(f.experiment);
  if (path.empty())
    return InvalidArgumentError(
        "no experiment: give --experiment, --experiment-archive, or 'experiment' in the manifest");
  return io::ReadCsvFile(path);
}

Status RunPlan(const PlanFlags& flags, const ArchiveExperiment& archive_experiment) {
  SOILBIN_ASSIGN_OR_RETURN(Manifest m, ReadManifest(flags.manifest));
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable experiment,
                           LoadExperiment(flags.experiment, m, archive_experiment));
  if (flags.seeds < 0) return InvalidArgumentError("--seeds must be ≥ 0");
  if (!flags.candidates.empty()) {
    const std::vector<std::string> only = SplitList(flags.candidates);
    std::vector<CandidateSpec> kept;
    for (const auto& c : m.candidates)
      if (std::find(only.begin(), only.end(), c.candidate.name) != only.end()) kept.push_back(c);
    for (const auto& name : only)
      if (std::none_of(kept.begin(), kept.end(),
                       [&](const CandidateSpec& c) { return c.candidate.name == name; }))
        return InvalidArgumentError(
            fmt::format("--candidates names '{}', which {} does not list", name, m.path.string()));
    m.candidates = std::move(kept);
  }
  if (flags.fingerprint_seeds < 1 || flags.fingerprint_seeds > 1 + flags.seeds)
    return InvalidArgumentError(fmt::format(
        "--fingerprint-seeds must be in [1, 1 + --seeds] = [1, {}] (each pairs with a baseline "
        "seed), not {}",
        1 + flags.seeds, flags.fingerprint_seeds));
  // The conditions are the experiment's: a baseline is not needed to plan.
  std::vector<Condition> conditions;
  std::vector<std::size_t> cols;
  for (const auto& f : m.factors) {
    SOILBIN_ASSIGN_OR_RETURN(std::size_t col, experiment.ColumnIndex(f));
    cols.push_back(col);
  }
  for (std::size_t r = 0; r < experiment.num_rows(); ++r) {
    Condition c;
    for (std::size_t f = 0; f < cols.size(); ++f) {
      c.factor_values.push_back(std::string(Trim(experiment.cell(r, cols[f]))));
      c.factor_numbers.push_back(
          ParseDouble(c.factor_values.back()).value_or(std::numeric_limits<double>::quiet_NaN()));
    }
    conditions.push_back(std::move(c));
  }
  const std::vector<int> screen =
      flags.screening ? ScreeningConditions(conditions) : std::vector<int>{};
  const int n = static_cast<int>(conditions.size());
  const int k = static_cast<int>(m.candidates.size());
  const RunBudget budget =
      ComputeRunBudget(n, flags.seeds, k, static_cast<int>(screen.size()),
                       flags.screening ? std::min(k, 2) : -1, flags.fingerprint_seeds);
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
  std::vector<PlannedRun> runs;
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
    const bool recal = c.kind == CandidateKind::kRecalibration;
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
    // The paired seeds: the same fingerprint on the beds of seeds 2..F (the manifest's
    // "seed_tables", in this order).
    for (int j = 2; j <= flags.fingerprint_seeds; ++j) {
      PlannedRun r = runs.back();
      r.name = fmt::format("fp_{}_seed{}", c.name, j);
      r.table = (dir / fmt::format("fp_{}_seed{}.csv", c.name, j)).string();
      r.seed = j;
      runs.push_back(r);
    }
  }
  const std::string tmpl =
      flags.command_template.empty() ? m.command_template : flags.command_template;
  std::vector<std::vector<std::string>> rows;
  std::string script =
      "#!/bin/sh\n# Written by soilbin-diagnose plan: the DEM runs of a diagnosis.\n"
      "# The confirmation run follows from 'soilbin-diagnose analyze' "
      "(next_runs.csv, effect_override.json).\nset -e\n";
  for (auto& r : runs) {
    r.command = tmpl.empty() ? "" : ExpandTemplate(tmpl, r);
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
  ExecuteOptions eo = flags.execution;
  eo.progress = GetVerbosity() != Verbosity::kQuiet;
  SOILBIN_ASSIGN_OR_RETURN(const ExecuteSummary done, ExecutePlan(runs, eo));
  LogInfo("{}", done.ToString());
  if (!done.failed.empty()) {
    return DataError(fmt::format("{} of {} DEM runs failed", done.failed.size(), runs.size()));
  }
  return Status::Ok();
}

Status RunAnalyze(const AnalyzeFlags& flags, const ArchiveExperiment& archive_experiment,
                  std::ostream& out) {
  SOILBIN_ASSIGN_OR_RETURN(Manifest m, ReadManifest(flags.manifest));
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable experiment,
                           LoadExperiment(flags.experiment, m, archive_experiment));
  DiagnosisOptions options;
  SOILBIN_ASSIGN_OR_RETURN(options.prior, ThetaPriorFromString(flags.prior));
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
  SOILBIN_ASSIGN_OR_RETURN(Dataset loaded, LoadDataset(m, experiment, SplitList(flags.candidates)));
  for (const auto& n : loaded.notes) LogWarning("{}", n);
  if (flags.average_seeds && loaded.baseline_seeds.empty())
    return InvalidArgumentError("--average-seeds needs extra baseline seeds ('baseline_seeds')");
  const Dataset ds = flags.average_seeds ? AverageBaselineSeeds(loaded) : std::move(loaded);
  // The runs this diagnosis stands on.
  int screen = 0;
  for (const auto& c : ds.candidates) {
    int covered = 0;
    for (int i = 0; i < ds.num_conditions(); ++i) covered += std::isfinite(c.simulated[0][i]);
    if (covered < ds.num_conditions()) screen = std::max(screen, covered);
  }
  SOILBIN_ASSIGN_OR_RETURN(Diagnosis d, Diagnose(ds, options));
  // After a screening pass only the leading candidates are completed (next_runs.csv).
  const RunBudget budget =
      ComputeRunBudget(ds.num_conditions(), static_cast<int>(ds.baseline_seeds.size()),
                       static_cast<int>(ds.candidates.size()), screen,
                       screen > 0 ? static_cast<int>(d.leading.size()) : -1,
                       ds.candidates.empty() ? 1 : ds.candidates.front().fingerprint_seeds);
  std::cerr << budget.ToText();
  WriteOptions wo;
  wo.out_dir = flags.out_dir;
  wo.generator = VersionString();
  wo.baseline_scenario = m.baseline_scenario;
  wo.html = !flags.no_report;
  wo.experiment = &experiment;
  wo.inputs = {m.path, m.baseline};
  if (!m.experiment.empty()) wo.inputs.push_back(m.experiment);
  for (const auto& s : m.baseline_seeds) wo.inputs.push_back(s);
  for (const auto& c : m.candidates) {
    if (!c.table.empty()) wo.inputs.push_back(c.table);
    for (const auto& t : c.seed_tables) wo.inputs.push_back(t);
  }
  if (m.confirmation) wo.inputs.push_back(m.confirmation->table);
  if (!m.baseline_scenario.empty()) wo.inputs.push_back(m.path.parent_path() / m.baseline_scenario);
  SOILBIN_ASSIGN_OR_RETURN(WriteSummary written, WriteDiagnosis(ds, d, budget, wo));
  LogInfo("wrote {} files to {}{}", written.files.size(), flags.out_dir,
          written.html.empty() ? "" : "; report: " + written.html.string());
  out << "verdict: " << ToString(d.verdict) << "\n" << d.summary << "\n";
  return Status::Ok();
}

namespace {

Result<std::vector<int>> ParseIntList(const std::string& text, const char* flag) {
  std::vector<int> out;
  for (const auto& item : SplitList(text)) {
    const std::optional<double> v = ParseDouble(Trim(item));
    if (!v || *v != std::floor(*v) || std::abs(*v) > 1e6)
      return InvalidArgumentError(
          fmt::format("{}: expected a comma-separated list of integers, found '{}'", flag, item));
    out.push_back(static_cast<int>(*v));
  }
  if (out.empty()) return InvalidArgumentError(fmt::format("{} is empty", flag));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

Status RunSize(const SizeFlags& flags, const ArchiveExperiment& archive_experiment,
               std::ostream& out) {
  SizingOptions o;
  SOILBIN_ASSIGN_OR_RETURN(o.seeds, ParseIntList(flags.seeds, "--seeds"));
  SOILBIN_ASSIGN_OR_RETURN(o.fingerprint_seeds,
                           ParseIntList(flags.fingerprint_seeds, "--fingerprint-seeds"));
  o.diagnosis.gate_alpha = flags.gate_alpha;
  o.diagnosis.detect_power = flags.power;
  o.diagnosis.uncertainty.reference_is_dem = flags.reference_is_dem;
  o.diagnosis.uncertainty.shared_offset = !flags.no_shared_offset;
  o.diagnosis.uncertainty.preparation_cv = flags.preparation_cv;
  o.diagnosis.uncertainty.pool_cv = !flags.no_pool_cv;
  o.target_change_percent = flags.target_change_percent;
  o.target_output = flags.target_output;
  o.target_theta = flags.target_theta;
  o.lab_replicates = flags.lab_replicates;
  o.seconds_per_condition = flags.seconds_per_condition;
  o.min_fingerprint_snr = flags.min_fingerprint_snr;
  o.candidates = SplitList(flags.candidates);
  SOILBIN_ASSIGN_OR_RETURN(Manifest m, ReadManifest(flags.manifest));
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable experiment,
                           LoadExperiment(flags.experiment, m, archive_experiment));
  SOILBIN_ASSIGN_OR_RETURN(Dataset pilot, LoadDataset(m, experiment));
  for (const auto& n : pilot.notes) LogWarning("{}", n);
  std::string error;
  if (!o.IsValid(pilot, &error)) return InvalidArgumentError(error);
  SOILBIN_ASSIGN_OR_RETURN(const Sizing s, SizeDiagnosis(pilot, o));
  SOILBIN_RETURN_IF_ERROR(WriteSizing(pilot, s, flags.out_dir));
  out << FormatSizingText(pilot, s);
  LogInfo("wrote {} (sizing.csv, sizing.md)", flags.out_dir);
  if (!flags.write_plan || s.chosen_seeds < 0) return Status::Ok();
  PlanFlags plan;
  plan.manifest = flags.manifest;
  plan.experiment = flags.experiment;
  plan.out_dir = (fs::path(flags.out_dir) / "plan").string();
  plan.command_template = flags.command_template;
  plan.seeds = s.chosen_seeds;
  plan.fingerprint_seeds = s.chosen_fingerprint_seeds;
  plan.candidates = flags.candidates;  // The candidates sized, as the budget counted them.
  return RunPlan(plan, archive_experiment);
}

}  // namespace soilbin::diagnose
