// soilbin-validate as a library call: its typed flags (registered by apps/soilbin-validate through
// libs/cli) in, the validation table files out (PREFIX.md, .csv, _summary.csv, .tex, .json, and
// with `report` PREFIX.html and figures/), the Status the tool turns into its exit code
// (InvalidArgument: a usage error, exit 2). Every flag is documented in docs/soilbin-validate.md.
#ifndef SOILBIN_VALIDATION_COMMANDS_H_
#define SOILBIN_VALIDATION_COMMANDS_H_

#include <functional>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/validation/report_format.h"
#include "soilbin/validation/validation_table.h"

namespace soilbin::validation {

inline constexpr char kValidateTool[] = "soilbin-validate";

struct ValidateFlags {
  // The experiment side: exactly one of a CSV table and an archive, which `load_archive` reads
  // (validation does not depend on libs/archive; the tool passes archive::LoadExperimentTable).
  std::string experiment;
  std::string experiment_archive;
  std::string simulation;         // CSV.
  std::string experiment_schema;  // Frictionless Table Schemas; empty: none.
  std::string simulation_schema;
  ValidationSpec spec;  // Factors, responses, RE denominator, tolerance, order, labels.
  std::string out_dir = "validation";
  std::string prefix = "validation";
  std::vector<TableFormat> formats = {TableFormat::kMarkdown, TableFormat::kCsv,
                                      TableFormat::kLatex, TableFormat::kJson};
  int decimals = 1;  // Measured and simulated values in Markdown and LaTeX, 0 to 10.
  bool require_all_matched = false;  // DataError when a condition or cell is on one side only.
  bool print = false;                // Also the Markdown table on stdout.
  bool report = false;               // Also PREFIX.html with its figures (needs gnuplot).
};

// Reads the experiment side from `flags.experiment_archive` for these responses.
using ExperimentLoader =
    std::function<Result<io::CsvTable>(const std::vector<std::string>& responses)>;

// "md,csv" -> {kMarkdown, kCsv}; InvalidArgument naming a format that is not md, csv, tex, json.
Result<std::vector<TableFormat>> TableFormatsFromList(const std::string& list);

// Loads both sides (schemas checked where given), builds the validation report, warns about
// unmatched conditions and empty cells, writes the files and logs the metrics per response.
Status RunValidate(const ValidateFlags& flags, const ExperimentLoader& load_archive);

}  // namespace soilbin::validation

#endif  // SOILBIN_VALIDATION_COMMANDS_H_
