// soilbin-draft: steady-state draft (and vertical and lateral force) from DEWESoft load-cell
// exports of soil-bin runs, per run and per condition, with a figure per run.
//
//   soilbin-draft --config channels.json --manifest manifest.csv --out results runs/
//   soilbin-draft --draft-channel "AI 1/Draft Fx" --speed-mm-s 400 --depth-mm 150 --out r run.csv
//   soilbin-draft dem-traces --list traces.csv --out simulation.csv
//
// The flags of both commands; the commands are libs/draft (commands.h). Every flag is documented
// in docs/soilbin-draft.md; the steady-state definition in docs/steady-state.md.
#include <boost/program_options.hpp>
#include <string>

#include "soilbin/cli/cli.h"
#include "soilbin/cli/optional_value.h"
#include "soilbin/draft/commands.h"

namespace po = boost::program_options;

namespace soilbin::draft {
namespace {

int Main(int argc, char** argv) {
  DraftFlags f;
  using cli::OptionalValue;
  po::options_description desc(
      "Usage: soilbin-draft [options] FILE_OR_FOLDER...\n"
      "       soilbin-draft dem-traces --list TRACES.csv --out SIMULATION.csv "
      "(see dem-traces --help)\n"
      "Steady-state draft, vertical and lateral force of soil-bin runs from DEWESoft\n"
      "text/CSV or MATLAB exports (docs/soilbin-draft.md).\n"
      "Exit codes: 0 all runs read, 1 some runs failed, 2 usage error.\n\nOptions");
  // clang-format off
  desc.add_options()
      ("input", po::value(&f.inputs)->composing(), "input export file or folder")
      ("out", po::value(&f.out_dir), "output folder (required): runs.csv, runs.json, "
                                     "conditions.csv, conditions.json, figures/")
      ("config", po::value(&f.config), "channel configuration JSON (roles, signs, units, analysis "
                                       "settings; data_schema/draft_channel_config.schema.json)")
      ("draft-channel", po::value(&f.channel_names[0]), "draft channel name, e.g. 'AI 1/Draft Fx'")
      ("vertical-channel", po::value(&f.channel_names[1]), "vertical force channel name")
      ("lateral-channel", po::value(&f.channel_names[2]), "lateral force channel name")
      ("draft-sign", po::value(&f.channel_signs[0]), "+1 or -1: sign making the draft positive")
      ("vertical-sign", po::value(&f.channel_signs[1]), "+1 or -1 for the vertical force")
      ("lateral-sign", po::value(&f.channel_signs[2]), "+1 or -1 for the lateral force")
      ("force-unit", po::value(&f.force_unit), "unit of every force channel when the export has "
                                               "none or a wrong one (.mat): N, kN, daN, mN, kgf, "
                                               "lbf")
      ("manifest", po::value(&f.manifest), "CSV with file, speed_mm_s, depth_mm[, replicate]")
      ("speed-mm-s", OptionalValue(&f.speed_mm_s), "travel speed of every run (mm/s) when no "
                                                   "manifest")
      ("depth-mm", OptionalValue(&f.depth_mm), "working depth of every run (mm) when no manifest")
      ("zero-file", po::value(&f.zero_file), "tare from this zero recording instead of a segment")
      ("tare-start-s", OptionalValue(&f.tare_start_s), "tare segment start after the first sample "
                                                       "(s, default 0)")
      ("tare-duration-s", OptionalValue(&f.tare_duration_s), "tare segment length (s, default "
                                                             "0.5)")
      ("expected-rate-hz", OptionalValue(&f.expected_rate_hz), "expected DAQ rate (default 100; "
                                                               "0: no check)")
      ("rate-hz", OptionalValue(&f.rate_hz), "common analysis rate (default 100)")
      ("tolerance", OptionalValue(&f.tolerance), "steady band, fraction (default 0.05 = +/-5 %)")
      ("running-window-s", OptionalValue(&f.running_window_s), "running-average window (s, "
                                                               "default 0.25)")
      ("min-duration-s", OptionalValue(&f.min_duration_s), "shortest steady window (s, default "
                                                           "0.5)")
      ("engage-fraction", OptionalValue(&f.engage_fraction), "window mean / peak running average "
                                                             "at least (default 0.5)")
      ("spike-threshold", OptionalValue(&f.spike_threshold), "spike rejection, robust SDs "
                                                             "(default 3.5; 0 off)")
      ("outlier-alpha", OptionalValue(&f.outlier_alpha), "replicate outlier test level (default "
                                                         "0.05)")
      ("delimiter", cli::ParsedValue(&f.delimiter, DelimiterFromString),
       "text delimiter: auto, comma, semicolon, tab")
      ("decimal", cli::ParsedValue(&f.decimal, DecimalFromString),
       "decimal separator: auto, point, comma")
      ("no-figures", po::bool_switch(&f.no_figures), "do not draw figures")
      ("figure-formats", cli::ParsedValue(&f.figure_formats, FigureFormatsFromList),
       "figure formats, comma-separated (png,svg)")
      ("keep-scripts", po::bool_switch(&f.keep_scripts), "keep each figure's gnuplot script");
  // clang-format on
  po::positional_options_description positional;
  positional.add("input", -1);
  return cli::ParseAndRun(kTool, argc, argv, desc, &positional, [&] { return RunDraft(f); });
}

// soilbin-draft dem-traces: DEM tool-force traces -> the simulation table of soilbin-validate.
int DemTracesMain(int argc, char** argv) {
  DemTracesFlags f;
  auto& steady = f.steady;
  po::options_description desc(
      "soilbin-draft dem-traces --list TRACES.csv --out SIMULATION.csv [options]\n"
      "Steady draft of every DEM tool-force trace in the list (EDEM, LIGGGHTS, plain CSV or the\n"
      "bundled core's geometry_forces.csv), found with the routine used for the lab logs, and\n"
      "per condition the mean, SD and n over the traces (docs/dem-result-formats.md).\nOptions");
  // clang-format off
  desc.add_options()
      ("list", po::value(&f.list)->required(),
       "trace list (CSV: factor columns, file, format, [timestep_s, step_origin, draft_column, "
       "draft_sign, geometry])")
      ("out", po::value(&f.out)->required(), "simulation table to write (CSV)")
      ("runs-out", po::value(&f.runs_out), "also write one row per trace (CSV)")
      ("factors", po::value(&f.factors)->default_value(f.factors), "factor columns of the list")
      ("rate-hz", po::value(&steady.rate_hz)->default_value(steady.rate_hz),
       "analysis rate of the steady-state routine (Hz)")
      ("tolerance", po::value(&steady.tolerance)->default_value(steady.tolerance),
       "steady band half-width, fraction of the running average")
      ("running-window-s",
       po::value(&steady.running_window_s)->default_value(steady.running_window_s),
       "running-average window (s)")
      ("min-duration-s", po::value(&steady.min_duration_s)->default_value(steady.min_duration_s),
       "shortest acceptable steady window (s); DEM runs are often shorter than lab runs")
      ("spike-threshold",
       po::value(&steady.spike_threshold)->default_value(steady.spike_threshold),
       "spike rejection in robust SDs (0 = off)");
  // clang-format on
  return cli::ParseAndRun("soilbin-draft dem-traces", argc, argv, desc, nullptr,
                          [&] { return RunDemTraces(f); });
}

}  // namespace
}  // namespace soilbin::draft

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "dem-traces")
    return soilbin::draft::DemTracesMain(argc - 1, argv + 1);
  return soilbin::draft::Main(argc, argv);
}
