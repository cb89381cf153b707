#include "soilbin/draft/output.h"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "soilbin/core/strings.h"
#include "soilbin/core/version.h"
#include "soilbin/io/csv_table.h"

namespace soilbin::draft {
namespace {

using nlohmann::ordered_json;

constexpr std::array<const char*, kRoles> kRoleNames = {"draft", "vertical", "lateral"};

std::string Rounded(double v, int digits = 6) {
  if (!std::isfinite(v)) return "";
  return fmt::format("{:.{}g}", v, digits);
}

ordered_json JsonNum(double v) {
  return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr);
}

}  // namespace

std::string RunsCsv(const std::vector<RunRecord>& runs) {
  std::vector<std::string> header = {
      "file",      "status",     "reason",  "speed_mm_s", "depth_mm",      "replicate",  "format",
      "time_base", "start_time", "samples", "rate_hz",    "timing_issues", "tare_source"};
  // Responses follow the project's convention: the unit after the last underscore (draft_N),
  // qualifiers after it (draft_N_sd), so that other tools find them (data_schema/draft_runs.json).
  for (const char* r : kRoleNames) header.push_back(fmt::format("{}_N_tare", r));
  for (const char* r : kRoleNames) {
    header.push_back(fmt::format("{}_N", r));
    header.push_back(fmt::format("{}_N_sd", r));
  }
  for (const char* c : {"window_start_s", "window_end_s", "window_samples", "samples_used",
                        "spikes", "in_band_share", "max_deviation", "outlier", "outlier_score"})
    header.push_back(c);
  std::vector<std::vector<std::string>> rows;
  for (const auto& run : runs) {
    const bool ok = run.status == RunStatus::kOk;
    std::vector<std::string> row = {
        run.file,
        ToString(run.status),
        run.reason,
        run.condition ? Rounded(run.condition->speed_mm_s) : "",
        run.condition ? Rounded(run.condition->depth_mm) : "",
        run.condition && run.condition->replicate > 0 ? std::to_string(run.condition->replicate)
                                                      : "",
        run.format,
        run.time_base,
        run.start_time,
        run.samples > 0 ? std::to_string(run.samples) : "",
        run.rate_hz > 0 ? Rounded(run.rate_hz) : "",
        run.timing_issues,
        run.status == RunStatus::kError ? "" : signal::ToString(run.tare_source)};
    for (const auto& ch : run.channels)
      row.push_back(ch.present && run.status != RunStatus::kError ? Rounded(ch.tare_n) : "");
    for (const auto& ch : run.channels) {
      row.push_back(ok && ch.present ? Rounded(ch.mean_n) : "");
      row.push_back(ok && ch.present ? Rounded(ch.sd_n) : "");
    }
    const auto& s = run.steady;
    row.push_back(ok ? Rounded(s.start_s) : "");
    row.push_back(ok ? Rounded(s.end_s) : "");
    row.push_back(ok ? std::to_string(s.window_samples) : "");
    row.push_back(ok ? std::to_string(s.samples_used) : "");
    row.push_back(ok ? std::to_string(s.spikes_in_window) : "");
    row.push_back(ok ? Rounded(s.in_band_share, 4) : "");
    row.push_back(ok ? Rounded(s.max_deviation, 4) : "");
    row.push_back(ok && run.condition ? (run.outlier ? "true" : "false") : "");
    row.push_back(ok && run.condition ? Rounded(run.outlier_score, 4) : "");
    rows.push_back(std::move(row));
  }
  return io::FormatCsv(header, rows);
}

std::string ConditionsCsv(const std::vector<ConditionRecord>& conditions) {
  std::vector<std::string> header = {"speed_mm_s", "depth_mm", "runs", "analysed"};
  // R_mean, R_sd, R_n per response, as data_schema/experiment_conditions.schema.json and
  // soilbin-validate expect.
  for (const char* r : kRoleNames) {
    header.push_back(fmt::format("{}_N_mean", r));
    header.push_back(fmt::format("{}_N_sd", r));
    header.push_back(fmt::format("{}_N_n", r));
  }
  header.push_back("outliers");
  std::vector<std::vector<std::string>> rows;
  for (const auto& c : conditions) {
    std::vector<std::string> row = {Rounded(c.condition.speed_mm_s), Rounded(c.condition.depth_mm),
                                    std::to_string(c.runs), std::to_string(c.analysed)};
    for (int r = 0; r < kRoles; ++r) {
      const bool has = c.has[static_cast<std::size_t>(r)];
      const auto& st = c.stats[static_cast<std::size_t>(r)];
      row.push_back(has ? Rounded(st.mean) : "");
      row.push_back(has && st.n > 1 ? Rounded(st.sd) : "");
      row.push_back(has ? std::to_string(st.n) : "");
    }
    std::string outliers;
    for (const auto& o : c.outliers) outliers += (outliers.empty() ? "" : ";") + o;
    row.push_back(outliers);
    rows.push_back(std::move(row));
  }
  return io::FormatCsv(header, rows);
}

