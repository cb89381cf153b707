#include "soilbin/draft/dem_traces.h"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <set>

#include "soilbin/core/strings.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/io/dem_traces.h"

namespace soilbin::draft {
namespace {

namespace fs = std::filesystem;

const std::set<std::string> kReserved = {"file",         "format",     "timestep_s", "step_origin",
                                         "draft_column", "draft_sign", "geometry"};

// The bundled core's geometry_forces.csv as a trace of one geometry.
Result<io::DemForceTrace> ReadSoilbinForces(const TraceEntry& e) {
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable t, io::ReadCsvFile(e.path));
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t time_col, t.ColumnIndex("time_s"));
  std::vector<std::string> geometries;
  for (const auto& h : t.header())
    if (EndsWith(h, ".fx_N")) geometries.push_back(h.substr(0, h.size() - 5));
  std::string g = e.geometry;
  if (g.empty()) {
    if (geometries.size() != 1) {
      std::string list;
      for (const auto& x : geometries) list += (list.empty() ? "" : ", ") + x;
      return DataError(
          fmt::format("{}: {} geometries ({}); name the tool's in the list's geometry column",
                      e.where, geometries.size(), list.empty() ? "none" : list));
    }
    g = geometries.front();
  }
  io::DemForceTrace trace;
  trace.source = e.path.string();
  std::array<std::size_t, 3> cols{};
  const char* comp[] = {"fx_N", "fy_N", "fz_N"};
  for (int c = 0; c < 3; ++c) {
    const std::string name = g + "." + comp[c];
    auto idx = t.ColumnIndex(name);
    if (!idx.ok()) return idx.status().WithContext(e.where);
    cols[static_cast<std::size_t>(c)] = *idx;
    trace.column_labels.push_back(name);
  }
  for (std::size_t r = 0; r < t.num_rows(); ++r) {
    SOILBIN_ASSIGN_OR_RETURN(const double time, t.Number(r, time_col));
    if (!trace.time_s.empty() && !(time > trace.time_s.back()))
      return DataError(fmt::format("{}: time_s must increase", t.Where(r)));
    trace.time_s.push_back(time);
    SOILBIN_ASSIGN_OR_RETURN(const double fx, t.Number(r, cols[0]));
    SOILBIN_ASSIGN_OR_RETURN(const double fy, t.Number(r, cols[1]));
    SOILBIN_ASSIGN_OR_RETURN(const double fz, t.Number(r, cols[2]));
    trace.fx_n.push_back(fx);
    trace.fy_n.push_back(fy);
    trace.fz_n.push_back(fz);
  }
  return trace;
}

}  // namespace

const char* ToString(TraceFormat f) {
  switch (f) {
    case TraceFormat::kEdem:
      return "edem";
    case TraceFormat::kLiggghts:
      return "liggghts";
    case TraceFormat::kPlain:
      return "plain";
    case TraceFormat::kSoilbin:
      return "soilbin";
  }
  return "plain";
}

Result<TraceFormat> TraceFormatFromString(std::string_view s) {
  for (auto f :
       {TraceFormat::kEdem, TraceFormat::kLiggghts, TraceFormat::kPlain, TraceFormat::kSoilbin})
    if (ToLower(Trim(s)) == ToString(f)) return f;
  return InvalidArgumentError(
      fmt::format("trace format '{}': expected edem, liggghts, plain or soilbin", s));
}

