// A processed session: what `soilbin-session process` writes and `soilbin-archive add` files.
//
// Folder layout (docs/soilbin-archive.md):
//   session.yaml     the session manifest (docs/session-manifest.md), copied unchanged
//   runs.csv         one row per manifest run (data_schema/session_runs.schema.json)
//   conditions.csv   one row per condition (data_schema/session_conditions.schema.json)
//   provenance.json  soilbin version and git commit, processing time, settings, input SHA-256s
//
// runs.csv has the fixed columns run_id, speed_mm_s, depth_mm, replicate, status (ok, failed,
// excluded) and note; every other column is a response named with its unit after the last
// underscore (draft_N, rupture_mm2), empty where there is no value. conditions.csv has speed_mm_s,
// depth_mm and, per response R, R_mean, R_sd (replicate SD with the n - 1 denominator; empty when
// n = 1) and R_n: exactly the experiment table soilbin-validate reads. provenance.json:
//   {"soilbin_version": "0.1.0", "git_commit": "1a2b3c4", "processed_at": "2025-06-12T19:30:00Z",
//    "settings": {...any JSON object...},
//    "inputs": [{"path": "logs/v350-d100-r1.txt", "sha256": "<64 hex digits>"}, ...]}
//
// Loading validates the tables against the embedded schemas (io::ValidateTable) and cross-checks
// them with the manifest: every manifest run appears once in runs.csv with the same speed, depth
// and replicate, an excluded run has status "excluded", every condition is one of the manifest's
// and no R_n exceeds the runs with status ok at it; a provenance entry for session.yaml must match
// the copy's SHA-256. Errors name the file, line and column (or JSON key).
#ifndef SOILBIN_ARCHIVE_PROCESSED_SESSION_H_
#define SOILBIN_ARCHIVE_PROCESSED_SESSION_H_

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/session/manifest.h"

namespace soilbin::archive {

inline constexpr char kManifestFile[] = "session.yaml";
inline constexpr char kRunsFile[] = "runs.csv";
inline constexpr char kConditionsFile[] = "conditions.csv";
inline constexpr char kProvenanceFile[] = "provenance.json";

// The embedded copies of data_schema/session_runs.schema.json and session_conditions.schema.json.
std::string_view RunsTableSchemaJson();
std::string_view ConditionsTableSchemaJson();

enum class RunStatus { kOk, kFailed, kExcluded };
const char* ToString(RunStatus s);  // "ok", "failed", "excluded".
Result<RunStatus> RunStatusFromString(std::string_view s);

struct ResponseValue {
  std::string response;         // "draft_N".
  std::optional<double> value;  // Empty: no value (failed, excluded, not measured).
};

struct RunResult {
  std::string run_id;
  double speed_mm_s = 0.0;
  double depth_mm = 0.0;
  int replicate = 1;
  RunStatus status = RunStatus::kOk;
  std::string note;
  std::vector<ResponseValue> values;  // In the order of ProcessedSession::responses.
};

struct ResponseStats {
  std::string response;      // "draft_N".
  double mean = 0.0;         // Over the n replicates.
  std::optional<double> sd;  // Replicate SD (n - 1); empty when n = 1.
  int n = 0;
};

struct ConditionResult {
  double speed_mm_s = 0.0;
  double depth_mm = 0.0;
  std::vector<ResponseStats> stats;  // Responses with n >= 1 only.
};

struct InputFile {
  std::string path;    // As recorded (relative to the session folder).
  std::string sha256;  // 64 lowercase hex digits.
};

struct Provenance {
  std::string soilbin_version;
  std::string git_commit;
  std::string processed_at;          // ISO 8601 UTC.
  std::string settings_json = "{}";  // A JSON object, compact.
  std::vector<InputFile> inputs;
};

struct ProcessedSession {
  std::filesystem::path folder;
  session::SessionManifest manifest;
  std::string manifest_yaml;           // The manifest's text, stored in the archive.
  std::string manifest_sha256;         // Of manifest_yaml.
  std::vector<std::string> responses;  // Response names of runs.csv, in column order.
  std::vector<RunResult> runs;
  std::vector<ConditionResult> conditions;
  Provenance provenance;
};

// The provenance of processing `manifest`: this build's Version() and GitCommit(), `processed_at`
// (ISO 8601 UTC; empty: now), `settings_json` (a JSON object; an error names the parse problem),
// and the SHA-256 of the manifest file and of every file it names that exists (logs, frames,
// videos, the tare zero file), with paths relative to the manifest's folder, sorted by path. Files
// that do not exist are skipped: the manifest's issues already report them.
Result<Provenance> MakeProvenance(const session::SessionManifest& manifest,
                                  std::string_view settings_json, std::string processed_at = "");

Result<ProcessedSession> LoadProcessedSession(const std::filesystem::path& folder);

// The files as the archive reads them (LF line ends, numbers in round-trip form), for the session
// command to write.
std::string FormatRunsCsv(const std::vector<std::string>& responses,
                          const std::vector<RunResult>& runs);
std::string FormatConditionsCsv(const std::vector<std::string>& responses,
                                const std::vector<ConditionResult>& conditions);
std::string FormatProvenanceJson(const Provenance& provenance);
Result<Provenance> ParseProvenanceJson(std::string_view text, const std::string& source);

// Writes runs.csv, conditions.csv and provenance.json into `folder` atomically (each file), and
// copies `manifest_yaml` to session.yaml.
Status WriteProcessedSession(const std::filesystem::path& folder, std::string_view manifest_yaml,
                             const std::vector<std::string>& responses,
                             const std::vector<RunResult>& runs,
                             const std::vector<ConditionResult>& conditions,
                             const Provenance& provenance);

}  // namespace soilbin::archive

#endif  // SOILBIN_ARCHIVE_PROCESSED_SESSION_H_
