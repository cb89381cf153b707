// soilbin-draft: steady-state draft (and vertical and lateral force) from DEWESoft load-cell
// exports of soil-bin runs, per run and per condition, with a figure per run.
//
//   soilbin-draft --config channels.json --manifest manifest.csv --out results runs/
//   soilbin-draft --draft-channel "AI 1/Draft Fx" --speed-mm-s 400 --depth-mm 150 --out r run.csv
//   soilbin-draft dem-traces --list traces.csv --out simulation.csv
//
// Every flag is documented in docs/soilbin-draft.md; the steady-state definition in
// docs/steady-state.md.
#include <fmt/format.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "soilbin/cli/cli.h"
#include "soilbin/core/cli.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/progress.h"
#include "soilbin/core/strings.h"
#include "soilbin/core/version.h"
#include "soilbin/draft/dem_traces.h"
#include "soilbin/draft/output.h"
#include "soilbin/draft/pipeline.h"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace soilbin::draft {
namespace {

constexpr char kTool[] = "soilbin-draft";
const std::set<std::string> kExtensions = {".csv", ".txt", ".asc", ".mat", ".dxd", ".d7d"};

// Files of the inputs: a file as given, a folder searched recursively for export extensions.
// Files named in `skip` (the manifest, config and zero file) and everything under the output
// folder are left out of folder scans.
Result<std::vector<std::pair<fs::path, fs::path>>> ExpandInputs(
    const std::vector<std::string>& inputs, const std::vector<std::string>& skip,
    const fs::path& out) {
  std::error_code out_ec;
  const fs::path out_dir = out.empty() ? fs::path() : fs::weakly_canonical(out, out_ec);
  std::set<fs::path> skipped;
  for (const auto& s : skip) {
    std::error_code ec;
    if (!s.empty()) skipped.insert(fs::weakly_canonical(s, ec));
  }
  std::vector<std::pair<fs::path, fs::path>> files;  // (file, root for output names).
  for (const auto& in : inputs) {
    std::error_code ec;
    const fs::path p(in);
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> found;
      for (auto it = fs::recursive_directory_iterator(p, ec); !ec && it != fs::end(it);
           it.increment(ec)) {
        if (!it->is_regular_file()) continue;
        const std::string ext = ToLower(it->path().extension().string());
        const std::string name = it->path().filename().string();
        std::error_code canon_ec;
        const fs::path canonical = fs::weakly_canonical(it->path(), canon_ec);
        if (skipped.count(canonical)) continue;
        // Nothing under the output folder (a rerun must not read its own runs.csv).
        if (!out_dir.empty() && canonical.string().rfind(out_dir.string() + "/", 0) == 0) continue;
        if (kExtensions.count(ext) && !StartsWith(name, ".")) found.push_back(it->path());
      }
      if (ec) return IoError(fmt::format("{}: cannot list: {}", in, ec.message()));
      std::sort(found.begin(), found.end());
      if (found.empty())
        LogWarning("{}: no exports (.csv, .txt, .asc, .mat, .dxd) in this folder", in);
      for (auto& f : found) files.emplace_back(f, p);
    } else if (fs::exists(p, ec)) {
      files.emplace_back(p, p.parent_path());
    } else {
      return InvalidArgumentError(fmt::format("{}: no such file or folder", in));
    }
  }
  return files;
}

Result<char> ParseDelimiter(const std::string& s) {
  if (s == "auto") return '\0';
  if (s == "comma" || s == ",") return ',';
  if (s == "semicolon" || s == ";") return ';';
  if (s == "tab") return '\t';
  return InvalidArgumentError(
      fmt::format("--delimiter '{}': expected auto, comma, semicolon or tab", s));
}

