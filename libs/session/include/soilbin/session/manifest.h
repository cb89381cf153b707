// The session manifest: a human-written YAML file that describes one soil-bin lab session (who,
// when, which soil and tool, how the logs were acquired, and every run with its files).
//
// The format is defined by data_schema/session_manifest.schema.json (JSON Schema draft 7, embedded
// in the library) and documented, with a full example, in docs/session-manifest.md. Loading:
//   1. the YAML is parsed (yaml-cpp) into a JSON tree that remembers the line and column of every
//      node; plain scalars are typed by the YAML 1.2 core schema (null, true/false, integers,
//      floats), quoted scalars are always strings; a key repeated in a mapping is an error;
//   2. the tree is validated against the schema (valijson); every violation is reported as
//        session.yaml:14:7: runs[3].speed_mm_s: expected a number >= 0, found "fast"
//      with the YAML line and column (1-based) and the path of the offending key;
//   3. the semantic checks the schema cannot express run and are returned as issues, not errors,
//      so that the rest of the session can still be processed: a duplicate run id (the later runs
//      are errors), a file that does not exist relative to the manifest's folder (an error of that
//      run, or of the session for the tare zero file), and a condition (speed, depth) with a single
//      usable replicate (a warning).
//
// Units are those of the names: mm, mm/s, %, Mg/m3, Hz, s.
#ifndef SOILBIN_SESSION_MANIFEST_H_
#define SOILBIN_SESSION_MANIFEST_H_

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/io/dewesoft.h"
#include "soilbin/signal/tare.h"

namespace soilbin::session {

// The embedded copy of data_schema/session_manifest.schema.json.
std::string_view SessionManifestSchemaJson();

enum class MarkerMethod { kAruco, kCheckerboard, kScale };
const char* ToString(MarkerMethod m);  // "aruco", "checkerboard", "scale" (imaging).
Result<MarkerMethod> MarkerMethodFromString(std::string_view s);

enum class IssueSeverity { kWarning, kError };
const char* ToString(IssueSeverity s);  // "warning", "error".

struct SoilInfo {
  std::string name;                      // "Bayer sandy loam".
  std::string texture;                   // Optional.
  double moisture_pct = 0.0;             // Gravimetric, dry basis.
  double bulk_density_mg_m3 = 0.0;       // Dry bulk density.
  std::optional<double> cone_index_kpa;  // Optional.
};

struct ToolInfo {
  std::string id;
  std::string type;  // Optional ("injector shank").
  double width_mm = 0.0;
  std::optional<double> thickness_mm;
  std::optional<double> length_mm;
  std::optional<double> rake_angle_deg;
};

struct SessionInfo {
  std::string id;             // Unique per session: the archive's key.
  std::string date;           // YYYY-MM-DD.
  std::string operator_name;  // YAML key `operator`.
  std::string location;
  std::string notes;
  SoilInfo soil;
  ToolInfo tool;
};

struct ChannelSetting {
  io::ChannelRole role = io::ChannelRole::kDraft;
  std::string name;  // Channel name in the log header.
  int sign = 1;      // +1 or -1: draft positive when resisting the motion.
  std::string unit;  // Overrides the header's unit; "" keeps it.
};

struct TareRule {
  signal::TareSource source = signal::TareSource::kSegment;
  double start_s = 0.0;             // Segment start after the first sample.
  double duration_s = 0.5;          // Segment length.
  std::filesystem::path zero_file;  // kZeroFile: resolved against the manifest's folder.
};

// Defaults are those of imaging::ArucoLayout and imaging::CheckerboardLayout (min_markers 3:
// a marker cut by the image border or partly hidden is dropped and the other three, 12 corners,
// still fix the homography; soilbin-rupture's default too).
struct MarkerLayout {
  MarkerMethod method = MarkerMethod::kAruco;
  std::string dictionary = "DICT_4X4_50";
  double marker_side_mm = 50.0;
  double marker_dx_mm = 500.0;
  double marker_dy_mm = 150.0;
  int min_markers = 3;
  int inner_corners_x = 9;
  int inner_corners_y = 6;
  double square_mm = 25.0;
  double mm_per_px = 0.0;  // kScale only.
};

struct AcquisitionSettings {
  double sample_rate_hz = 100.0;
  std::vector<ChannelSetting> channels;
  TareRule tare;
  MarkerLayout markers;
  // The camera calibration file of the camera and zoom that took the frames (written by
  // `soilbin-rupture calibrate-camera`, data_schema/camera_calibration.schema.json), resolved
  // against the manifest's folder; empty for none. Frames are then undistorted before the
  // board homography.
  std::filesystem::path camera_calibration;

  // The channel of `role`, or nullptr.
  const ChannelSetting* Channel(io::ChannelRole role) const;
};

struct RunEntry {
  std::string id;
  double speed_mm_s = 0.0;
  double depth_mm = 0.0;
  int replicate = 1;
  std::filesystem::path log;                  // Resolved against the manifest's folder.
  std::vector<std::filesystem::path> frames;  // Resolved; may be empty.
  std::filesystem::path video;                // Resolved; empty when none.
  std::string notes;
  bool exclude = false;
  std::string exclude_reason;
  int line = 0;  // Line of the run's entry in the manifest.
};

struct ManifestIssue {
  IssueSeverity severity = IssueSeverity::kWarning;
  std::string location;  // "session.yaml:14:7".
  std::string key_path;  // "runs[3].log"; "" for the whole file.
  std::string message;   // "file 'logs/r3.txt' not found in /lab/2025-06-12".
  int run_index = -1;    // The run it concerns, or -1.

  // "session.yaml:14:7: warning: runs[3].log: ...".
  std::string ToString() const;
};

// One factor combination and the runs at it.
struct Condition {
  double speed_mm_s = 0.0;
  double depth_mm = 0.0;
  std::vector<int> runs;  // Indices into SessionManifest::runs (usable ones only).
};

struct SessionManifest {
  std::filesystem::path path;  // The manifest file.
  std::filesystem::path dir;   // Its folder: the base of every relative path.
  int schema_version = 1;
  SessionInfo session;
  AcquisitionSettings acquisition;
  std::vector<RunEntry> runs;
  std::vector<ManifestIssue> issues;

  // A run is usable when it is not excluded and no error-severity issue concerns it.
  bool RunUsable(std::size_t index) const;
  bool HasErrors() const;
  // The usable runs grouped by (speed, depth), sorted by speed then depth.
  std::vector<Condition> Conditions() const;
};

struct ManifestLoadOptions {
  bool check_files = true;     // Report files named in the manifest that do not exist.
  int min_replicates = 2;      // Fewer usable replicates at a condition is a warning.
  int max_schema_errors = 20;  // How many schema violations one error message lists.
  bool IsValid(std::string* error) const;
};

// Parses `yaml_text`; `path` names the file in messages and is the base of relative paths.
// Errors: YAML syntax (line:column), schema violations (all listed, each with line:column and key
// path). Semantic problems are in SessionManifest::issues.
Result<SessionManifest> ParseSessionManifest(std::string_view yaml_text,
                                             const std::filesystem::path& path,
                                             const ManifestLoadOptions& options = {});
Result<SessionManifest> LoadSessionManifest(const std::filesystem::path& path,
                                            const ManifestLoadOptions& options = {});

}  // namespace soilbin::session

#endif  // SOILBIN_SESSION_MANIFEST_H_
