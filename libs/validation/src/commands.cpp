#include "soilbin/validation/commands.h"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <optional>

#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
#include "soilbin/core/version.h"
#include "soilbin/io/table_schema.h"
#include "soilbin/validation/validation_html.h"

namespace soilbin::validation {
namespace {

namespace fs = std::filesystem;

// Checks `table` against the Table Schema at `schema_path` (none where empty); keeps the schema
// in `schema` where not null (its titles and units go into the report).
Status CheckSchema(const io::CsvTable& table, const std::string& schema_path,
                   std::optional<io::TableSchema>* schema) {
  if (schema_path.empty()) return Status::Ok();
  SOILBIN_ASSIGN_OR_RETURN(io::TableSchema s, io::ReadTableSchema(schema_path));
  SOILBIN_RETURN_IF_ERROR(io::ValidateTable(table, s));
  if (schema) *schema = std::move(s);
  return Status::Ok();
}

}  // namespace

Result<std::vector<TableFormat>> TableFormatsFromList(const std::string& list) {
  std::vector<TableFormat> formats;
  for (const auto& f : SplitList(list)) {
    SOILBIN_ASSIGN_OR_RETURN(auto format, TableFormatFromString(f));
    formats.push_back(format);
  }
  return formats;
}

Status RunValidate(const ValidateFlags& flags, const ExperimentLoader& load_archive) {
  const ValidationSpec& spec = flags.spec;
  std::string error;
  if (!spec.IsValid(&error)) return InvalidArgumentError(error);
  if (flags.decimals < 0 || flags.decimals > 10)
    return InvalidArgumentError("--decimals must be between 0 and 10");

  std::optional<io::TableSchema> experiment_schema;
  io::CsvTable experiment;
  if (flags.experiment.empty() == flags.experiment_archive.empty())
    return InvalidArgumentError("give exactly one of --experiment and --experiment-archive");
  if (!flags.experiment.empty()) {
    SOILBIN_ASSIGN_OR_RETURN(experiment, io::ReadCsvFile(flags.experiment));
  } else {
    if (!load_archive) return InvalidArgumentError("--experiment-archive is not available here");
    SOILBIN_ASSIGN_OR_RETURN(experiment, load_archive(spec.responses));
  }
  SOILBIN_RETURN_IF_ERROR(CheckSchema(experiment, flags.experiment_schema, &experiment_schema));
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable simulation, io::ReadCsvFile(flags.simulation));
  SOILBIN_RETURN_IF_ERROR(CheckSchema(simulation, flags.simulation_schema, nullptr));
  SOILBIN_ASSIGN_OR_RETURN(
      ValidationReport report,
      BuildValidationReport(experiment, simulation, spec,
                            experiment_schema ? &*experiment_schema : nullptr));

  for (const auto& u : report.unmatched)
    LogWarning("unmatched condition ({}) at {}:{}: {}", ToString(u.side), u.source, u.line,
               fmt::join(u.factor_values, ", "));

  std::size_t missing = 0;
  for (const auto& rv : report.responses)
    for (const auto& m : rv.missing) {
      LogWarning("{}: empty cell in the {} table at {}:{} / {}:{} ({}); not compared", rv.response,
                 ToString(m.table), report.experiment_source, m.experiment_line,
                 report.simulation_source, m.simulation_line, fmt::join(m.factor_values, ", "));
      ++missing;
    }

  FormatOptions options;
  options.value_decimals = flags.decimals;
  options.generator = VersionString();
  const fs::path dir(flags.out_dir);
  for (auto format : flags.formats) {
    const fs::path path = dir / (flags.prefix + "." + ToString(format));
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(path, Format(report, format, options)));
    LogInfo("wrote {}", path.string());
    if (format == TableFormat::kCsv) {
      const fs::path summary = dir / (flags.prefix + "_summary.csv");
      SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(summary, FormatSummaryCsv(report)));
      LogInfo("wrote {}", summary.string());
    }
  }
  if (flags.report) {
    HtmlReportOptions html;
    html.out_dir = dir;
    html.prefix = flags.prefix;
    html.format = options;
    SOILBIN_ASSIGN_OR_RETURN(auto written, WriteValidationHtml(report, html));
    LogInfo("wrote {} ({} figure files)", written.html.string(), written.figures.size());
  }
  for (const auto& rv : report.responses)
    LogInfo("{}: n = {}, AARE = {:.2f} %, RMSE = {:.3g} {}, R² = {} ({} denominator)", rv.response,
            rv.metrics.n, rv.metrics.aare_pct, rv.metrics.rmse, rv.unit,
            rv.metrics.r_squared ? fmt::format("{:.3f}", *rv.metrics.r_squared) : "undefined",
            stats::ToString(spec.denominator));
  if (flags.print) std::cout << FormatMarkdown(report, options);
  if (flags.require_all_matched && !report.unmatched.empty())
    return DataError(fmt::format("{} condition(s) are on one side only (--require-all-matched)",
                                 report.unmatched.size()));
  if (flags.require_all_matched && missing > 0)
    return DataError(
        fmt::format("{} response cell(s) are empty on one side (--require-all-matched)", missing));
  return Status::Ok();
}

}  // namespace soilbin::validation