int Main(int argc, char** argv) {
  po::options_description visible("Options");
  std::vector<std::string> inputs;
  std::string out_dir, config, manifest, zero_file, delimiter = "auto", decimal = "auto";
  std::string draft_channel, vertical_channel, lateral_channel, force_unit;
  double draft_sign = 0, vertical_sign = 0, lateral_sign = 0;
  double speed = 0, depth = 0;
  double expected_rate = -1, tare_start = -1, tare_duration = -1;
  double rate = -1, tolerance = -1, window = -1, min_duration = -1, engage = -1, spike = -1;
  double alpha = -1;
  std::string formats = "png,svg";
  bool no_figures = false, quiet = false, verbose = false, keep_scripts = false;
  // clang-format off
  visible.add_options()
      ("help,h", "show this help and exit")
      ("version", "print the version and exit")
      ("out", po::value(&out_dir), "output folder (required): runs.csv, runs.json, conditions.csv, "
                                   "conditions.json, figures/")
      ("config", po::value(&config), "channel configuration JSON (roles, signs, units, analysis "
                                     "settings; data_schema/draft_channel_config.schema.json)")
      ("draft-channel", po::value(&draft_channel), "draft channel name, e.g. 'AI 1/Draft Fx'")
      ("vertical-channel", po::value(&vertical_channel), "vertical force channel name")
      ("lateral-channel", po::value(&lateral_channel), "lateral force channel name")
      ("draft-sign", po::value(&draft_sign), "+1 or -1: sign making the draft positive")
      ("vertical-sign", po::value(&vertical_sign), "+1 or -1 for the vertical force")
      ("lateral-sign", po::value(&lateral_sign), "+1 or -1 for the lateral force")
      ("force-unit", po::value(&force_unit), "unit of every force channel when the export has "
                                             "none or a wrong one (.mat): N, kN, daN, mN, kgf, lbf")
      ("manifest", po::value(&manifest), "CSV with file, speed_mm_s, depth_mm[, replicate]")
      ("speed-mm-s", po::value(&speed), "travel speed of every run (mm/s) when no manifest")
      ("depth-mm", po::value(&depth), "working depth of every run (mm) when no manifest")
      ("zero-file", po::value(&zero_file), "tare from this zero recording instead of a segment")
      ("tare-start-s", po::value(&tare_start), "tare segment start after the first sample "
                                               "(s, default 0)")
      ("tare-duration-s", po::value(&tare_duration), "tare segment length (s, default 0.5)")
      ("expected-rate-hz", po::value(&expected_rate), "expected DAQ rate (default 100; 0: no "
                                                      "check)")
      ("rate-hz", po::value(&rate), "common analysis rate (default 100)")
      ("tolerance", po::value(&tolerance), "steady band, fraction (default 0.05 = +/-5 %)")
      ("running-window-s", po::value(&window), "running-average window (s, default 0.25)")
      ("min-duration-s", po::value(&min_duration), "shortest steady window (s, default 0.5)")
      ("engage-fraction", po::value(&engage), "window mean / peak running average at least "
                                              "(default 0.5)")
      ("spike-threshold", po::value(&spike), "spike rejection, robust SDs (default 3.5; 0 off)")
      ("outlier-alpha", po::value(&alpha), "replicate outlier test level (default 0.05)")
      ("delimiter", po::value(&delimiter), "text delimiter: auto, comma, semicolon, tab")
      ("decimal", po::value(&decimal), "decimal separator: auto, point, comma")
      ("no-figures", po::bool_switch(&no_figures), "do not draw figures")
      ("figure-formats", po::value(&formats), "figure formats, comma-separated (png,svg)")
      ("keep-scripts", po::bool_switch(&keep_scripts), "keep each figure's gnuplot script")
      ("quiet,q", po::bool_switch(&quiet), "errors only, no progress bar")
      ("verbose,v", po::bool_switch(&verbose), "print notes on every run");
  // clang-format on
  po::options_description hidden;
  hidden.add_options()("input", po::value(&inputs), "input");
  po::options_description all;
  all.add(visible).add(hidden);
  po::positional_options_description positional;
  positional.add("input", -1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(all).positional(positional).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    return ReportAndExit(kTool, InvalidArgumentError(std::string(e.what()) + " (see --help)"));
  }
  if (vm.count("help")) {
    std::cout << "Usage: soilbin-draft [options] FILE_OR_FOLDER...\n"
                 "       soilbin-draft dem-traces --list TRACES.csv --out SIMULATION.csv "
                 "(see dem-traces --help)\n"
                 "Steady-state draft, vertical and lateral force of soil-bin runs from DEWESoft\n"
                 "text/CSV or MATLAB exports (docs/soilbin-draft.md).\n\n"
              << visible << "\nExit codes: 0 all runs read, 1 some runs failed, 2 usage error.\n";
    return kExitOk;
  }
  if (vm.count("version")) {
    std::cout << VersionString() << "\n";
    return kExitOk;
  }
  SetVerbosity(quiet ? Verbosity::kQuiet : verbose ? Verbosity::kVerbose : Verbosity::kNormal);
  if (inputs.empty())
    return ReportAndExit(kTool, InvalidArgumentError("no input file or folder (see --help)"));
  if (out_dir.empty()) return ReportAndExit(kTool, InvalidArgumentError("--out is required"));

  DraftOptions options;
  if (!config.empty()) {
    const Status s = LoadConfigFile(config, &options);
    if (!s.ok()) return ReportAndExit(kTool, Status(StatusCode::kInvalidArgument, s.message()));
  }
  auto set_channel = [&](int role, const std::string& name, double sign) -> Status {
    auto& c = options.channels[static_cast<std::size_t>(role)];
    if (!name.empty()) {
      if (!c) c = io::ChannelSpec{};
      c->name = name;
    }
    if (sign != 0) {
      if (!c)
        return InvalidArgumentError(fmt::format("--{}-sign without a {} channel",
                                                io::ToString(static_cast<io::ChannelRole>(role)),
                                                io::ToString(static_cast<io::ChannelRole>(role))));
      c->sign = sign;
    }
    if (c && !force_unit.empty()) c->unit = force_unit;
    return Status::Ok();
  };
  for (const Status& s :
       {set_channel(0, draft_channel, draft_sign), set_channel(1, vertical_channel, vertical_sign),
        set_channel(2, lateral_channel, lateral_sign)})
    if (!s.ok()) return ReportAndExit(kTool, s);
  if (!force_unit.empty()) {
    const auto u = io::ParseUnit(force_unit);
    if (!u || u->quantity != io::Quantity::kForce)
      return ReportAndExit(kTool,
                           InvalidArgumentError(fmt::format("--force-unit '{}': expected one of {}",
                                                            force_unit, io::KnownForceUnits())));
  }
  auto delim = ParseDelimiter(delimiter);
  if (!delim.ok()) return ReportAndExit(kTool, delim.status());
  if (vm.count("delimiter")) options.read.delimiter = *delim;
  if (vm.count("decimal")) {
    const auto d = io::DecimalSeparatorFromString(decimal);
    if (!d)
      return ReportAndExit(kTool, InvalidArgumentError(fmt::format(
                                      "--decimal '{}': expected auto, point or comma", decimal)));
    options.read.decimal = *d;
  }
  if (expected_rate >= 0 || vm.count("expected-rate-hz"))
    options.timing.expected_rate_hz = expected_rate;
  if (vm.count("tare-start-s")) options.tare.start_s = tare_start;
  if (vm.count("tare-duration-s")) options.tare.duration_s = tare_duration;
  if (!zero_file.empty()) options.zero_file = zero_file;
  if (vm.count("rate-hz")) options.steady.rate_hz = rate;
  if (vm.count("tolerance")) options.steady.tolerance = tolerance;
  if (vm.count("running-window-s")) options.steady.running_window_s = window;
  if (vm.count("min-duration-s")) options.steady.min_duration_s = min_duration;
  if (vm.count("engage-fraction")) options.steady.engage_fraction = engage;
  if (vm.count("spike-threshold")) options.steady.spike_threshold = spike;
  if (vm.count("outlier-alpha")) options.replicates.alpha = alpha;
  std::string error;
  if (!options.IsValid(&error)) return ReportAndExit(kTool, InvalidArgumentError(error));
  figure::RenderOptions render;
  render.keep_script = keep_scripts;
  render.formats.clear();
  for (std::string_view f : Split(formats, ',')) {
    const auto fmt_ = figure::ImageFormatFromString(Trim(f));
    if (!fmt_)
      return ReportAndExit(kTool, InvalidArgumentError(fmt::format(
                                      "--figure-formats: '{}' is not png or svg", Trim(f))));
    render.formats.push_back(*fmt_);
  }
  if (!no_figures) {
    const auto gp = figure::FindGnuplot(render.gnuplot);
    if (!gp.ok())
      return ReportAndExit(
          kTool, Status(gp.status().code(), gp.status().message() + " (or pass --no-figures)"));
  }
  // Conditions.
  std::optional<Manifest> man;
  if (!manifest.empty()) {
    auto m = Manifest::Read(manifest);
    if (!m.ok()) return ReportAndExit(kTool, m.status());
    man = std::move(*m);
  }
  const bool flag_condition = vm.count("speed-mm-s") || vm.count("depth-mm");
  if (flag_condition && (!(speed > 0) || !(depth > 0)))
    return ReportAndExit(kTool, InvalidArgumentError("--speed-mm-s and --depth-mm go together and "
                                                     "must be > 0"));

  auto files = ExpandInputs(inputs, {manifest, config, zero_file}, out_dir);
  if (!files.ok()) return ReportAndExit(kTool, files.status());
  const fs::path out(out_dir);
  std::vector<RunRecord> runs;
  runs.reserve(files->size());
  {
    ProgressBar progress(static_cast<std::int64_t>(files->size()), "runs");
    const bool show = files->size() > 3;
    for (const auto& [file, root] : *files) {
      RunRecord rec = AnalyzeRun(file, options);
      if (man) {
        rec.condition = man->Find(file);
        if (!rec.condition) rec.notes.push_back(file.string() + ": not in the manifest");
      } else if (flag_condition) {
        rec.condition = Condition{speed, depth, 0};
      }
      if (rec.status == RunStatus::kError) {
        LogError("{}", rec.reason);
      } else if (rec.status == RunStatus::kFlagged) {
        LogWarning("{}: flagged: {}", rec.file, rec.reason);
      }
      for (const auto& n : rec.notes) LogDebug("{}", n);
      if (!no_figures && rec.status != RunStatus::kError) {
        const auto stem = out / "figures" / OutputStem(file, root);
        auto r = figure::Render(RunFigure(rec, options), stem, render);
        if (!r.ok()) {
          LogError("{}: figure: {}", rec.file, r.status().message());
          rec.notes.push_back("figure failed: " + r.status().message());
        }
      }
      // The figure and tables need only the summary: drop the traces.
      rec.time_s.clear();
      rec.draft_n.clear();
      for (auto& v : rec.resampled) v.clear();
      rec.steady.series.values.clear();
      rec.steady.running_average.clear();
      rec.steady.spike.clear();
      runs.push_back(std::move(rec));
      if (show) progress.Advance();
    }
  }
  auto conditions = AggregateConditions(&runs, options);
  if (!conditions.ok()) return ReportAndExit(kTool, conditions.status());
  for (const auto& [path, text] : std::vector<std::pair<fs::path, std::string>>{
           {out / "runs.csv", RunsCsv(runs)},
           {out / "runs.json", RunsJson(runs, options)},
           {out / "conditions.csv", ConditionsCsv(*conditions)},
           {out / "conditions.json", ConditionsJson(*conditions)}}) {
    const Status s = WriteFileAtomically(path, text);
    if (!s.ok()) return ReportAndExit(kTool, s);
  }
  std::size_t ok = 0, flagged = 0, failed = 0, outliers = 0;
  for (const auto& r : runs) {
    ok += r.status == RunStatus::kOk;
    flagged += r.status == RunStatus::kFlagged;
    failed += r.status == RunStatus::kError;
    outliers += r.outlier;
  }
  LogInfo(
      "{} run(s): {} ok, {} flagged, {} failed; {} condition(s), {} replicate outlier(s); "
      "wrote {}",
      runs.size(), ok, flagged, failed, conditions->size(), outliers, (out / "runs.csv").string());
  return failed > 0 ? kExitFailure : kExitOk;
}

}  // namespace
}  // namespace soilbin::draft

