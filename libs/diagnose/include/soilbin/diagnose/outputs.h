// What a diagnosis writes: machine-readable tables (residuals.csv, candidates.csv, loo.csv,
// diagnosis.json), the tables a sweep or soilbin-validate can use next (predicted_simulation.csv,
// effect_override.json, next_runs.csv), the before/after validation tables, and one
// self-contained HTML report with its figures (figures/diagnose_*.svg, gnuplot ones also .png).
//
// The effect override (data_schema/diagnose_effect_override.schema.json) is the hand-over to the
// DEM: the baseline scenario is never modified; the override names the effect, the contact pair,
// the parameter and its value, and the sweep applies it on top of the baseline scenario.
#ifndef SOILBIN_DIAGNOSE_OUTPUTS_H_
#define SOILBIN_DIAGNOSE_OUTPUTS_H_

#include <filesystem>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/diagnose/dataset.h"
#include "soilbin/diagnose/diagnosis.h"
#include "soilbin/diagnose/plan.h"
#include "soilbin/io/csv_table.h"

namespace soilbin::diagnose {

// One stage of "watch the error fall": a simulation grid and its metrics per output.
struct StageMetrics {
  std::string stage;  // "baseline", "predicted", "confirmed".
  Grid simulated;
  std::vector<double> aare_pct, rmse, r_squared, chi2;  // Per output (R² NaN if undefined).
  std::vector<int> beyond_2se;
  double chi2_total = 0.0;
};

// Baseline, predicted with the chosen effect at θ̂ (when there is one) and the confirmation run
// (when given), with AARE, RMSE, R² (stats/metrics.h) and χ² in the diagnosis's uncertainties.
Result<std::vector<StageMetrics>> ComputeStages(const Dataset& dataset, const Diagnosis& diagnosis);

std::string FormatResidualsCsv(const Dataset& dataset, const Diagnosis& diagnosis,
                               const std::vector<StageMetrics>& stages);
std::string FormatCandidatesCsv(const Dataset& dataset, const Diagnosis& diagnosis);
std::string FormatLooCsv(const Dataset& dataset, const Diagnosis& diagnosis);
std::string FormatStagesCsv(const Dataset& dataset, const std::vector<StageMetrics>& stages);
// A simulation table (factor columns + one column per output) that soilbin-validate reads.
std::string FormatSimulationCsv(const Dataset& dataset, const Grid& grid,
                                const std::string& comment);
std::string FormatDiagnosisJson(const Dataset& dataset, const Diagnosis& diagnosis,
                                const std::vector<StageMetrics>& stages, const RunBudget& budget,
                                const std::string& generator);
// The effect override for the chosen candidate (the corrected strength after a disagreeing
// confirmation); empty when the verdict names no effect or after a screening pass.
std::string FormatEffectOverrideJson(const Dataset& dataset, const Diagnosis& diagnosis,
                                     const std::string& baseline_scenario,
                                     const std::string& generator);
// What to run next: the screening completion, or the rerun at the corrected strength.
std::string FormatNextRunsCsv(const Dataset& dataset, const Diagnosis& diagnosis);

struct WriteOptions {
  std::filesystem::path out_dir = "diagnosis";
  std::string generator;          // Provenance, e.g. VersionString().
  std::string baseline_scenario;  // Recorded in the override (never written to).
  bool html = true;               // The report and its figures (needs gnuplot).
  // The experiment table as read: with it the article-layout validation tables before/after
  // are written (validation_before.md/.csv, validation_after.md/.csv).
  const io::CsvTable* experiment = nullptr;
  std::vector<std::filesystem::path> inputs;  // Refused as outputs: inputs are never modified.
};

struct WriteSummary {
  std::vector<std::filesystem::path> files;
  std::filesystem::path html;
};

Result<WriteSummary> WriteDiagnosis(const Dataset& dataset, const Diagnosis& diagnosis,
                                    const RunBudget& budget, const WriteOptions& options);

}  // namespace soilbin::diagnose

#endif  // SOILBIN_DIAGNOSE_OUTPUTS_H_