std::string RunsJson(const std::vector<RunRecord>& runs, const DraftOptions& options) {
  ordered_json j;
  j["tool"] = "soilbin-draft";
  j["version"] = VersionString();
  const auto& s = options.steady;
  j["steady_definition"] = {{"rate_hz", s.rate_hz},
                            {"tolerance", s.tolerance},
                            {"running_window_s", s.running_window_s},
                            {"running_window_samples", 2 * s.HalfWindow() + 1},
                            {"min_duration_s", s.min_duration_s},
                            {"engage_fraction", s.engage_fraction},
                            {"spike_threshold", s.spike_threshold},
                            {"spike_window_s", s.spike_window_s},
                            {"docs", "docs/steady-state.md"}};
  j["tare"] = options.zero_file.empty()
                  ? ordered_json{{"source", "segment"},
                                 {"start_s", options.tare.start_s},
                                 {"duration_s", options.tare.duration_s}}
                  : ordered_json{{"source", "zero-file"}, {"file", options.zero_file.string()}};
  ordered_json channels = ordered_json::object();
  for (int r = 0; r < kRoles; ++r) {
    const auto& c = options.channels[static_cast<std::size_t>(r)];
    if (c)
      channels[kRoleNames[static_cast<std::size_t>(r)]] = {
          {"name", c->name}, {"sign", c->sign}, {"unit", c->unit}};
  }
  j["channels"] = channels;
  ordered_json list = ordered_json::array();
  for (const auto& run : runs) {
    ordered_json e;
    e["file"] = run.file;
    e["status"] = ToString(run.status);
    e["reason"] = run.reason;
    if (run.condition)
      e["condition"] = {{"speed_mm_s", run.condition->speed_mm_s},
                        {"depth_mm", run.condition->depth_mm},
                        {"replicate", run.condition->replicate}};
    else
      e["condition"] = nullptr;
    if (run.status != RunStatus::kError) {
      e["format"] = run.format;
      e["time_base"] = run.time_base;
      e["start_time"] = run.start_time;
      e["samples"] = run.samples;
      e["rate_hz"] = run.rate_hz;
      e["timing_issues"] = run.timing_issues;
      e["tare_source"] = signal::ToString(run.tare_source);
      ordered_json forces = ordered_json::object();
      for (int r = 0; r < kRoles; ++r) {
        const auto& ch = run.channels[static_cast<std::size_t>(r)];
        if (!ch.present) continue;
        ordered_json f = {{"channel", ch.name}, {"tare_n", ch.tare_n}};
        if (run.status == RunStatus::kOk) {
          f["mean_n"] = JsonNum(ch.mean_n);
          f["sd_n"] = JsonNum(ch.sd_n);
        }
        forces[kRoleNames[static_cast<std::size_t>(r)]] = f;
      }
      e["forces"] = forces;
      if (run.status == RunStatus::kOk) {
        const auto& st = run.steady;
        e["window"] = {{"start_s", st.start_s},
                       {"end_s", st.end_s},
                       {"samples", st.window_samples},
                       {"samples_used", st.samples_used},
                       {"spikes", st.spikes_in_window},
                       {"in_band_share", st.in_band_share},
                       {"max_deviation", st.max_deviation},
                       {"peak_running_average_n", st.peak_running_average}};
        e["outlier"] = run.outlier;
        e["outlier_score"] = JsonNum(run.outlier_score);
      }
    }
    e["notes"] = run.notes;
    list.push_back(std::move(e));
  }
  j["runs"] = list;
  return j.dump(2) + "\n";
}

std::string ConditionsJson(const std::vector<ConditionRecord>& conditions) {
  ordered_json list = ordered_json::array();
  for (const auto& c : conditions) {
    ordered_json e = {{"speed_mm_s", c.condition.speed_mm_s},
                      {"depth_mm", c.condition.depth_mm},
                      {"runs", c.runs},
                      {"analysed", c.analysed}};
    for (int r = 0; r < kRoles; ++r) {
      if (!c.has[static_cast<std::size_t>(r)]) continue;
      const auto& st = c.stats[static_cast<std::size_t>(r)];
      e[kRoleNames[static_cast<std::size_t>(r)]] = {
          {"mean_n", st.mean},
          {"sd_n", st.n > 1 ? ordered_json(st.sd) : ordered_json(nullptr)},
          {"n", st.n},
          {"outlier_critical_t", st.critical}};
    }
    e["outliers"] = c.outliers;
    list.push_back(std::move(e));
  }
  ordered_json j = {{"tool", "soilbin-draft"}, {"version", VersionString()}, {"conditions", list}};
  return j.dump(2) + "\n";
}