namespace soilbin::draft {
namespace {

// soilbin-draft dem-traces: DEM tool-force traces -> the simulation table of soilbin-validate.
int DemTracesMain(int argc, char** argv) {
  std::string list_file, out_file, runs_file, factors = "speed_mm_s,depth_mm";
  DraftOptions options;
  po::options_description desc(
      "soilbin-draft dem-traces --list TRACES.csv --out SIMULATION.csv [options]\n"
      "Steady draft of every DEM tool-force trace in the list (EDEM, LIGGGHTS, plain CSV or the\n"
      "bundled core's geometry_forces.csv), found with the routine used for the lab logs, and\n"
      "per condition the mean, SD and n over the traces (docs/dem-result-formats.md).\nOptions");
  // clang-format off
  desc.add_options()
      ("list", po::value(&list_file)->required(),
       "trace list (CSV: factor columns, file, format, [timestep_s, step_origin, draft_column, "
       "draft_sign, geometry])")
      ("out", po::value(&out_file)->required(), "simulation table to write (CSV)")
      ("runs-out", po::value(&runs_file), "also write one row per trace (CSV)")
      ("factors", po::value(&factors)->default_value(factors), "factor columns of the list")
      ("rate-hz", po::value(&options.steady.rate_hz)->default_value(options.steady.rate_hz),
       "analysis rate of the steady-state routine (Hz)")
      ("tolerance", po::value(&options.steady.tolerance)->default_value(options.steady.tolerance),
       "steady band half-width, fraction of the running average")
      ("running-window-s",
       po::value(&options.steady.running_window_s)->default_value(options.steady.running_window_s),
       "running-average window (s)")
      ("min-duration-s",
       po::value(&options.steady.min_duration_s)->default_value(options.steady.min_duration_s),
       "shortest acceptable steady window (s); DEM runs are often shorter than lab runs")
      ("spike-threshold",
       po::value(&options.steady.spike_threshold)->default_value(options.steady.spike_threshold),
       "spike rejection in robust SDs (0 = off)");
  // clang-format on
  return cli::ParseAndRun("soilbin-draft dem-traces", argc, argv, desc, nullptr, [&]() -> Status {
    std::string error;
    if (!options.steady.IsValid(&error)) return InvalidArgumentError("steady state: " + error);
    SOILBIN_ASSIGN_OR_RETURN(const TraceList list, ReadTraceList(list_file, SplitList(factors)));
    std::vector<TraceRecord> records;
    ProgressBar bar(static_cast<std::int64_t>(list.entries.size()), "traces");
    int failed = 0;
    for (const auto& e : list.entries) {
      records.push_back(AnalyzeTrace(e, options));
      if (!records.back().status.ok()) {
        ++failed;
        LogError("{}: {}", e.where, records.back().status.message());
      }
      bar.Advance();
    }
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(out_file, SimulationTableCsv(list, records)));
    if (!runs_file.empty())
      SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(runs_file, TraceRunsCsv(list, records)));
    LogInfo("{} trace(s), {} failed; wrote {}", records.size(), failed, out_file);
    if (failed > 0) return DataError(fmt::format("{} trace(s) failed", failed));
    return Status::Ok();
  });
}

}  // namespace
}  // namespace soilbin::draft

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "dem-traces")
    return soilbin::draft::DemTracesMain(argc - 1, argv + 1);
  return soilbin::draft::Main(argc, argv);
}
