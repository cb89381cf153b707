#include "soilbin/archive/processed_session.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "schemas/session_conditions_schema.h"
#include "schemas/session_runs_schema.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/sha256.h"
#include "soilbin/core/strings.h"
#include "soilbin/core/text_position.h"
#include "soilbin/core/version.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/io/table_schema.h"

namespace soilbin::archive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::set<std::string> kFixedRunColumns = {"run_id",    "speed_mm_s", "depth_mm",
                                                "replicate", "status",     "note"};

std::string FormatOptional(const std::optional<double>& v) {
  return v ? FormatDoubleRoundTrip(*v) : std::string();
}

Result<io::CsvTable> ReadValidated(const fs::path& path, std::string_view schema_json,
                                   const char* schema_name) {
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable table, io::ReadCsvFile(path));
  SOILBIN_ASSIGN_OR_RETURN(io::TableSchema schema, io::ParseTableSchema(schema_json, schema_name));
  // A response (draft_N, rupture_mm2, ... with its _mean/_sd/_n) is optional as a whole: a
  // session processed without photographs has no rupture columns at all. Where any column of a
  // response is there, the schema checks all of them; the required columns stay mandatory.
  const auto base_of = [](std::string name) {
    for (const char* suffix : {"_mean", "_sd", "_n"}) {
      const std::string s(suffix);
      if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
        return name.substr(0, name.size() - s.size());
    }
    return name;
  };
  std::erase_if(schema.fields, [&](const io::FieldSchema& f) {
    if (f.required || f.name == "note") return false;
    const std::string base = base_of(f.name);
    for (const char* suffix : {"", "_mean", "_sd", "_n"})
      if (table.HasColumn(base + suffix)) return false;
    return true;
  });
  SOILBIN_RETURN_IF_ERROR(io::ValidateTable(table, schema));
  return table;
}

Result<std::vector<RunResult>> ParseRuns(const io::CsvTable& t,
                                         std::vector<std::string>* responses) {
  std::vector<std::size_t> response_columns;
  for (std::size_t c = 0; c < t.num_columns(); ++c) {
    if (kFixedRunColumns.count(t.header()[c])) continue;
    if (t.header()[c].find('_') == std::string::npos)
      return ParseError(
          fmt::format("{}:1:{} '{}': a response column must carry its unit after "
                      "an underscore (e.g. draft_N)",
                      t.source(), c + 1, t.header()[c]));
    responses->push_back(t.header()[c]);
    response_columns.push_back(c);
  }
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t id_col, t.ColumnIndex("run_id"));
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t speed_col, t.ColumnIndex("speed_mm_s"));
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t depth_col, t.ColumnIndex("depth_mm"));
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t rep_col, t.ColumnIndex("replicate"));
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t status_col, t.ColumnIndex("status"));
  // -1 when the table has no note column.
  const long note_col = t.HasColumn("note") ? static_cast<long>(*t.ColumnIndex("note")) : -1;
  std::vector<RunResult> runs;
  for (std::size_t r = 0; r < t.num_rows(); ++r) {
    RunResult run;
    run.run_id = std::string(Trim(t.cell(r, id_col)));
    SOILBIN_ASSIGN_OR_RETURN(run.speed_mm_s, t.Number(r, speed_col));
    SOILBIN_ASSIGN_OR_RETURN(run.depth_mm, t.Number(r, depth_col));
    SOILBIN_ASSIGN_OR_RETURN(const double rep, t.Number(r, rep_col));
    run.replicate = static_cast<int>(rep);
    SOILBIN_ASSIGN_OR_RETURN(run.status, RunStatusFromString(Trim(t.cell(r, status_col))));
    if (note_col >= 0) run.note = t.cell(r, static_cast<std::size_t>(note_col));
    for (std::size_t k = 0; k < response_columns.size(); ++k) {
      const std::size_t c = response_columns[k];
      ResponseValue v{(*responses)[k], std::nullopt};
      if (!Trim(t.cell(r, c)).empty()) {
        SOILBIN_ASSIGN_OR_RETURN(const double x, t.Number(r, c));
        if (!std::isfinite(x))
          return DataError(
              fmt::format("{}:{}:{} '{}': {}, expected a finite value or an empty cell", t.source(),
                          t.line_of_row(r), c + 1, t.header()[c], t.cell(r, c)));
        v.value = x;
      }
      run.values.push_back(std::move(v));
    }
    runs.push_back(std::move(run));
  }
  return runs;
}

