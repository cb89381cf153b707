// Joins a table of measured conditions with a table of simulated conditions and computes the
// validation metrics (stats/metrics.h) for each response.
//
// Table conventions (documented in docs/soilbin-validate.md, schemas in data_schema/):
//  - Both tables carry the factor columns named in ValidationSpec::factors (e.g. speed_mm_s,
//    depth_mm). A condition is the tuple of its factor values; values that parse as numbers are
//    compared numerically (350 matches 350.0), others as trimmed text.
//  - The experiment table has, for each response R, the column R_mean (required), and optionally
//    R_sd (replicate SD, n − 1) and R_n (replicate count).
//  - The simulation table has, for each response R, the column R or R_mean, and optionally R_sd
//    and R_n (the model's run-to-run scatter over R_n runs with other seeds).
//  - A condition that is on one side only is reported in ValidationReport::unmatched with its
//    file and line, never dropped silently. A condition that appears twice on one side is an
//    error naming both lines. A non-numeric response cell is an error naming the file, line and
//    column.
//  - An empty response cell (a mean that was not measured, a run that found no value, e.g. no
//    rupture) is not an error: that condition is left out of that response's comparison and
//    metrics, and listed in ResponseValidation::missing with the table, file and line that lack
//    it, never dropped silently. A response left with no condition at all is an error, unless
//    ValidationSpec::allow_unscored_response (then it has no metrics, `scored` false).
#ifndef SOILBIN_VALIDATION_VALIDATION_TABLE_H_
#define SOILBIN_VALIDATION_VALIDATION_TABLE_H_

#include <optional>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/io/table_schema.h"
#include "soilbin/stats/metrics.h"

namespace soilbin::validation {

struct ValidationSpec {
  std::vector<std::string> factors;    // Declared, never guessed from names.
  std::vector<std::string> responses;  // Base names, e.g. "draft_N", "rupture_mm2".
  stats::ReDenominator denominator = stats::ReDenominator::kMeasured;
  // Numeric factor values closer than this (relative to the larger magnitude) are equal.
  double factor_tolerance = 1e-9;
  // Keep the experiment table's row order instead of sorting by the factors.
  bool keep_order = false;
  std::string measured_label = "Experiment";
  std::string simulated_label = "DEM";
  // Keep a response whose every shared condition is empty on a side (e.g. a run that found no
  // rupture wherever the lab measured one) as unscored: no metrics, every condition in
  // `missing`. For a caller that takes the cells it has, cell by cell (the diagnosis aligning a
  // fingerprint's table); a validation table wants the error.
  bool allow_unscored_response = false;

  bool IsValid(std::string* error) const;
};

struct MatchedCondition {
  std::vector<std::string> factor_values;  // As written in the experiment table.
  int experiment_line = 0;
  int simulation_line = 0;
  // Position in the report's condition order, common to every response (a response's
  // conditions are a subsequence of it when some of its cells are missing).
  int order = 0;
  stats::PairedValue pair;
};

// A condition both tables have, with an empty cell for one response on one side (or both).
struct MissingValue {
  enum class Table { kExperiment, kSimulation, kBoth };
  Table table = Table::kExperiment;  // Which table's cell is empty.
  std::vector<std::string> factor_values;
  int experiment_line = 0;
  int simulation_line = 0;
  int order = 0;  // As MatchedCondition::order.
};
const char* ToString(MissingValue::Table table);  // "experiment", "simulation", "both"

struct UnmatchedCondition {
  enum class Side { kExperimentOnly, kSimulationOnly };
  Side side = Side::kExperimentOnly;
  std::string source;
  int line = 0;
  std::vector<std::string> factor_values;
};
const char* ToString(UnmatchedCondition::Side side);

struct ResponseValidation {
  std::string response;  // Base name.
  std::string title;     // From the experiment schema's R_mean title, else the base name.
  std::string unit;      // From the schema's unit, else the suffix of the base name.
  std::vector<MatchedCondition> conditions;  // The compared conditions, in report order.
  std::vector<MissingValue> missing;         // Conditions without a value on a side.
  stats::ValidationMetrics metrics;          // Over `conditions` only.
  bool scored = true;  // False: no condition compared (allow_unscored_response); no metrics.
};

struct ValidationReport {
  ValidationSpec spec;
  std::vector<std::string> factor_titles;  // From the schema, else the column names.
  std::string experiment_source;
  std::string simulation_source;
  std::vector<ResponseValidation> responses;
  std::vector<UnmatchedCondition> unmatched;
};

// `experiment_schema` may be null; when given, titles and units are taken from it.
Result<ValidationReport> BuildValidationReport(const io::CsvTable& experiment,
                                               const io::CsvTable& simulation,
                                               const ValidationSpec& spec,
                                               const io::TableSchema* experiment_schema = nullptr);

}  // namespace soilbin::validation

#endif  // SOILBIN_VALIDATION_VALIDATION_TABLE_H_
