// soilbin-validate: compares a simulation table with an experiment table, condition by condition,
// and writes the validation table (Markdown, CSV, LaTeX, JSON) in the article's layout.
// Every flag is documented in docs/soilbin-validate.md.
#include <boost/program_options.hpp>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "soilbin/archive/archive.h"
#include "soilbin/cli/cli.h"
#include "soilbin/core/cli.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
#include "soilbin/core/version.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/io/table_schema.h"
#include "soilbin/validation/report_format.h"
#include "soilbin/validation/validation_html.h"
#include "soilbin/validation/validation_table.h"

namespace fs = std::filesystem;

namespace soilbin {
namespace {

constexpr char kTool[] = "soilbin-validate";

struct Flags {
  std::string experiment;
  std::string experiment_archive;
  std::string archive_sessions;
  std::string archive_soil;
  std::string archive_tool;
  std::string archive_from;
  std::string archive_to;
  std::string simulation;
  std::string experiment_schema;
  std::string simulation_schema;
  std::string factors;
  std::string responses;
  std::string denominator = "measured";
  std::string out_dir = "validation";
  std::string prefix = "validation";
  std::string formats = "md,csv,tex,json";
  std::string measured_label = "Experiment";
  std::string simulated_label = "DEM";
  double factor_tolerance = 1e-9;
  int decimals = 1;
  bool keep_order = false;
  bool require_all_matched = false;
  bool print = false;
  bool report = false;
};

Result<io::CsvTable> LoadTable(const std::string& path, const std::string& schema_path,
                               std::optional<io::TableSchema>* schema) {
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable table, io::ReadCsvFile(path));
  if (!schema_path.empty()) {
    SOILBIN_ASSIGN_OR_RETURN(io::TableSchema s, io::ReadTableSchema(schema_path));
    SOILBIN_RETURN_IF_ERROR(io::ValidateTable(table, s));
    if (schema) *schema = std::move(s);
  }
  return table;
}

// The experiment side from the lab archive: the conditions of the selected sessions, pooled
// where several sessions share a condition (archive/archive.h), in the experiment layout.
Result<io::CsvTable> LoadFromArchive(const Flags& flags,
                                     const std::vector<std::string>& responses) {
  SOILBIN_ASSIGN_OR_RETURN(
      archive::Archive db,
      archive::Archive::Open(flags.experiment_archive, archive::Archive::Mode::kReadOnly));
  archive::ExportOptions options;
  options.filter.session_ids = SplitList(flags.archive_sessions);
  options.filter.soil = flags.archive_soil;
  options.filter.tool = flags.archive_tool;
  options.filter.date_from = flags.archive_from;
  options.filter.date_to = flags.archive_to;
  options.responses = responses;
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  SOILBIN_ASSIGN_OR_RETURN(archive::ConditionTable table, db.ExportConditions(options));
  const std::string csv = archive::FormatConditionTableCsv(table, "");
  LogInfo("experiment side: {} condition(s) from {}", table.rows.size(), flags.experiment_archive);
  return io::ParseCsv(csv, flags.experiment_archive + " (archive export)");
}

Status Run(const Flags& flags) {
  validation::ValidationSpec spec;
  spec.factors = SplitList(flags.factors);
  spec.responses = SplitList(flags.responses);
  SOILBIN_ASSIGN_OR_RETURN(spec.denominator, stats::ReDenominatorFromString(flags.denominator));
  spec.factor_tolerance = flags.factor_tolerance;
  spec.keep_order = flags.keep_order;
  spec.measured_label = flags.measured_label;
  spec.simulated_label = flags.simulated_label;
  std::string error;
  if (!spec.IsValid(&error)) return InvalidArgumentError(error);
  std::vector<validation::TableFormat> formats;
  for (const auto& f : SplitList(flags.formats)) {
    SOILBIN_ASSIGN_OR_RETURN(auto format, validation::TableFormatFromString(f));
    formats.push_back(format);
  }
  if (flags.decimals < 0 || flags.decimals > 10)
    return InvalidArgumentError("--decimals must be between 0 and 10");

  std::optional<io::TableSchema> experiment_schema;
  io::CsvTable experiment;
  if (flags.experiment.empty() == flags.experiment_archive.empty())
    return InvalidArgumentError("give exactly one of --experiment and --experiment-archive");
  if (!flags.experiment.empty()) {
    SOILBIN_ASSIGN_OR_RETURN(
        experiment, LoadTable(flags.experiment, flags.experiment_schema, &experiment_schema));
  } else {
    SOILBIN_ASSIGN_OR_RETURN(experiment, LoadFromArchive(flags, spec.responses));
    if (!flags.experiment_schema.empty()) {
      SOILBIN_ASSIGN_OR_RETURN(io::TableSchema s, io::ReadTableSchema(flags.experiment_schema));
      SOILBIN_RETURN_IF_ERROR(io::ValidateTable(experiment, s));
      experiment_schema = std::move(s);
    }
  }
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable simulation,
                           LoadTable(flags.simulation, flags.simulation_schema, nullptr));
  SOILBIN_ASSIGN_OR_RETURN(
      validation::ValidationReport report,
      validation::BuildValidationReport(experiment, simulation, spec,
                                        experiment_schema ? &*experiment_schema : nullptr));