Result<std::vector<ConditionResult>> ParseConditions(const io::CsvTable& t,
                                                     std::vector<std::string>* responses) {
  struct Columns {
    std::string response;
    std::size_t mean;
    std::optional<std::size_t> sd;
    std::size_t n;
  };
  std::vector<Columns> columns;
  std::set<std::string> used = {"speed_mm_s", "depth_mm"};
  for (std::size_t c = 0; c < t.num_columns(); ++c) {
    const std::string& h = t.header()[c];
    if (!EndsWith(h, "_mean")) continue;
    Columns col{h.substr(0, h.size() - 5), c, std::nullopt, 0};
    used.insert(h);
    if (t.HasColumn(col.response + "_sd")) {
      col.sd = *t.ColumnIndex(col.response + "_sd");
      used.insert(col.response + "_sd");
    }
    if (!t.HasColumn(col.response + "_n"))
      return NotFoundError(
          fmt::format("{}:1: '{}' has no count column '{}_n', expected R_mean, "
                      "R_sd and R_n for every response R",
                      t.source(), h, col.response));
    col.n = *t.ColumnIndex(col.response + "_n");
    used.insert(col.response + "_n");
    columns.push_back(col);
    responses->push_back(col.response);
  }
  for (std::size_t c = 0; c < t.num_columns(); ++c)
    if (!used.count(t.header()[c]))
      return ParseError(
          fmt::format("{}:1:{} '{}': unexpected column, expected speed_mm_s, "
                      "depth_mm and R_mean, R_sd, R_n per response R",
                      t.source(), c + 1, t.header()[c]));
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t speed_col, t.ColumnIndex("speed_mm_s"));
  SOILBIN_ASSIGN_OR_RETURN(const std::size_t depth_col, t.ColumnIndex("depth_mm"));
  std::vector<ConditionResult> out;
  for (std::size_t r = 0; r < t.num_rows(); ++r) {
    ConditionResult cond;
    SOILBIN_ASSIGN_OR_RETURN(cond.speed_mm_s, t.Number(r, speed_col));
    SOILBIN_ASSIGN_OR_RETURN(cond.depth_mm, t.Number(r, depth_col));
    for (const auto& col : columns) {
      SOILBIN_ASSIGN_OR_RETURN(const double n, t.NumberOr(r, col.n, 0.0));
      const auto where = [&](std::size_t c) {
        return fmt::format("{}:{}:{} '{}'", t.source(), t.line_of_row(r), c + 1, t.header()[c]);
      };
      if (n != std::floor(n) || n < 0)
        return DataError(fmt::format("{}: {}, expected a count >= 0", where(col.n), n));
      if (n == 0) {
        if (!Trim(t.cell(r, col.mean)).empty())
          return DataError(fmt::format("{}: a mean with {}_n = 0, expected an empty cell",
                                       where(col.mean), col.response));
        continue;
      }
      ResponseStats s;
      s.response = col.response;
      s.n = static_cast<int>(n);
      if (Trim(t.cell(r, col.mean)).empty())
        return DataError(
            fmt::format("{}: empty, expected the mean of {} replicate(s)", where(col.mean), s.n));
      SOILBIN_ASSIGN_OR_RETURN(s.mean, t.Number(r, col.mean));
      if (col.sd && !Trim(t.cell(r, *col.sd)).empty()) {
        SOILBIN_ASSIGN_OR_RETURN(const double sd, t.Number(r, *col.sd));
        if (s.n == 1 && sd != 0.0)
          return DataError(
              fmt::format("{}: {} with n = 1, expected an empty cell (no replicate "
                          "SD from one run)",
                          where(*col.sd), t.cell(r, *col.sd)));
        if (s.n > 1) s.sd = sd;
      } else if (s.n > 1) {
        return DataError(fmt::format("{}: empty, expected the SD of {} replicates",
                                     col.sd ? where(*col.sd) : where(col.mean), s.n));
      }
      if (!std::isfinite(s.mean) || (s.sd && !std::isfinite(*s.sd)))
        return DataError(fmt::format("{}: expected finite values", where(col.mean)));
      cond.stats.push_back(std::move(s));
    }
    out.push_back(std::move(cond));
  }
  return out;
}

