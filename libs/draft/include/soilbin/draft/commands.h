// soilbin-draft's two commands as library calls: the lab logs (`soilbin-draft [options] INPUT...`)
// and the DEM traces (`soilbin-draft dem-traces`). Each takes its typed flags (registered by
// apps/soilbin-draft through libs/cli) and returns the Status that the tool turns into its exit
// code: InvalidArgument is a usage error (2), anything else a failure (1), among them DataError
// when some runs or traces failed (their tables are written all the same). Every flag is
// documented in docs/soilbin-draft.md and docs/dem-result-formats.md.
#ifndef SOILBIN_DRAFT_COMMANDS_H_
#define SOILBIN_DRAFT_COMMANDS_H_

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/draft/pipeline.h"
#include "soilbin/figure/figure.h"
#include "soilbin/io/dewesoft.h"
#include "soilbin/signal/steady_state.h"

namespace soilbin::draft {

inline constexpr char kTool[] = "soilbin-draft";

// The lab-log command. A value given here overrides the configuration file's (`config`), which
// overrides DraftOptions' defaults; unset optionals and empty strings leave them as they are.
struct DraftFlags {
  std::vector<std::string> inputs;  // Export files, or folders searched recursively.
  std::string out_dir;              // Required: runs.csv, runs.json, conditions.*, figures/.
  std::string config;               // Channel configuration JSON.
  std::string manifest;             // CSV file, speed_mm_s, depth_mm[, replicate].
  std::string zero_file;            // Tare from this zero recording.
  // Channel names per role (draft, vertical, lateral: io::ChannelRole order) and the signs that
  // make each force positive (+1 or -1; 0: as configured).
  std::array<std::string, kRoles> channel_names;
  std::array<double, kRoles> channel_signs = {0, 0, 0};
  std::string force_unit;  // Unit of every force channel (N, kN, daN, mN, kgf, lbf).
  // The condition of every run when there is no manifest: both or neither, both > 0.
  std::optional<double> speed_mm_s, depth_mm;
  std::optional<char> delimiter;  // '\0' auto.
  std::optional<io::DecimalSeparator> decimal;
  std::optional<double> expected_rate_hz;  // 0: no check.
  std::optional<double> tare_start_s, tare_duration_s;
  std::optional<double> rate_hz, tolerance, running_window_s, min_duration_s, engage_fraction,
      spike_threshold;
  std::optional<double> outlier_alpha;
  bool no_figures = false;
  std::vector<figure::ImageFormat> figure_formats = {figure::ImageFormat::kPng,
                                                     figure::ImageFormat::kSvg};
  bool keep_scripts = false;  // Keep each figure's gnuplot script.
};

// The options the flags give: DraftOptions' defaults, then the config file, then the flags.
// InvalidArgument for a config file that does not load, a sign without its channel, an unknown
// force unit or options that are not valid.
Result<DraftOptions> ResolveDraftOptions(const DraftFlags& flags);

// Analyses every input, draws a figure per run (unless no_figures) and writes runs.csv,
// runs.json, conditions.csv and conditions.json. DataError when some runs failed.
Status RunDraft(const DraftFlags& flags);

// "auto" -> '\0', "comma"/"," -> ',', "semicolon"/";" -> ';', "tab" -> '\t'.
Result<char> DelimiterFromString(std::string_view s);
// "auto", "point", "comma".
Result<io::DecimalSeparator> DecimalFromString(std::string_view s);
// "png,svg" -> {kPng, kSvg}; InvalidArgument naming a format that is neither.
Result<std::vector<figure::ImageFormat>> FigureFormatsFromList(std::string_view list);

// The files of `inputs`, each with the root its output names are made relative to: a file as
// given (root: its folder), a folder searched recursively for exports (.csv .txt .asc .mat .dxd
// .d7d; hidden files left out), sorted by path. Left out of folder scans: the files in `skip`
// (manifest, config, zero file) and everything under `out` (a rerun must not read its own
// runs.csv). InvalidArgument for an input that does not exist.
Result<std::vector<std::pair<std::filesystem::path, std::filesystem::path>>> ExpandInputs(
    const std::vector<std::string>& inputs, const std::vector<std::string>& skip,
    const std::filesystem::path& out);

// dem-traces: every trace of the list -> the simulation table (and one row per trace).
struct DemTracesFlags {
  std::string list;      // Trace list CSV (dem_traces.h).
  std::string out;       // Simulation table to write.
  std::string runs_out;  // Also one row per trace; empty: not written.
  std::string factors = "speed_mm_s,depth_mm";
  signal::SteadyStateOptions steady;
};
// DataError when some traces failed (both tables are written all the same).
Status RunDemTraces(const DemTracesFlags& flags);

}  // namespace soilbin::draft

#endif  // SOILBIN_DRAFT_COMMANDS_H_
