#include "soilbin/archive/commands.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>

#include "soilbin/archive/processed_session.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
#include "soilbin/core/version.h"
#include "soilbin/io/csv_table.h"

namespace soilbin::archive {
namespace {

// Writes machine-readable output to `output` (atomically) or, empty or "-", to stdout.
Status Emit(const std::string& output, const std::string& text) {
  if (output.empty() || output == "-") {
    std::cout << text;
    std::cout.flush();
    return std::cout ? Status::Ok() : IoError("stdout: write failed");
  }
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(output, text));
  LogInfo("wrote {}", output);
  return Status::Ok();
}

nlohmann::json OptJson(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Opens the archive read-write for add and remove (created if missing), read-only otherwise.
Result<Archive> OpenArchive(const ArchiveFlags& flags, bool writes) {
  if (!(flags.wait_s >= 0 && flags.wait_s <= 86400))
    return InvalidArgumentError(
        fmt::format("--wait-s {}: expected 0 to 86400 seconds", flags.wait_s));
  OpenOptions options;
  options.busy_timeout_ms = static_cast<int>(flags.wait_s * 1000.0);
  return Archive::Open(flags.archive, writes ? Archive::Mode::kReadWrite : Archive::Mode::kReadOnly,
                       options);
}

}  // namespace

std::string DefaultArchivePath() {
  const char* env = std::getenv("SOILBIN_ARCHIVE");
  return env && *env ? env : "soilbin-archive.sqlite";
}

const char* ToString(OutputFormat f) {
  return f == OutputFormat::kText ? "text" : f == OutputFormat::kCsv ? "csv" : "json";
}

Result<OutputFormat> OutputFormatFromString(std::string_view s) {
  for (auto f : {OutputFormat::kText, OutputFormat::kCsv, OutputFormat::kJson})
    if (s == ToString(f)) return f;
  return InvalidArgumentError(fmt::format("--format '{}': expected text, csv or json", s));
}

Result<OutputFormat> ExportFormatFromString(std::string_view s) {
  if (s == "text" || s == "csv") return OutputFormat::kCsv;
  return InvalidArgumentError(fmt::format("export: --format '{}': only csv is written", s));
}

Result<SessionFilter> BuildFilter(const FilterFlags& f) {
  SessionFilter filter;
  for (const auto& s : f.sessions)
    for (auto& id : SplitList(s)) filter.session_ids.push_back(id);
  filter.soil = f.soil;
  filter.tool = f.tool;
  filter.date_from = f.date_from;
  filter.date_to = f.date_to;
  const auto number = [](const std::string& flag, const std::string& text,
                         std::optional<double>* out) -> Status {
    if (text.empty()) return Status::Ok();
    const auto v = ParseDouble(text);
    if (!v) return InvalidArgumentError(fmt::format("--{} '{}': expected a number", flag, text));
    *out = *v;
    return Status::Ok();
  };
  SOILBIN_RETURN_IF_ERROR(number("speed", f.speed, &filter.speed_mm_s));
  SOILBIN_RETURN_IF_ERROR(number("depth", f.depth, &filter.depth_mm));
  std::string error;
  if (!filter.IsValid(&error)) return InvalidArgumentError(error);
  return filter;
}

std::string FormatSessionList(const std::vector<SessionSummary>& sessions, OutputFormat format) {
  const std::vector<std::string> header = {"session_id", "date",           "operator", "soil",
                                           "tool",       "runs",           "ok_runs",  "conditions",
                                           "added_at",   "soilbin_version"};
  std::vector<std::vector<std::string>> rows;
  for (const auto& s : sessions)
    rows.push_back({s.session_id, s.date, s.operator_name, s.soil, s.tool, std::to_string(s.runs),
                    std::to_string(s.ok_runs), std::to_string(s.conditions), s.added_at,
                    s.soilbin_version});
  std::string out;
  if (format == OutputFormat::kCsv) {
    out = io::FormatCsv(header, rows);
  } else if (format == OutputFormat::kJson) {
    nlohmann::json doc = nlohmann::json::array();
    for (const auto& s : sessions)
      doc.push_back({{"session_id", s.session_id},
                     {"date", s.date},
                     {"operator", s.operator_name},
                     {"soil", s.soil},
                     {"tool", s.tool},
                     {"runs", s.runs},
                     {"ok_runs", s.ok_runs},
                     {"conditions", s.conditions},
                     {"added_at", s.added_at},
                     {"soilbin_version", s.soilbin_version}});
    out = doc.dump(2) + "\n";
  } else {
    std::vector<std::size_t> width(header.size());
    for (std::size_t c = 0; c < header.size(); ++c) width[c] = header[c].size();
    for (const auto& r : rows)
      for (std::size_t c = 0; c < r.size(); ++c) width[c] = std::max(width[c], r[c].size());
    const auto line = [&](const std::vector<std::string>& cells) {
      std::string l;
      for (std::size_t c = 0; c < cells.size(); ++c)
        l += fmt::format("{:<{}}", cells[c], c + 1 < cells.size() ? width[c] + 2 : 0);
      return l + "\n";
    };
    out = line(header);
    for (const auto& r : rows) out += line(r);
  }
  return out;
}

std::string FormatSessionDetails(const SessionDetails& d, OutputFormat format) {
  const auto& i = d.info;
  if (format == OutputFormat::kJson) {
    nlohmann::json doc;
    doc["session"] = {{"id", i.id},
                      {"date", i.date},
                      {"operator", i.operator_name},
                      {"location", i.location},
                      {"notes", i.notes},
                      {"soil",
                       {{"name", i.soil.name},
                        {"texture", i.soil.texture},
                        {"moisture_pct", i.soil.moisture_pct},
                        {"bulk_density_mg_m3", i.soil.bulk_density_mg_m3},
                        {"cone_index_kpa", OptJson(i.soil.cone_index_kpa)}}},
                      {"tool",
                       {{"id", i.tool.id},
                        {"type", i.tool.type},
                        {"width_mm", i.tool.width_mm},
                        {"thickness_mm", OptJson(i.tool.thickness_mm)},
                        {"length_mm", OptJson(i.tool.length_mm)},
                        {"rake_angle_deg", OptJson(i.tool.rake_angle_deg)}}}};
    doc["added_at"] = d.summary.added_at;
    doc["source_folder"] = d.source_folder;
    doc["manifest_sha256"] = d.manifest_sha256;
    doc["responses"] = d.responses;
    doc["runs"] = nlohmann::json::array();
    for (const auto& r : d.runs) {
      nlohmann::json run = {{"run_id", r.run_id},           {"speed_mm_s", r.speed_mm_s},
                            {"depth_mm", r.depth_mm},       {"replicate", r.replicate},
                            {"status", ToString(r.status)}, {"note", r.note}};
      for (const auto& v : r.values) run[v.response] = OptJson(v.value);
      doc["runs"].push_back(std::move(run));
    }
    doc["conditions"] = nlohmann::json::array();
    for (const auto& c : d.conditions) {
      nlohmann::json cond = {{"speed_mm_s", c.speed_mm_s}, {"depth_mm", c.depth_mm}};
      for (const auto& s : c.stats) {
        cond[s.response + "_mean"] = s.mean;
        cond[s.response + "_sd"] = OptJson(s.sd);
        cond[s.response + "_n"] = s.n;
      }
      doc["conditions"].push_back(std::move(cond));
    }
    doc["provenance"] = {{"soilbin_version", d.provenance.soilbin_version},
                         {"git_commit", d.provenance.git_commit},
                         {"processed_at", d.provenance.processed_at},
                         {"settings", nlohmann::json::parse(d.provenance.settings_json)},
                         {"inputs", nlohmann::json::array()}};
    for (const auto& in : d.provenance.inputs)
      doc["provenance"]["inputs"].push_back({{"path", in.path}, {"sha256", in.sha256}});
    return doc.dump(2) + "\n";
  }
  std::string out;
  out += fmt::format("session     {}\ndate        {}\noperator    {}\n", i.id, i.date,
                     i.operator_name);
  if (!i.location.empty()) out += fmt::format("location    {}\n", i.location);
  out += fmt::format("soil        {}{}, moisture {} %, bulk density {} Mg/m3\n", i.soil.name,
                     i.soil.texture.empty() ? "" : " (" + i.soil.texture + ")",
                     FormatDoubleRoundTrip(i.soil.moisture_pct),
                     FormatDoubleRoundTrip(i.soil.bulk_density_mg_m3));
  out += fmt::format("tool        {}{}, width {} mm\n", i.tool.id,
                     i.tool.type.empty() ? "" : " (" + i.tool.type + ")",
                     FormatDoubleRoundTrip(i.tool.width_mm));
  out += fmt::format("runs        {} ({} ok)\nconditions  {}\n", d.summary.runs, d.summary.ok_runs,
                     d.summary.conditions);
  out += fmt::format(
      "processed   {} by soilbin {}{}\nadded       {} from {}\nmanifest    "
      "sha256 {}\ninputs      {} file digests\n",
      d.provenance.processed_at, d.provenance.soilbin_version,
      d.provenance.git_commit.empty() ? "" : " (git " + d.provenance.git_commit + ")",
      d.summary.added_at, d.source_folder, d.manifest_sha256, d.provenance.inputs.size());
  out += "\n";
  std::vector<std::string> header = {"speed_mm_s", "depth_mm"};
  for (const auto& r : d.responses) {
    header.push_back(r + "_mean");
    header.push_back(r + "_sd");
    header.push_back(r + "_n");
  }
  out += fmt::format("{}\n", fmt::join(header, "  "));
  for (const auto& c : d.conditions) {
    std::vector<std::string> cells = {FormatDoubleRoundTrip(c.speed_mm_s),
                                      FormatDoubleRoundTrip(c.depth_mm)};
    for (const auto& name : d.responses) {
      const ResponseStats* s = nullptr;
      for (const auto& x : c.stats)
        if (x.response == name) s = &x;
      cells.push_back(s ? fmt::format("{:.1f}", s->mean) : "");
      cells.push_back(s && s->sd ? fmt::format("{:.1f}", *s->sd) : "");
      cells.push_back(s ? std::to_string(s->n) : "0");
    }
    out += fmt::format("{}\n", fmt::join(cells, "  "));
  }
  for (const auto& r : d.runs)
    if (r.status != RunStatus::kOk)
      out += fmt::format("run {} {}: {}\n", r.run_id, ToString(r.status), r.note);
  return out;
}

Status RunAdd(const AddFlags& f) {
  SOILBIN_ASSIGN_OR_RETURN(Archive a, OpenArchive(f.archive, /*writes=*/true));
  if (f.folder.empty()) return InvalidArgumentError("add: missing the processed-session FOLDER");
  const auto start = std::chrono::steady_clock::now();
  SOILBIN_ASSIGN_OR_RETURN(const ProcessedSession s, LoadProcessedSession(f.folder));
  for (const auto& issue : s.manifest.issues) LogWarning("{}", issue.ToString());
  const double load_s = Seconds(start);
  AddOptions options;
  options.replace = f.replace;
  SOILBIN_ASSIGN_OR_RETURN(const AddSummary summary, a.AddSession(s, options));
  LogInfo(
      "{} session '{}' to {}: {} runs, {} run values, {} conditions, {} input digests (load "
      "{:.3f} s, write {:.3f} s)",
      summary.replaced ? "replaced" : "added", summary.session_id, a.path().string(), summary.runs,
      summary.run_values, summary.conditions, summary.inputs, load_s, Seconds(start) - load_s);
  return Status::Ok();
}

Status RunList(const ListFlags& f) {
  SOILBIN_ASSIGN_OR_RETURN(const Archive a, OpenArchive(f.archive, /*writes=*/false));
  SOILBIN_ASSIGN_OR_RETURN(const SessionFilter filter, BuildFilter(f.filter));
  SOILBIN_ASSIGN_OR_RETURN(const auto sessions, a.ListSessions(filter));
  const std::string out = FormatSessionList(sessions, f.format);
  LogInfo("{} session(s) in {}", sessions.size(), a.path().string());
  return Emit(f.output, out);
}

Status RunShow(const ShowFlags& f) {
  SOILBIN_ASSIGN_OR_RETURN(const Archive a, OpenArchive(f.archive, /*writes=*/false));
  if (f.session_id.empty()) return InvalidArgumentError("show: missing the SESSION_ID");
  if (f.format == OutputFormat::kCsv)
    return InvalidArgumentError(
        "show: --format csv is not available, use text or json (or "
        "export for the condition table)");
  SOILBIN_ASSIGN_OR_RETURN(const SessionDetails d, a.GetSession(f.session_id));
  return Emit(f.output, FormatSessionDetails(d, f.format));
}

Status RunExport(const ExportFlags& f) {
  SOILBIN_ASSIGN_OR_RETURN(const Archive a, OpenArchive(f.archive, /*writes=*/false));
  if (f.format == OutputFormat::kJson)
    return InvalidArgumentError("export: --format 'json': only csv is written");
  ExportOptions options;
  SOILBIN_ASSIGN_OR_RETURN(options.filter, BuildFilter(f.filter));
  options.responses = f.responses;
  SOILBIN_ASSIGN_OR_RETURN(const ConditionTable table, a.ExportConditions(options));
  const std::string comment = fmt::format(
      "Condition table exported by soilbin-archive ({}) from {}\nSessions: {}\nPer response R: "
      "R_mean, R_sd (replicate SD, n - 1), R_n; sessions sharing a condition are pooled",
      VersionString(), a.path().filename().string(), fmt::join(table.sessions, ", "));
  LogInfo("exported {} condition(s) of {} session(s)", table.rows.size(), table.sessions.size());
  return Emit(f.output, FormatConditionTableCsv(table, comment));
}

Status RunRemove(const RemoveFlags& f) {
  SOILBIN_ASSIGN_OR_RETURN(Archive a, OpenArchive(f.archive, /*writes=*/true));
  if (f.session_id.empty()) return InvalidArgumentError("remove: missing the SESSION_ID");
  if (!f.yes)
    return InvalidArgumentError(fmt::format(
        "remove: deleting session '{}' needs --yes (nothing was removed)", f.session_id));
  SOILBIN_RETURN_IF_ERROR(a.RemoveSession(f.session_id));
  LogInfo("removed session '{}' from {}", f.session_id, a.path().string());
  return Status::Ok();
}

Result<io::CsvTable> LoadExperimentTable(const std::string& path, const FilterFlags& filter,
                                         const std::vector<std::string>& responses) {
  SOILBIN_ASSIGN_OR_RETURN(Archive db, Archive::Open(path, Archive::Mode::kReadOnly));
  ExportOptions options;
  SOILBIN_ASSIGN_OR_RETURN(options.filter, BuildFilter(filter));
  options.responses = responses;
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  SOILBIN_ASSIGN_OR_RETURN(const ConditionTable table, db.ExportConditions(options));
  LogInfo("experiment side: {} condition(s) from {}", table.rows.size(), path);
  return io::ParseCsv(FormatConditionTableCsv(table, ""), path + " (archive export)");
}

}  // namespace soilbin::archive