// Cross-checks the tables with the manifest (see the header).
Status CrossCheck(const ProcessedSession& s, const io::CsvTable& runs_table,
                  const io::CsvTable& conditions_table) {
  const auto& m = s.manifest;
  std::map<std::string, std::size_t> manifest_index;
  for (std::size_t i = 0; i < m.runs.size(); ++i) manifest_index.emplace(m.runs[i].id, i);
  std::set<std::string> seen;
  const std::string manifest_name = m.path.string();
  for (std::size_t r = 0; r < s.runs.size(); ++r) {
    const RunResult& run = s.runs[r];
    const std::string where = runs_table.Where(r);
    const auto it = manifest_index.find(run.run_id);
    if (it == manifest_index.end())
      return DataError(
          fmt::format("{}: run '{}' is not in the manifest {}", where, run.run_id, manifest_name));
    seen.insert(run.run_id);
    const session::RunEntry& e = m.runs[it->second];
    const auto differs = [&](const char* what, double got, double want) {
      return DataError(fmt::format("{}: run '{}' has {} {}, the manifest ({}:{}) says {}", where,
                                   run.run_id, what, FormatDoubleRoundTrip(got), manifest_name,
                                   e.line, FormatDoubleRoundTrip(want)));
    };
    if (run.speed_mm_s != e.speed_mm_s) return differs("speed_mm_s", run.speed_mm_s, e.speed_mm_s);
    if (run.depth_mm != e.depth_mm) return differs("depth_mm", run.depth_mm, e.depth_mm);
    if (run.replicate != e.replicate) return differs("replicate", run.replicate, e.replicate);
    if (e.exclude && run.status != RunStatus::kExcluded)
      return DataError(fmt::format(
          "{}: run '{}' has status {}, but the manifest ({}:{}) excludes "
          "it ({}): expected status excluded",
          where, run.run_id, ToString(run.status), manifest_name, e.line, e.exclude_reason));
  }
  std::vector<std::string> missing;
  for (const auto& e : m.runs)
    if (!seen.count(e.id)) missing.push_back(e.id);
  if (!missing.empty())
    return DataError(fmt::format("{}: {} manifest run(s) have no row: {}", runs_table.source(),
                                 missing.size(), fmt::join(missing, ", ")));
  for (std::size_t r = 0; r < s.conditions.size(); ++r) {
    const ConditionResult& c = s.conditions[r];
    int ok_runs = 0;
    bool in_manifest = false;
    for (const auto& run : s.runs) {
      if (run.speed_mm_s != c.speed_mm_s || run.depth_mm != c.depth_mm) continue;
      in_manifest = true;
      if (run.status == RunStatus::kOk) ++ok_runs;
    }
    if (!in_manifest)
      return DataError(
          fmt::format("{}: condition speed {} mm/s, depth {} mm has no run in the "
                      "manifest",
                      conditions_table.Where(r), FormatDoubleRoundTrip(c.speed_mm_s),
                      FormatDoubleRoundTrip(c.depth_mm)));
    for (const auto& st : c.stats)
      if (st.n > ok_runs)
        return DataError(
            fmt::format("{}: {}_n = {}, but only {} run(s) at speed {} mm/s, depth "
                        "{} mm have status ok",
                        conditions_table.Where(r), st.response, st.n, ok_runs,
                        FormatDoubleRoundTrip(c.speed_mm_s), FormatDoubleRoundTrip(c.depth_mm)));
  }
  for (const auto& input : s.provenance.inputs)
    if (input.path == kManifestFile && input.sha256 != s.manifest_sha256)
      return DataError(fmt::format(
          "{}: the recorded SHA-256 of {} ({}) does not match the copy "
          "in the folder ({}): the manifest was edited after processing",
          (s.folder / kProvenanceFile).string(), kManifestFile, input.sha256, s.manifest_sha256));
  return Status::Ok();
}

}  // namespace

