// Steady draft from DEM tool-force traces, with the routine the lab logs go through
// (FindSteadyDraft in pipeline.h), and the per-condition simulation table soilbin-validate reads.
//
// A trace list is a CSV (io/csv_table.h dialect) with one row per simulated run:
//   file         the trace, relative to the list's folder                              (required)
//   format       edem | liggghts | plain | soilbin                                     (required)
//   timestep_s   LIGGGHTS time step (s), required there
//   step_origin  LIGGGHTS step taken as t = 0 (default 0)
//   draft_column Fx | Fy | Fz, the component along the travel (default Fx)
//   draft_sign   +1 | -1: draft = sign x component (default -1: a DEM tool force is the force of
//                the particles on the tool, so for a tool moving in +x the draft is -Fx)
//   geometry     soilbin format: the geometry whose force is the tool's ("" = the only one)
// Every other column is a factor (--factors, default speed_mm_s and depth_mm) or a response carried
// through as a per-condition mean (e.g. rupture_mm2 computed elsewhere).
//
// The `soilbin` format is the bundled DEM core's geometry_forces.csv (dem/scenario.h
// ForcesCsvHeader): time_s, then per geometry g the columns g.fx_N, g.fy_N, g.fz_N, g.tx_Nm,
// g.ty_Nm, g.tz_Nm, g.contacts.
//
// The traces are not tared (a simulation has no load-cell offset). Per condition the table holds
// draft_N (the mean over the condition's traces, e.g. seeds), draft_N_sd (n - 1; empty for one
// trace) and draft_N_n.
#ifndef SOILBIN_DRAFT_DEM_TRACES_H_
#define SOILBIN_DRAFT_DEM_TRACES_H_

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/draft/pipeline.h"

namespace soilbin::draft {

enum class TraceFormat { kEdem, kLiggghts, kPlain, kSoilbin };
const char* ToString(TraceFormat f);  // "edem", "liggghts", "plain", "soilbin".
Result<TraceFormat> TraceFormatFromString(std::string_view s);

struct TraceEntry {
  std::filesystem::path path;  // Resolved against the list's folder.
  std::string file;            // As written in the list.
  TraceFormat format = TraceFormat::kPlain;
  double timestep_s = 0.0;
  long long step_origin = 0;
  int draft_component = 0;  // 0 = Fx, 1 = Fy, 2 = Fz.
  double draft_sign = -1.0;
  std::string geometry;
  std::vector<std::string> factors;   // Values of the factor columns, as written.
  std::vector<double> factor_values;  // The same as numbers.
  std::vector<std::string> extra;     // Values of the carried response columns ("" = none).
  std::string where;                  // "traces.csv:4".
};

struct TraceList {
  std::vector<std::string> factor_names;
  std::vector<std::string> extra_names;  // Carried response columns.
  std::vector<TraceEntry> entries;
};

// Errors name the list, the line and the column.
Result<TraceList> ReadTraceList(const std::filesystem::path& path,
                                const std::vector<std::string>& factor_names = {"speed_mm_s",
                                                                                "depth_mm"});

struct TraceRecord {
  const TraceEntry* entry = nullptr;
  Status status;  // OK, or why no steady draft (names the file).
  signal::SteadyStateSummary steady;
  std::vector<double> time_s, draft_n;  // The signed draft trace.
};

// Reads the entry's trace and finds its steady draft (FindSteadyDraft with `options`). Never
// fails as a whole: problems are in `status`.
TraceRecord AnalyzeTrace(const TraceEntry& entry, const DraftOptions& options);

// The per-condition simulation table (data_schema/simulation_results.schema.json): the factors,
// then draft_N, draft_N_sd, draft_N_n, then the carried responses' means. Conditions in the order
// of their first trace; failed traces are left out (a condition without any is left out).
std::string SimulationTableCsv(const TraceList& list, const std::vector<TraceRecord>& records);
// One row per trace: its factors, file, status, steady draft and window.
std::string TraceRunsCsv(const TraceList& list, const std::vector<TraceRecord>& records);

}  // namespace soilbin::draft

#endif  // SOILBIN_DRAFT_DEM_TRACES_H_