figure::Figure RunFigure(const RunRecord& run, const DraftOptions& options) {
  using namespace figure;
  Figure f;
  const auto& s = run.steady;
  const double t0 = run.time_s.empty() ? 0.0 : run.time_s.front();
  f.title =
      run.status == RunStatus::kOk
          ? fmt::format("{}: steady draft {:.2f} N (SD {:.2f} N, {:.2f}-{:.2f} s)",
                        run.path.filename().string(), s.mean, s.sd, s.start_s - t0, s.end_s - t0)
          : fmt::format("{}: no steady window ({})", run.path.filename().string(),
                        run.reason.substr(0, 80));
  Panel p;
  p.title = f.title;
  p.x_label = "time since the first sample (s)";
  p.y_label = "draft force, tared (N)";
  p.legend_position = "below horizontal";
  const auto& series = s.series;
  Series trace{"draft (tared, resampled)", {}, {}, SeriesStyle::kLine, "#7fa7d1", 1.0, 0.5, false};
  Series avg{fmt::format("running average ({:.2f} s)",
                         (2.0 * options.steady.HalfWindow() + 1.0) / options.steady.rate_hz),
             {},
             {},
             SeriesStyle::kLine,
             "#000000",
             2.0,
             0.5,
             false};
  Series spikes{"spikes (excluded)", {}, {}, SeriesStyle::kPoints, "#ff7f0e", 1.0, 0.7, false};
  Band band{fmt::format("+/-{:.0f} % of the running average", 100.0 * options.steady.tolerance),
            {},
            {},
            {},
            "#2ca02c",
            0.25};
  for (std::size_t k = 0; k < series.size(); ++k) {
    const double t = series.TimeAt(k) - t0;
    trace.x.push_back(t);
    trace.y.push_back(series.values[k]);
    avg.x.push_back(t);
    avg.y.push_back(k < s.running_average.size() ? s.running_average[k] : std::nan(""));
    if (k < s.spike.size() && s.spike[k]) {
      spikes.x.push_back(t);
      spikes.y.push_back(series.values[k]);
    }
    if (run.status == RunStatus::kOk && k >= s.start_index && k <= s.end_index) {
      const double m = s.running_average[k];
      band.x.push_back(t);
      band.y_low.push_back(m * (1.0 - options.steady.tolerance));
      band.y_high.push_back(m * (1.0 + options.steady.tolerance));
    }
  }
  p.series = {trace, avg};
  if (!spikes.x.empty()) p.series.push_back(spikes);
  if (!band.x.empty()) p.bands.push_back(band);
  if (run.tare_source == signal::TareSource::kSegment)
    p.x_intervals.push_back({options.tare.start_s, options.tare.start_s + options.tare.duration_s,
                             fmt::format("tare segment ({:.2f} N)", run.channels[0].tare_n),
                             "#888888", 0.25});
  if (run.status == RunStatus::kOk) {
    p.x_intervals.push_back({s.start_s - t0, s.end_s - t0,
                             fmt::format("steady window ({} samples)", s.window_samples), "#2ca02c",
                             0.12});
    p.y_lines.push_back({s.mean, fmt::format("steady mean {:.2f} N", s.mean), "#d62728", true});
  }
  f.panels.push_back(p);
  if (run.channels[1].present || run.channels[2].present) {
    Panel q;
    q.title = "vertical and lateral force over the same window";
    q.x_label = p.x_label;
    q.y_label = "force, tared (N)";
    q.legend_position = "below horizontal";
    const std::array<const char*, 3> colors = {"", "#9467bd", "#8c564b"};
    for (int r = 1; r < kRoles; ++r) {
      const auto& ch = run.channels[static_cast<std::size_t>(r)];
      const auto& values = run.resampled[static_cast<std::size_t>(r)];
      if (!ch.present || values.size() != series.size()) continue;
      Series v{run.status == RunStatus::kOk
                   ? fmt::format("{} (mean {:.2f} N)", kRoleNames[static_cast<std::size_t>(r)],
                                 ch.mean_n)
                   : std::string(kRoleNames[static_cast<std::size_t>(r)]),
               {},
               {},
               SeriesStyle::kLine,
               colors[static_cast<std::size_t>(r)],
               1.0,
               0.5,
               false};
      for (std::size_t k = 0; k < series.size(); ++k) {
        v.x.push_back(series.TimeAt(k) - t0);
        v.y.push_back(values[k]);
      }
      q.series.push_back(std::move(v));
      if (run.status == RunStatus::kOk)
        q.y_lines.push_back({ch.mean_n, "", colors[static_cast<std::size_t>(r)], true});
    }
    if (run.status == RunStatus::kOk)
      q.x_intervals.push_back({s.start_s - t0, s.end_s - t0, "", "#2ca02c", 0.12});
    if (!q.series.empty()) f.panels.push_back(q);
  }
  f.panel_height_px = 400;
  f.title.clear();  // Each panel carries its own title.
  return f;
}

std::string OutputStem(const std::filesystem::path& run, const std::filesystem::path& root) {
  std::filesystem::path rel = run;
  if (!root.empty()) {
    const auto r = run.lexically_relative(root);
    if (!r.empty() && r.native().rfind("..", 0) != 0) rel = r;
  }
  std::string s = rel.string();
  for (char& c : s)
    if (c == '/' || c == '\\' || c == ' ' || c == ':') c = '_';
  if (!s.empty() && s.front() == '.') s.front() = '_';
  return s;
}

}  // namespace soilbin::draft