  for (const auto& u : report.unmatched)
    LogWarning("unmatched condition ({}) at {}:{}: {}", validation::ToString(u.side), u.source,
               u.line, fmt::join(u.factor_values, ", "));

  std::size_t missing = 0;
  for (const auto& rv : report.responses)
    for (const auto& m : rv.missing) {
      LogWarning("{}: empty cell in the {} table at {}:{} / {}:{} ({}); not compared", rv.response,
                 validation::ToString(m.table), report.experiment_source, m.experiment_line,
                 report.simulation_source, m.simulation_line, fmt::join(m.factor_values, ", "));
      ++missing;
    }

  validation::FormatOptions options;
  options.value_decimals = flags.decimals;
  options.generator = VersionString();
  const fs::path dir(flags.out_dir);
  for (auto format : formats) {
    const fs::path path = dir / (flags.prefix + "." + validation::ToString(format));
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(path, validation::Format(report, format, options)));
    LogInfo("wrote {}", path.string());
    if (format == validation::TableFormat::kCsv) {
      const fs::path summary = dir / (flags.prefix + "_summary.csv");
      SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(summary, validation::FormatSummaryCsv(report)));
      LogInfo("wrote {}", summary.string());
    }
  }
  if (flags.report) {
    validation::HtmlReportOptions html;
    html.out_dir = dir;
    html.prefix = flags.prefix;
    html.format = options;
    SOILBIN_ASSIGN_OR_RETURN(auto written, validation::WriteValidationHtml(report, html));
    LogInfo("wrote {} ({} figure files)", written.html.string(), written.figures.size());
  }
  for (const auto& rv : report.responses)
    LogInfo("{}: n = {}, AARE = {:.2f} %, RMSE = {:.3g} {}, R² = {} ({} denominator)", rv.response,
            rv.metrics.n, rv.metrics.aare_pct, rv.metrics.rmse, rv.unit,
            rv.metrics.r_squared ? fmt::format("{:.3f}", *rv.metrics.r_squared) : "undefined",
            stats::ToString(spec.denominator));
  if (flags.print) std::cout << validation::FormatMarkdown(report, options);
  if (flags.require_all_matched && !report.unmatched.empty())
    return DataError(fmt::format("{} condition(s) are on one side only (--require-all-matched)",
                                 report.unmatched.size()));
  if (flags.require_all_matched && missing > 0)
    return DataError(
        fmt::format("{} response cell(s) are empty on one side (--require-all-matched)", missing));
  return Status::Ok();
}

}  // namespace
}  // namespace soilbin