Result<TraceList> ReadTraceList(const fs::path& path,
                                const std::vector<std::string>& factor_names) {
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable t, io::ReadCsvFile(path));
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t file_col, t.ColumnIndex("file"));
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t format_col, t.ColumnIndex("format"));
  TraceList list;
  list.factor_names = factor_names;
  std::vector<std::size_t> factor_cols, extra_cols;
  for (const auto& f : factor_names) {
    SOILBIN_ASSIGN_OR_RETURN(const std::size_t c, t.ColumnIndex(f));
    factor_cols.push_back(c);
  }
  for (std::size_t c = 0; c < t.num_columns(); ++c) {
    const std::string& h = t.header()[c];
    if (kReserved.count(h)) continue;
    bool factor = false;
    for (const auto& f : factor_names) factor = factor || f == h;
    if (!factor) {
      list.extra_names.push_back(h);
      extra_cols.push_back(c);
    }
  }
  auto optional = [&](const char* name) -> std::optional<std::size_t> {
    if (!t.HasColumn(name)) return std::nullopt;
    return t.ColumnIndex(name).value();
  };
  const auto ts_col = optional("timestep_s"), origin_col = optional("step_origin"),
             comp_col = optional("draft_column"), sign_col = optional("draft_sign"),
             geom_col = optional("geometry");
  for (std::size_t r = 0; r < t.num_rows(); ++r) {
    TraceEntry e;
    e.where = t.Where(r);
    e.file = std::string(Trim(t.cell(r, file_col)));
    if (e.file.empty()) return DataError(e.where + ": file: expected a trace file, found ''");
    e.path = fs::path(e.file).is_absolute() ? fs::path(e.file) : path.parent_path() / e.file;
    auto format = TraceFormatFromString(t.cell(r, format_col));
    if (!format.ok()) return format.status().WithContext(e.where);
    e.format = *format;
    if (ts_col) {
      SOILBIN_ASSIGN_OR_RETURN(e.timestep_s, t.NumberOr(r, *ts_col, 0.0));
    }
    if (e.format == TraceFormat::kLiggghts && !(e.timestep_s > 0))
      return DataError(e.where + ": timestep_s: a LIGGGHTS trace needs its time step (> 0 s)");
    if (origin_col) {
      SOILBIN_ASSIGN_OR_RETURN(const double o, t.NumberOr(r, *origin_col, 0.0));
      e.step_origin = static_cast<long long>(o);
    }
    if (comp_col) {
      const std::string c = ToLower(Trim(t.cell(r, *comp_col)));
      if (c == "fx" || c.empty())
        e.draft_component = 0;
      else if (c == "fy")
        e.draft_component = 1;
      else if (c == "fz")
        e.draft_component = 2;
      else
        return DataError(fmt::format("{}: draft_column: expected Fx, Fy or Fz, found '{}'", e.where,
                                     t.cell(r, *comp_col)));
    }
    if (sign_col) {
      SOILBIN_ASSIGN_OR_RETURN(e.draft_sign, t.NumberOr(r, *sign_col, -1.0));
      if (e.draft_sign != 1.0 && e.draft_sign != -1.0)
        return DataError(fmt::format("{}: draft_sign: expected +1 or -1, found '{}'", e.where,
                                     t.cell(r, *sign_col)));
    }
    if (geom_col) e.geometry = std::string(Trim(t.cell(r, *geom_col)));
    for (std::size_t c : factor_cols) {
      SOILBIN_ASSIGN_OR_RETURN(const double v, t.Number(r, c));
      e.factors.push_back(std::string(Trim(t.cell(r, c))));
      e.factor_values.push_back(v);
    }
    for (std::size_t c : extra_cols) {
      const std::string v(Trim(t.cell(r, c)));
      if (!v.empty()) SOILBIN_RETURN_IF_ERROR(t.Number(r, c).status());
      e.extra.push_back(v);
    }
    list.entries.push_back(std::move(e));
  }
  if (list.entries.empty()) return DataError(path.string() + ": no traces listed");
  return list;
}

