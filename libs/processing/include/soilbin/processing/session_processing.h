// Processing of one lab session (soilbin-session process): every run of a session manifest
// (docs/session-manifest.md) through the draft pipeline (libs/draft: tare, steady window, steady
// mean) and the rupture pipeline (libs/imaging: board calibration, rectification, profile,
// rupture area), runs in parallel, then per condition (speed, depth) the mean, the replicate SD
// (n - 1 denominator) and n of every response over the runs that succeeded:
//   mean = (1/n) sum x_j,   SD = sqrt( sum (x_j - mean)^2 / (n - 1) ),  SD undefined for n = 1.
//
// Outputs, in a folder that `soilbin-archive add` files as it is (archive/processed_session.h):
//   session.yaml      the manifest, copied byte for byte
//   runs.csv          one row per manifest run: status ok / failed / excluded, note, responses
//                     draft_N, vertical_N, lateral_N (when the manifest names those channels)
//                     and rupture_mm2 (when any run has frames; the mean over the run's frames)
//   conditions.csv    speed_mm_s, depth_mm and R_mean, R_sd, R_n per response R
//   provenance.json   soilbin version and git commit, time, settings, SHA-256 of every input
//   figures/          per run <id>_draft.svg (trace, running average, band, steady window),
//                     replicates.svg (replicate scatter per condition)
//   overlays/         per frame <id>_<k>.jpg (the photograph with markers, profile and rupture)
//   report.html       one self-contained report (report_html.h)
//
// A run fails when its log or any of its frames fails (the first reason is its note); the others
// are still processed. Nothing in the session folder is written. Every table is a deterministic
// function of the inputs and the settings: re-processing an unchanged session gives byte-identical
// runs.csv and conditions.csv whatever the number of jobs (provenance.json carries the time).
#ifndef SOILBIN_PROCESSING_SESSION_PROCESSING_H_
#define SOILBIN_PROCESSING_SESSION_PROCESSING_H_

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "soilbin/archive/processed_session.h"
#include "soilbin/core/status.h"
#include "soilbin/draft/pipeline.h"
#include "soilbin/imaging/frame.h"
#include "soilbin/session/manifest.h"

namespace soilbin::processing {

struct ProcessOptions {
  int jobs = 1;                  // Runs analysed at once (worker threads).
  bool figures = true;           // Render the per-run and replicate figures (gnuplot, SVG).
  bool overlays = true;          // Write the frame overlays and put thumbnails in the report.
  bool report = true;            // Write report.html.
  bool progress = true;          // A ProgressBar on stderr (drawn only on a terminal).
  int overlay_width_px = 800;    // Overlay JPEGs in overlays/.
  int thumbnail_width_px = 320;  // Thumbnails inside the report.
  std::string processed_at;      // ISO 8601 UTC for provenance.json; "" = now.
  // Overrides of the steady-state definition (docs/steady-state.md); the defaults are
  // libs/signal's.
  signal::SteadyStateOptions steady;
  // Rectified grid of the frame pipeline (2 = 0.5 mm pixels).
  double px_per_mm = 2.0;

  bool IsValid(std::string* error) const;
};

enum class ProblemSeverity { kWarning, kError };
const char* ToString(ProblemSeverity s);  // "warning", "error".

// Everything worth a reader's attention: manifest issues, failed logs and frames, duplicate ids,
// single-replicate conditions, draft outliers.
struct Problem {
  ProblemSeverity severity = ProblemSeverity::kWarning;
  std::string where;   // "session.yaml:14:7", "logs/v400-d150-r2.txt", "runs[3]".
  std::string run_id;  // "" for the whole session.
  std::string message;
  std::string ToString() const;  // "error: logs/x.txt: v400-d150-r2: message".
};

struct FrameOutcome {
  std::filesystem::path path;
  std::string file;  // Relative to the session folder.
  Status status;     // OK or why it failed (names the file).
  std::optional<double> area_mm2, width_mm, depth_mm;
  std::string overlay_file;    // Relative to the output folder ("overlays/<id>_1.jpg").
  std::string thumbnail_jpeg;  // Bytes of the report thumbnail (empty when off or failed).
  double seconds = 0.0;
};

struct RunOutcome {
  int manifest_index = -1;
  std::string id;
  double speed_mm_s = 0.0, depth_mm = 0.0;
  int replicate = 1;
  archive::RunStatus status = archive::RunStatus::kOk;
  std::string note;
  std::optional<draft::RunRecord> draft;  // Absent when the log was not analysed.
  std::vector<FrameOutcome> frames;
  std::optional<double> draft_n, vertical_n, lateral_n, rupture_mm2;
  std::string figure_file;  // "figures/<id>_draft.svg" when rendered.
  double seconds = 0.0;
};

struct ConditionOutcome {
  double speed_mm_s = 0.0, depth_mm = 0.0;
  int runs = 0;  // Manifest runs at the condition (excluded and failed included).
  archive::ConditionResult result;  // The statistics written to conditions.csv.
};

struct SessionSummary {
  session::SessionManifest manifest;
  std::filesystem::path out_dir;
  std::vector<std::string> responses;  // Column order of runs.csv.
  std::vector<RunOutcome> runs;        // Manifest order (later duplicate ids left out).
  std::vector<ConditionOutcome> conditions;
  std::vector<Problem> problems;
  archive::Provenance provenance;
  std::vector<std::filesystem::path> written;  // Every output file.
  int ok = 0, failed = 0, excluded = 0;
  double seconds = 0.0;
};

// The draft and frame settings a manifest's acquisition block implies (channels, signs, units,
// expected rate, tare rule, marker layout), with `options`' overrides.
Result<draft::DraftOptions> DraftOptionsFor(const session::SessionManifest& manifest,
                                            const ProcessOptions& options);
Result<imaging::FrameOptions> FrameOptionsFor(const session::SessionManifest& manifest,
                                              const ProcessOptions& options);

// Loads `session` (a folder with session.yaml, or the manifest file itself) and checks it; an error
// is a manifest that does not load (YAML syntax, schema). Issues are in the manifest.
Result<session::SessionManifest> LoadSession(const std::filesystem::path& session);

// Processes the session into `out_dir` (created; must not be inside the session folder). Errors
// are those that stop everything (the manifest does not load, the output cannot be written, bad
// options); failed runs are not errors: see SessionSummary::failed and ::problems.
Result<SessionSummary> ProcessSession(const std::filesystem::path& session,
                                      const std::filesystem::path& out_dir,
                                      const ProcessOptions& options = {});

// The settings recorded in provenance.json (compact JSON object).
std::string SettingsJson(const session::SessionManifest& manifest, const ProcessOptions& options);

}  // namespace soilbin::processing

#endif  // SOILBIN_PROCESSING_SESSION_PROCESSING_H_