std::string_view RunsTableSchemaJson() { return schemas::kSessionRunsSchema; }
std::string_view ConditionsTableSchemaJson() { return schemas::kSessionConditionsSchema; }

const char* ToString(RunStatus s) {
  switch (s) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kExcluded:
      return "excluded";
  }
  return "?";
}

Result<RunStatus> RunStatusFromString(std::string_view s) {
  for (auto v : {RunStatus::kOk, RunStatus::kFailed, RunStatus::kExcluded})
    if (s == ToString(v)) return v;
  return InvalidArgumentError(
      fmt::format("unknown run status '{}', expected ok, failed or excluded", s));
}

Result<Provenance> ParseProvenanceJson(std::string_view text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    return ParseError(
        fmt::format("{}: JSON syntax error at byte {}: {}", source, e.byte, e.what()));
  } catch (const json::exception& e) {  // out_of_range.406: a number past the double range.
    return ParseError(
        fmt::format("{}{}: invalid JSON ({}): expected the provenance.json that "
                    "soilbin-session process writes",
                    source, WhereQuotedTokenIs(text, e.what()), e.what()));
  }
  if (!doc.is_object()) return ParseError(source + ": expected a JSON object");
  Provenance p;
  const auto text_field = [&](const char* key, bool required, std::string* out) -> Status {
    if (!doc.contains(key)) {
      if (required) return ParseError(fmt::format("{}: missing required key '{}'", source, key));
      return Status::Ok();
    }
    if (!doc[key].is_string())
      return ParseError(
          fmt::format("{}: {}: expected a string, found {}", source, key, doc[key].dump()));
    *out = doc[key].get<std::string>();
    return Status::Ok();
  };
  SOILBIN_RETURN_IF_ERROR(text_field("soilbin_version", true, &p.soilbin_version));
  SOILBIN_RETURN_IF_ERROR(text_field("git_commit", false, &p.git_commit));
  SOILBIN_RETURN_IF_ERROR(text_field("processed_at", false, &p.processed_at));
  if (!doc.contains("settings") || !doc["settings"].is_object())
    return ParseError(
        fmt::format("{}: settings: expected a JSON object of the settings used", source));
  p.settings_json = doc["settings"].dump();
  if (!doc.contains("inputs") || !doc["inputs"].is_array())
    return ParseError(
        fmt::format("{}: inputs: expected a list of {{\"path\", \"sha256\"}}", source));
  std::set<std::string> paths;
  for (std::size_t i = 0; i < doc["inputs"].size(); ++i) {
    const json& e = doc["inputs"][i];
    const std::string key = fmt::format("inputs[{}]", i);
    if (!e.is_object() || !e.contains("path") || !e["path"].is_string() || !e.contains("sha256") ||
        !e["sha256"].is_string())
      return ParseError(
          fmt::format("{}: {}: expected {{\"path\": text, \"sha256\": text}}, found {}", source,
                      key, e.dump()));
    InputFile f{e["path"].get<std::string>(), e["sha256"].get<std::string>()};
    if (!IsSha256Hex(f.sha256))
      return ParseError(fmt::format("{}: {}.sha256: expected 64 lowercase hex digits, found '{}'",
                                    source, key, f.sha256));
    if (!paths.insert(f.path).second)
      return ParseError(fmt::format("{}: {}.path: '{}' is listed twice", source, key, f.path));
    p.inputs.push_back(std::move(f));
  }
  return p;
}