int main(int argc, char** argv) {
  namespace po = boost::program_options;
  soilbin::Flags flags;
  po::options_description desc(
      "Usage: soilbin-validate --experiment FILE|--experiment-archive DB --simulation FILE "
      "--factors A,B --responses R1,R2 "
      "[options]\n\nCompares simulated with measured conditions and writes the validation table "
      "(RE per condition; AARE, RMSE, R² per response).\n\nOptions");
  // clang-format off
  desc.add_options()
      ("experiment", po::value(&flags.experiment),
       "experiment table (CSV): factor columns and, per response R, R_mean [R_sd] [R_n]")
      ("experiment-archive", po::value(&flags.experiment_archive),
       "take the experiment side from this soilbin-archive database instead (conditions of the "
       "selected sessions, pooled over sessions)")
      ("archive-session", po::value(&flags.archive_sessions),
       "with --experiment-archive: comma-separated session ids (default: all)")
      ("archive-soil", po::value(&flags.archive_soil), "with --experiment-archive: soil name")
      ("archive-tool", po::value(&flags.archive_tool), "with --experiment-archive: tool id")
      ("archive-from", po::value(&flags.archive_from),
       "with --experiment-archive: sessions on or after this date (YYYY-MM-DD)")
      ("archive-to", po::value(&flags.archive_to),
       "with --experiment-archive: sessions on or before this date (YYYY-MM-DD)")
      ("simulation", po::value(&flags.simulation)->required(),
       "simulation table (CSV): factor columns and, per response R, R or R_mean [R_sd] [R_n]")
      ("factors", po::value(&flags.factors)->required(),
       "comma-separated factor columns that identify a condition, e.g. speed_mm_s,depth_mm")
      ("responses", po::value(&flags.responses)->required(),
       "comma-separated response base names, e.g. draft_N,rupture_mm2")
      ("denominator", po::value(&flags.denominator)->default_value(flags.denominator),
       "RE denominator: 'measured' (Eq. 2) or 'simulated' (the article's published RE columns)")
      ("experiment-schema", po::value(&flags.experiment_schema),
       "Frictionless Table Schema (JSON) the experiment table must satisfy; gives titles and units")
      ("simulation-schema", po::value(&flags.simulation_schema),
       "Frictionless Table Schema (JSON) the simulation table must satisfy")
      ("out-dir,o", po::value(&flags.out_dir)->default_value(flags.out_dir), "output directory")
      ("prefix", po::value(&flags.prefix)->default_value(flags.prefix), "output file name stem")
      ("formats", po::value(&flags.formats)->default_value(flags.formats),
       "comma-separated output formats: md, csv, tex, json")
      ("measured-label", po::value(&flags.measured_label)->default_value(flags.measured_label),
       "name of the measured side in the tables")
      ("simulated-label", po::value(&flags.simulated_label)->default_value(flags.simulated_label),
       "name of the simulated side in the tables")
      ("decimals", po::value(&flags.decimals)->default_value(flags.decimals),
       "decimals of measured and simulated values in Markdown and LaTeX")
      ("factor-tolerance", po::value(&flags.factor_tolerance)->default_value(flags.factor_tolerance),
       "relative tolerance for matching numeric factor levels")
      ("keep-order", po::bool_switch(&flags.keep_order),
       "keep the experiment table's row order (default: sort by the factors)")
      ("require-all-matched", po::bool_switch(&flags.require_all_matched),
       "fail (exit 1) if a condition is on one side only")
      ("print", po::bool_switch(&flags.print), "also print the Markdown table on stdout")
      ("report", po::bool_switch(&flags.report),
       "also write PREFIX.html: tables, parity plot and residuals against each factor "
       "(figures also as PNG/SVG in OUT_DIR/figures/; needs gnuplot)")
      ;
  // clang-format on
  return soilbin::cli::ParseAndRun(soilbin::kTool, argc, argv, desc, nullptr,
                                   [&] { return soilbin::Run(flags); });
}
