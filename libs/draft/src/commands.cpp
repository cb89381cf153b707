#include "soilbin/draft/commands.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/progress.h"
#include "soilbin/core/strings.h"
#include "soilbin/draft/dem_traces.h"
#include "soilbin/draft/output.h"

namespace soilbin::draft {

namespace fs = std::filesystem;

namespace {

const std::set<std::string> kExtensions = {".csv", ".txt", ".asc", ".mat", ".dxd", ".d7d"};

template <typename T>
void Override(const std::optional<T>& flag, T* value) {
  if (flag) *value = *flag;
}

}  // namespace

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

Result<char> DelimiterFromString(std::string_view s) {
  if (s == "auto") return '\0';
  if (s == "comma" || s == ",") return ',';
  if (s == "semicolon" || s == ";") return ';';
  if (s == "tab") return '\t';
  return InvalidArgumentError(
      fmt::format("--delimiter '{}': expected auto, comma, semicolon or tab", s));
}

Result<io::DecimalSeparator> DecimalFromString(std::string_view s) {
  const auto d = io::DecimalSeparatorFromString(s);
  if (!d)
    return InvalidArgumentError(fmt::format("--decimal '{}': expected auto, point or comma", s));
  return *d;
}

Result<std::vector<figure::ImageFormat>> FigureFormatsFromList(std::string_view list) {
  std::vector<figure::ImageFormat> formats;
  for (std::string_view f : Split(list, ',')) {
    const auto format = figure::ImageFormatFromString(Trim(f));
    if (!format)
      return InvalidArgumentError(fmt::format("--figure-formats: '{}' is not png or svg", Trim(f)));
    formats.push_back(*format);
  }
  return formats;
}

Result<DraftOptions> ResolveDraftOptions(const DraftFlags& f) {
  DraftOptions options;
  if (!f.config.empty()) {
    const Status s = LoadConfigFile(f.config, &options);
    if (!s.ok()) return Status(StatusCode::kInvalidArgument, s.message());
  }
  for (int role = 0; role < kRoles; ++role) {
    auto& c = options.channels[static_cast<std::size_t>(role)];
    const std::string& name = f.channel_names[static_cast<std::size_t>(role)];
    const double sign = f.channel_signs[static_cast<std::size_t>(role)];
    if (!name.empty()) {
      if (!c) c = io::ChannelSpec{};
      c->name = name;
    }
    if (sign != 0) {
      const char* r = io::ToString(static_cast<io::ChannelRole>(role));
      if (!c) return InvalidArgumentError(fmt::format("--{}-sign without a {} channel", r, r));
      c->sign = sign;
    }
    if (c && !f.force_unit.empty()) c->unit = f.force_unit;
  }
  if (!f.force_unit.empty()) {
    const auto u = io::ParseUnit(f.force_unit);
    if (!u || u->quantity != io::Quantity::kForce)
      return InvalidArgumentError(fmt::format("--force-unit '{}': expected one of {}", f.force_unit,
                                              io::KnownForceUnits()));
  }
  Override(f.delimiter, &options.read.delimiter);
  Override(f.decimal, &options.read.decimal);
  Override(f.expected_rate_hz, &options.timing.expected_rate_hz);
  Override(f.tare_start_s, &options.tare.start_s);
  Override(f.tare_duration_s, &options.tare.duration_s);
  if (!f.zero_file.empty()) options.zero_file = f.zero_file;
  Override(f.rate_hz, &options.steady.rate_hz);
  Override(f.tolerance, &options.steady.tolerance);
  Override(f.running_window_s, &options.steady.running_window_s);
  Override(f.min_duration_s, &options.steady.min_duration_s);
  Override(f.engage_fraction, &options.steady.engage_fraction);
  Override(f.spike_threshold, &options.steady.spike_threshold);
  Override(f.outlier_alpha, &options.replicates.alpha);
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  return options;
}

Status RunDraft(const DraftFlags& f) {
  if (f.inputs.empty()) return InvalidArgumentError("no input file or folder (see --help)");
  if (f.out_dir.empty()) return InvalidArgumentError("--out is required");
  SOILBIN_ASSIGN_OR_RETURN(const DraftOptions options, ResolveDraftOptions(f));
  figure::RenderOptions render;
  render.keep_script = f.keep_scripts;
  render.formats = f.figure_formats;
  const bool no_figures = f.no_figures;
  if (!no_figures) {
    const auto gp = figure::FindGnuplot(render.gnuplot);
    if (!gp.ok())
      return Status(gp.status().code(), gp.status().message() + " (or pass --no-figures)");
  }
  // Conditions.
  std::optional<Manifest> man;
  if (!f.manifest.empty()) {
    SOILBIN_ASSIGN_OR_RETURN(Manifest m, Manifest::Read(f.manifest));
    man = std::move(m);
  }
  const bool flag_condition = f.speed_mm_s || f.depth_mm;
  const double speed = f.speed_mm_s.value_or(0), depth = f.depth_mm.value_or(0);
  if (flag_condition && (!(speed > 0) || !(depth > 0)))
    return InvalidArgumentError("--speed-mm-s and --depth-mm go together and must be > 0");

  SOILBIN_ASSIGN_OR_RETURN(const auto files,
                           ExpandInputs(f.inputs, {f.manifest, f.config, f.zero_file}, f.out_dir));
  const fs::path out(f.out_dir);
  std::vector<RunRecord> runs;
  runs.reserve(files.size());
  {
    ProgressBar progress(static_cast<std::int64_t>(files.size()), "runs");
    const bool show = files.size() > 3;
    for (const auto& [file, root] : files) {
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
  SOILBIN_ASSIGN_OR_RETURN(const auto conditions, AggregateConditions(&runs, options));
  for (const auto& [path, text] : std::vector<std::pair<fs::path, std::string>>{
           {out / "runs.csv", RunsCsv(runs)},
           {out / "runs.json", RunsJson(runs, options)},
           {out / "conditions.csv", ConditionsCsv(conditions)},
           {out / "conditions.json", ConditionsJson(conditions)}}) {
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(path, text));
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
      runs.size(), ok, flagged, failed, conditions.size(), outliers, (out / "runs.csv").string());
  return failed > 0 ? DataError(fmt::format("{} run(s) failed", failed)) : Status::Ok();
}

Status RunDemTraces(const DemTracesFlags& flags) {
  DraftOptions options;
  options.steady = flags.steady;
  std::string error;
  if (!options.steady.IsValid(&error)) return InvalidArgumentError("steady state: " + error);
  SOILBIN_ASSIGN_OR_RETURN(const TraceList list,
                           ReadTraceList(flags.list, SplitList(flags.factors)));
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
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(flags.out, SimulationTableCsv(list, records)));
  if (!flags.runs_out.empty())
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(flags.runs_out, TraceRunsCsv(list, records)));
  LogInfo("{} trace(s), {} failed; wrote {}", records.size(), failed, flags.out);
  if (failed > 0) return DataError(fmt::format("{} trace(s) failed", failed));
  return Status::Ok();
}

}  // namespace soilbin::draft