std::string FormatProvenanceJson(const Provenance& p) {
  json doc = json::object();
  doc["soilbin_version"] = p.soilbin_version;
  doc["git_commit"] = p.git_commit;
  doc["processed_at"] = p.processed_at;
  doc["settings"] = json::parse(p.settings_json.empty() ? "{}" : p.settings_json);
  doc["inputs"] = json::array();
  for (const auto& f : p.inputs) doc["inputs"].push_back({{"path", f.path}, {"sha256", f.sha256}});
  return doc.dump(2) + "\n";
}

std::string FormatRunsCsv(const std::vector<std::string>& responses,
                          const std::vector<RunResult>& runs) {
  std::vector<std::string> header = {"run_id",    "speed_mm_s", "depth_mm",
                                     "replicate", "status",     "note"};
  header.insert(header.end(), responses.begin(), responses.end());
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : runs) {
    std::vector<std::string> row = {r.run_id,
                                    FormatDoubleRoundTrip(r.speed_mm_s),
                                    FormatDoubleRoundTrip(r.depth_mm),
                                    std::to_string(r.replicate),
                                    ToString(r.status),
                                    r.note};
    for (const auto& name : responses) {
      std::optional<double> v;
      for (const auto& x : r.values)
        if (x.response == name) v = x.value;
      row.push_back(FormatOptional(v));
    }
    rows.push_back(std::move(row));
  }
  return io::FormatCsv(header, rows);
}

std::string FormatConditionsCsv(const std::vector<std::string>& responses,
                                const std::vector<ConditionResult>& conditions) {
  std::vector<std::string> header = {"speed_mm_s", "depth_mm"};
  for (const auto& r : responses) {
    header.push_back(r + "_mean");
    header.push_back(r + "_sd");
    header.push_back(r + "_n");
  }
  std::vector<std::vector<std::string>> rows;
  for (const auto& c : conditions) {
    std::vector<std::string> row = {FormatDoubleRoundTrip(c.speed_mm_s),
                                    FormatDoubleRoundTrip(c.depth_mm)};
    for (const auto& name : responses) {
      const ResponseStats* s = nullptr;
      for (const auto& x : c.stats)
        if (x.response == name) s = &x;
      row.push_back(s ? FormatDoubleRoundTrip(s->mean) : "");
      row.push_back(s ? FormatOptional(s->sd) : "");
      row.push_back(s ? std::to_string(s->n) : "0");
    }
    rows.push_back(std::move(row));
  }
  return io::FormatCsv(header, rows);
}

Status WriteProcessedSession(const fs::path& folder, std::string_view manifest_yaml,
                             const std::vector<std::string>& responses,
                             const std::vector<RunResult>& runs,
                             const std::vector<ConditionResult>& conditions,
                             const Provenance& provenance) {
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(folder / kManifestFile, manifest_yaml));
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(folder / kRunsFile, FormatRunsCsv(responses, runs)));
  SOILBIN_RETURN_IF_ERROR(
      WriteFileAtomically(folder / kConditionsFile, FormatConditionsCsv(responses, conditions)));
  return WriteFileAtomically(folder / kProvenanceFile, FormatProvenanceJson(provenance));
}

