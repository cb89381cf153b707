// soilbin-validate: compares a simulation table with an experiment table, condition by condition,
// and writes the validation table (Markdown, CSV, LaTeX, JSON) in the article's layout.
// The flags; the command is libs/validation (commands.h), the experiment side from the lab
// archive libs/archive (commands.h). Every flag is documented in docs/soilbin-validate.md.
#include <boost/program_options.hpp>
#include <string>
#include <vector>

#include "soilbin/archive/commands.h"
#include "soilbin/cli/cli.h"
#include "soilbin/core/strings.h"
#include "soilbin/stats/metrics.h"
#include "soilbin/validation/commands.h"

int main(int argc, char** argv) {
  namespace po = boost::program_options;
  namespace val = soilbin::validation;
  using soilbin::Status;
  val::ValidateFlags f;
  soilbin::archive::FilterFlags filter;  // --archive-*: the sessions of --experiment-archive.
  std::string sessions, factors, responses, denominator = "measured", formats = "md,csv,tex,json";
  po::options_description desc(
      "Usage: soilbin-validate --experiment FILE|--experiment-archive DB --simulation FILE "
      "--factors A,B --responses R1,R2 "
      "[options]\n\nCompares simulated with measured conditions and writes the validation table "
      "(RE per condition; AARE, RMSE, R² per response).\n\nOptions");
  // clang-format off
  desc.add_options()
      ("experiment", po::value(&f.experiment),
       "experiment table (CSV): factor columns and, per response R, R_mean [R_sd] [R_n]")
      ("experiment-archive", po::value(&f.experiment_archive),
       "take the experiment side from this soilbin-archive database instead (conditions of the "
       "selected sessions, pooled over sessions)")
      ("archive-session", po::value(&sessions),
       "with --experiment-archive: comma-separated session ids (default: all)")
      ("archive-soil", po::value(&filter.soil), "with --experiment-archive: soil name")
      ("archive-tool", po::value(&filter.tool), "with --experiment-archive: tool id")
      ("archive-from", po::value(&filter.date_from),
       "with --experiment-archive: sessions on or after this date (YYYY-MM-DD)")
      ("archive-to", po::value(&filter.date_to),
       "with --experiment-archive: sessions on or before this date (YYYY-MM-DD)")
      ("simulation", po::value(&f.simulation)->required(),
       "simulation table (CSV): factor columns and, per response R, R or R_mean [R_sd] [R_n]")
      ("factors", po::value(&factors)->required(),
       "comma-separated factor columns that identify a condition, e.g. speed_mm_s,depth_mm")
      ("responses", po::value(&responses)->required(),
       "comma-separated response base names, e.g. draft_N,rupture_mm2")
      ("denominator", po::value(&denominator)->default_value(denominator),
       "RE denominator: 'measured' (Eq. 2) or 'simulated' (the article's published RE columns)")
      ("experiment-schema", po::value(&f.experiment_schema),
       "Frictionless Table Schema (JSON) the experiment table must satisfy; gives titles and units")
      ("simulation-schema", po::value(&f.simulation_schema),
       "Frictionless Table Schema (JSON) the simulation table must satisfy")
      ("out-dir,o", po::value(&f.out_dir)->default_value(f.out_dir), "output directory")
      ("prefix", po::value(&f.prefix)->default_value(f.prefix), "output file name stem")
      ("formats", po::value(&formats)->default_value(formats),
       "comma-separated output formats: md, csv, tex, json")
      ("measured-label", po::value(&f.spec.measured_label)->default_value(f.spec.measured_label),
       "name of the measured side in the tables")
      ("simulated-label", po::value(&f.spec.simulated_label)->default_value(f.spec.simulated_label),
       "name of the simulated side in the tables")
      ("decimals", po::value(&f.decimals)->default_value(f.decimals),
       "decimals of measured and simulated values in Markdown and LaTeX")
      ("factor-tolerance", po::value(&f.spec.factor_tolerance)->default_value(f.spec.factor_tolerance),
       "relative tolerance for matching numeric factor levels")
      ("keep-order", po::bool_switch(&f.spec.keep_order),
       "keep the experiment table's row order (default: sort by the factors)")
      ("require-all-matched", po::bool_switch(&f.require_all_matched),
       "fail (exit 1) if a condition is on one side only")
      ("print", po::bool_switch(&f.print), "also print the Markdown table on stdout")
      ("report", po::bool_switch(&f.report),
       "also write PREFIX.html: tables, parity plot and residuals against each factor "
       "(figures also as PNG/SVG in OUT_DIR/figures/; needs gnuplot)")
      ;
  // clang-format on
  const auto load_archive = [&](const std::vector<std::string>& names) {
    if (!sessions.empty()) filter.sessions = {sessions};
    return soilbin::archive::LoadExperimentTable(f.experiment_archive, filter, names);
  };
  return soilbin::cli::ParseAndRun(val::kValidateTool, argc, argv, desc, nullptr, [&]() -> Status {
    // The --archive-* filters select sessions of the archive; with a CSV experiment they would be
    // ignored without a word, so they are a usage error there.
    if (f.experiment_archive.empty() &&
        (!sessions.empty() || !filter.soil.empty() || !filter.tool.empty() ||
         !filter.date_from.empty() || !filter.date_to.empty()))
      return soilbin::InvalidArgumentError("the --archive-* filters need --experiment-archive");
    f.spec.factors = soilbin::SplitList(factors);
    f.spec.responses = soilbin::SplitList(responses);
    SOILBIN_ASSIGN_OR_RETURN(f.spec.denominator,
                             soilbin::stats::ReDenominatorFromString(denominator));
    SOILBIN_ASSIGN_OR_RETURN(f.formats, val::TableFormatsFromList(formats));
    return val::RunValidate(f, load_archive);
  });
}
