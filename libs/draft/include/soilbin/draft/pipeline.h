// The draft pipeline (soilbin-draft, soilbin-session): one Dewesoft export in, one steady-state
// record out; replicates of a condition aggregated. The numerics live in libs/signal; this file
// wires io, signal and the channel configuration together (docs/soilbin-draft.md).
#ifndef SOILBIN_DRAFT_PIPELINE_H_
#define SOILBIN_DRAFT_PIPELINE_H_

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/io/dewesoft.h"
#include "soilbin/signal/replicates.h"
#include "soilbin/signal/steady_state.h"
#include "soilbin/signal/tare.h"

namespace soilbin::draft {

constexpr int kRoles = 3;  // draft, vertical, lateral (io::ChannelRole order).

// Everything that decides how a run is analysed; filled from defaults, a config file, flags.
struct DraftOptions {
  std::array<std::optional<io::ChannelSpec>, kRoles> channels;  // Draft required.
  io::DewesoftReadOptions read;
  io::TimingOptions timing;
  signal::TareOptions tare;
  std::filesystem::path zero_file;  // When set, the tare comes from this recording.
  bool apply_tare = true;           // false: no tare at all (the forces are taken as recorded).
  signal::SteadyStateOptions steady;
  signal::ReplicateOptions replicates;

  bool IsValid(std::string* error) const;
};

// Reads the JSON channel configuration (data_schema/draft_channel_config.schema.json) into
// `options`; errors name the file and the line:column (syntax) or the key path (values).
Status LoadConfigFile(const std::filesystem::path& path, DraftOptions* options);

struct Condition {
  double speed_mm_s = 0.0;
  double depth_mm = 0.0;
  int replicate = 0;  // 0: not given.
};

// Manifest CSV: file, speed_mm_s, depth_mm[, replicate]. `file` is matched against a run's file
// name or its path relative to the manifest's folder.
class Manifest {
 public:
  static Result<Manifest> Read(const std::filesystem::path& path);
  std::optional<Condition> Find(const std::filesystem::path& run) const;
  std::size_t size() const { return entries_.size(); }

 private:
  std::filesystem::path base_;
  std::map<std::string, Condition> entries_;
};

enum class RunStatus { kOk, kFlagged, kError };
const char* ToString(RunStatus s);  // "ok", "flagged", "error".
std::optional<RunStatus> RunStatusFromString(std::string_view s);

struct ChannelResult {
  bool present = false;
  std::string name;
  double tare_n = 0.0;
  double mean_n = 0.0, sd_n = 0.0;
};

struct RunRecord {
  std::filesystem::path path;
  std::string file;  // As reported (the path given or found).
  RunStatus status = RunStatus::kError;
  std::string reason;  // Error or flag reason.
  std::optional<Condition> condition;
  std::string format;     // io::ExportFormat.
  std::string time_base;  // io::TimeBase.
  std::string start_time;
  std::size_t samples = 0;
  double rate_hz = 0.0;
  std::string timing_issues;
  signal::TareSource tare_source = signal::TareSource::kSegment;
  std::array<ChannelResult, kRoles> channels;
  signal::SteadyStateSummary steady;  // Valid when status is kOk or kFlagged.
  std::vector<double> time_s;         // Draft trace (tared, signed) for the figure.
  std::vector<double> draft_n;
  std::array<std::vector<double>, kRoles> resampled;  // On steady.series' grid (figure).
  bool outlier = false;
  double outlier_score = 0.0;
  std::vector<std::string> notes;
};

// The steady draft of a tared, signed draft trace: the one routine behind every steady number of
// soilbin (lab logs here, DEM traces in dem_traces.h), signal::FindSteadyState with
// options.steady (docs/steady-state.md).
Result<signal::SteadyStateSummary> FindSteadyDraft(std::span<const double> time_s,
                                                   std::span<const double> draft_n,
                                                   const DraftOptions& options);

// Analyses one file. Never fails as a whole: a bad file gives status kError with the reason.
RunRecord AnalyzeRun(const std::filesystem::path& path, const DraftOptions& options);

struct ConditionRecord {
  Condition condition;
  std::size_t runs = 0;      // All runs of the condition.
  std::size_t analysed = 0;  // With a steady number.
  std::array<signal::ReplicateSummary, kRoles> stats;
  std::array<bool, kRoles> has{};
  std::vector<std::string> outliers;  // Files flagged as disagreeing (draft).
};

// Groups the kOk runs by (speed, depth), aggregates each role and flags draft outliers (sets
// RunRecord::outlier). Runs without a condition are not aggregated.
Result<std::vector<ConditionRecord>> AggregateConditions(std::vector<RunRecord>* runs,
                                                         const DraftOptions& options);

}  // namespace soilbin::draft

#endif  // SOILBIN_DRAFT_PIPELINE_H_