Result<Provenance> MakeProvenance(const session::SessionManifest& manifest,
                                  std::string_view settings_json, std::string processed_at) {
  Provenance p;
  p.soilbin_version = Version();
  p.git_commit = GitCommit();
  if (processed_at.empty()) {
    const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
    processed_at = buf;
  }
  p.processed_at = std::move(processed_at);
  try {
    const json settings =
        json::parse(settings_json.empty() ? std::string_view("{}") : settings_json);
    if (!settings.is_object())
      return InvalidArgumentError("provenance settings: expected a JSON object, found " +
                                  settings.dump());
    p.settings_json = settings.dump();
  } catch (const json::parse_error& e) {
    return InvalidArgumentError(std::string("provenance settings: JSON syntax error: ") + e.what());
  } catch (const json::exception& e) {  // out_of_range.406: a number past the double range.
    return InvalidArgumentError(std::string("provenance settings: invalid JSON: ") + e.what());
  }
  std::vector<fs::path> files = {manifest.path};
  if (!manifest.acquisition.tare.zero_file.empty())
    files.push_back(manifest.acquisition.tare.zero_file);
  for (const auto& run : manifest.runs) {
    files.push_back(run.log);
    files.insert(files.end(), run.frames.begin(), run.frames.end());
    if (!run.video.empty()) files.push_back(run.video);
  }
  std::map<std::string, std::string> digests;
  for (const auto& f : files) {
    std::error_code ec;
    if (!fs::is_regular_file(f, ec)) continue;
    const std::string relative = f.lexically_relative(manifest.dir).generic_string();
    if (digests.count(relative)) continue;
    SOILBIN_ASSIGN_OR_RETURN(digests[relative], Sha256File(f));
  }
  for (auto& [path, digest] : digests) p.inputs.push_back({path, digest});
  return p;
}

Result<ProcessedSession> LoadProcessedSession(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    return NotFoundError(
        fmt::format("{}: not a folder, expected a processed-session folder with "
                    "{}, {}, {} and {}",
                    folder.string(), kManifestFile, kRunsFile, kConditionsFile, kProvenanceFile));
  for (const char* name : {kManifestFile, kRunsFile, kConditionsFile, kProvenanceFile})
    if (!fs::is_regular_file(folder / name, ec))
      return NotFoundError(fmt::format(
          "{}: no {}, expected {}, {}, {} and {} (see "
          "docs/soilbin-archive.md)",
          folder.string(), name, kManifestFile, kRunsFile, kConditionsFile, kProvenanceFile));
  ProcessedSession s;
  s.folder = folder;
  SOILBIN_ASSIGN_OR_RETURN(s.manifest_yaml, ReadFileToString(folder / kManifestFile));
  s.manifest_sha256 = Sha256Hex(s.manifest_yaml);
  session::ManifestLoadOptions manifest_options;
  manifest_options.check_files = false;  // The raw logs and frames stay in the session folder.
  SOILBIN_ASSIGN_OR_RETURN(
      s.manifest,
      session::ParseSessionManifest(s.manifest_yaml, folder / kManifestFile, manifest_options));
  for (const auto& issue : s.manifest.issues)
    if (issue.severity == session::IssueSeverity::kError) return DataError(issue.ToString());

  SOILBIN_ASSIGN_OR_RETURN(
      const io::CsvTable runs_table,
      ReadValidated(folder / kRunsFile, RunsTableSchemaJson(), "session_runs.schema.json"));
  SOILBIN_ASSIGN_OR_RETURN(s.runs, ParseRuns(runs_table, &s.responses));
  SOILBIN_ASSIGN_OR_RETURN(const io::CsvTable conditions_table,
                           ReadValidated(folder / kConditionsFile, ConditionsTableSchemaJson(),
                                         "session_conditions.schema.json"));
  std::vector<std::string> condition_responses;
  SOILBIN_ASSIGN_OR_RETURN(s.conditions, ParseConditions(conditions_table, &condition_responses));
  for (const auto& r : condition_responses)
    if (std::find(s.responses.begin(), s.responses.end(), r) == s.responses.end())
      return DataError(fmt::format("{}:1: response '{}' has no column in {}",
                                   conditions_table.source(), r, kRunsFile));
  SOILBIN_ASSIGN_OR_RETURN(const std::string provenance_text,
                           ReadFileToString(folder / kProvenanceFile));
  SOILBIN_ASSIGN_OR_RETURN(
      s.provenance, ParseProvenanceJson(provenance_text, (folder / kProvenanceFile).string()));
  SOILBIN_RETURN_IF_ERROR(CrossCheck(s, runs_table, conditions_table));
  return s;
}

}  // namespace soilbin::archive