TraceRecord AnalyzeTrace(const TraceEntry& entry, const DraftOptions& options) {
  TraceRecord rec;
  rec.entry = &entry;
  Result<io::DemForceTrace> trace = DataError("unread");
  if (entry.format == TraceFormat::kSoilbin) {
    trace = ReadSoilbinForces(entry);
  } else {
    io::DemTraceReadOptions ro;
    ro.format = entry.format == TraceFormat::kEdem       ? io::DemTraceFormat::kEdemCsv
                : entry.format == TraceFormat::kLiggghts ? io::DemTraceFormat::kLiggghtsAveTime
                                                         : io::DemTraceFormat::kPlainCsv;
    ro.timestep_s = entry.timestep_s;
    ro.step_origin = entry.step_origin;
    trace = io::ReadDemTrace(entry.path, ro);
  }
  if (!trace.ok()) {
    rec.status = trace.status();
    return rec;
  }
  const std::vector<double>& component = entry.draft_component == 0   ? trace->fx_n
                                         : entry.draft_component == 1 ? trace->fy_n
                                                                      : trace->fz_n;
  rec.time_s = trace->time_s;
  rec.draft_n.reserve(component.size());
  for (double f : component) rec.draft_n.push_back(entry.draft_sign * f);
  for (double f : rec.draft_n) {
    if (!std::isfinite(f)) {
      rec.status = DataError(fmt::format("{}: the draft component ({}) has missing values",
                                         entry.path.string(), "xyz"[entry.draft_component]));
      return rec;
    }
  }
  auto steady = FindSteadyDraft(rec.time_s, rec.draft_n, options);
  if (!steady.ok()) {
    rec.status = steady.status().WithContext(entry.path.string());
    return rec;
  }
  rec.steady = std::move(*steady);
  if (!rec.steady.found)
    rec.status =
        DataError(fmt::format("{}: no steady window: {}", entry.path.string(), rec.steady.reason));
  return rec;
}

std::string SimulationTableCsv(const TraceList& list, const std::vector<TraceRecord>& records) {
  std::vector<std::string> header = list.factor_names;
  header.insert(header.end(), {"draft_N", "draft_N_sd", "draft_N_n"});
  for (const auto& x : list.extra_names) header.push_back(x);
  // Conditions in the order of their first trace.
  std::vector<std::vector<double>> keys;
  std::vector<std::vector<const TraceRecord*>> groups;
  for (const auto& r : records) {
    if (!r.status.ok()) continue;
    std::size_t g = 0;
    while (g < keys.size() && keys[g] != r.entry->factor_values) ++g;
    if (g == keys.size()) {
      keys.push_back(r.entry->factor_values);
      groups.emplace_back();
    }
    groups[g].push_back(&r);
  }
  std::vector<std::vector<std::string>> rows;
  for (std::size_t g = 0; g < keys.size(); ++g) {
    std::vector<std::string> row;
    for (double v : keys[g]) row.push_back(FormatDoubleRoundTrip(v));
    const auto& members = groups[g];
    double sum = 0;
    for (const auto* m : members) sum += m->steady.mean;
    const double n = static_cast<double>(members.size());
    const double mean = sum / n;
    double ss = 0;
    for (const auto* m : members) ss += (m->steady.mean - mean) * (m->steady.mean - mean);
    row.push_back(FormatDoubleRoundTrip(mean));
    row.push_back(members.size() > 1 ? FormatDoubleRoundTrip(std::sqrt(ss / (n - 1))) : "");
    row.push_back(std::to_string(members.size()));
    for (std::size_t x = 0; x < list.extra_names.size(); ++x) {
      double s = 0;
      int k = 0;
      for (const auto* m : members) {
        if (m->entry->extra[x].empty()) continue;
        s += *ParseDouble(m->entry->extra[x]);
        ++k;
      }
      row.push_back(k > 0 ? FormatDoubleRoundTrip(s / k) : "");
    }
    rows.push_back(std::move(row));
  }
  return io::FormatCsv(header, rows);
}

std::string TraceRunsCsv(const TraceList& list, const std::vector<TraceRecord>& records) {
  std::vector<std::string> header = list.factor_names;
  header.insert(header.end(), {"file", "format", "status", "reason", "samples", "draft_N",
                               "draft_N_sd", "window_start_s", "window_end_s"});
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : records) {
    std::vector<std::string> row = r.entry->factors;
    const bool ok = r.status.ok();
    row.insert(row.end(), {r.entry->file, ToString(r.entry->format), ok ? "ok" : "error",
                           ok ? "" : r.status.message(), std::to_string(r.time_s.size()),
                           ok ? FormatDoubleRoundTrip(r.steady.mean) : "",
                           ok ? FormatDoubleRoundTrip(r.steady.sd) : "",
                           ok ? FormatDoubleRoundTrip(r.steady.start_s) : "",
                           ok ? FormatDoubleRoundTrip(r.steady.end_s) : ""});
    rows.push_back(std::move(row));
  }
  return io::FormatCsv(header, rows);
}

}  // namespace soilbin::draft
