// Tool-force traces written by DEM codes other than the bundled core, read into one typed trace so
// that the steady draft can be extracted from them with the same routine as the experiment logs.
//
// Accepted formats (docs/dem-result-formats.md has examples of each):
//
// - kEdemCsv: an EDEM Analyst "Export Results Data" text file (or a graph export): any number of
//   header lines (title, query names, settings), then one row of column labels, then numeric rows.
//   The delimiter is ',', ';' or tab (detected from the label row); fields may be double-quoted.
//   The time column is the one whose label contains "time" (not "time step"); the force columns
//   are those whose label contains "force" and the component "X", "Y" or "Z" as a separate word
//   (e.g. "Q01: Tool Total Force X (N)"), or the labels named in the options. A unit in
//   parentheses or brackets after the label ("(kN)", "[N]", "(ms)") is converted to N and s
//   (io/units.h); no unit means N and s.
// - kLiggghtsAveTime: the file of a LIGGGHTS (LAMMPS) `fix ave/time` in scalar mode, e.g.
//   `fix ftool all ave/time 100 1 100 f_tool[1] f_tool[2] f_tool[3] file force.txt` over a
//   `fix tool all mesh/surface/stress`: '#' header lines, the last of which names the columns
//   ("# TimeStep f_tool[1] f_tool[2] f_tool[3]"), then whitespace-separated rows of a time step and
//   the values. Time is t = (step - step_origin) * timestep_s. The values are taken as newtons
//   (`units si`); `force_scale` converts other unit systems. Vector mode (a "# TimeStep
//   Number-of-rows" header) is rejected.
// - kPlainCsv: a CSV (io/csv_table.h dialect) with the columns time, Fx, Fy, Fz (names matched
//   case-insensitively; "time_s", "Fx_N" etc. are accepted too), in s and N.
//
// The trace keeps the code's own axes and sign: a DEM tool force is the force the particles exert
// on the tool, so for a tool moving in +x the draft is -Fx. Errors name the file, the line and the
// column (1-based field number) and say what was expected.
#ifndef SOILBIN_IO_DEM_TRACES_H_
#define SOILBIN_IO_DEM_TRACES_H_

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::io {

enum class DemTraceFormat { kAuto, kEdemCsv, kLiggghtsAveTime, kPlainCsv };
// "auto", "edem", "liggghts", "csv".
const char* ToString(DemTraceFormat format);
Result<DemTraceFormat> DemTraceFormatFromString(std::string_view s);

struct DemTraceReadOptions {
  DemTraceFormat format = DemTraceFormat::kAuto;  // kAuto: DetectDemTraceFormat.
  // LIGGGHTS: the integration time step (s), required (> 0), and the step taken as t = 0 (the
  // first step of the tool run when it continues a settling restart).
  double timestep_s = 0.0;
  std::int64_t step_origin = 0;
  // LIGGGHTS: multiplies every force value (1 for `units si`; 1e-5 for `units cgs` dyne -> N).
  double force_scale = 1.0;
  // Column labels that override the automatic choice (EDEM and LIGGGHTS: the exact label, e.g.
  // "f_tool[1]"; empty = automatic). For LIGGGHTS the default is the first three value columns.
  std::string time_column;
  std::string fx_column;
  std::string fy_column;
  std::string fz_column;

  bool IsValid(std::string* error) const;
};

// A tool-force trace: one sample per row, time strictly increasing.
struct DemForceTrace {
  std::string source;  // The file it came from.
  DemTraceFormat format = DemTraceFormat::kAuto;
  std::vector<double> time_s;
  std::vector<double> fx_n;
  std::vector<double> fy_n;
  std::vector<double> fz_n;
  // The labels of the columns used, for provenance ("time", "Fx", ... as written in the file).
  std::vector<std::string> column_labels;

  std::size_t size() const { return time_s.size(); }
};

// Guesses the format from the text: '#' first line with "Time-averaged" or "TimeStep" ->
// LIGGGHTS; a first line that is exactly a time,Fx,Fy,Fz header -> plain CSV; otherwise EDEM.
DemTraceFormat DetectDemTraceFormat(std::string_view text);

// Parses `text` (named `source` in messages).
Result<DemForceTrace> ParseDemTrace(std::string_view text, std::string source,
                                    const DemTraceReadOptions& options);
Result<DemForceTrace> ReadDemTrace(const std::filesystem::path& path,
                                   const DemTraceReadOptions& options);

}  // namespace soilbin::io

#endif  // SOILBIN_IO_DEM_TRACES_H_
