// Readers for DEWESoft data-acquisition exports of soil-bin load-cell recordings.
//
// Accepted inputs (docs/log-formats.md has examples of each):
//  * Text/CSV export (.csv, .txt, .asc): optional preamble lines, then a header row whose first
//    cell is "Time (<unit>)" and whose other cells are "Channel name (unit)", then one row per
//    sample. The delimiter (',', ';' or tab) and the decimal separator ('.' or ',') are detected
//    from the header and the first rows unless forced. Time is relative ("Time (s)", also ms) or
//    absolute ("Time (-)" holding stamps like "03-Aug-26 12:23:05.757", "03.08.2026 12:23:05,757"
//    or "2026-08-03 12:23:05.757"). Columns whose first rows hold no number (e.g. "Video/Camera 0
//    ()") are ignored with a note.
//  * MATLAB export (.mat, v5 or v7.3, read with matio): one variable per channel "Data1_<name>"
//    and its time vector "Data1_time_<name>", in seconds or, for absolute time, as a MATLAB
//    datenum in days. The export stores no units: they come from the channel configuration
//    (ChannelSpec::unit), else newtons are assumed with a note.
//  * DEWESoft's native .dxd/.d7d: needs Dewesoft's proprietary reader; rejected with kUnimplemented
//    and a message that says how to export CSV or .mat from DEWESoft X.
//
// The reader never modifies its input. Values of channels with a known force unit are converted
// to newtons (units.h); time becomes seconds from the first sample. Every error names the file and
// the line and column (text) or the variable and element (.mat), and what was expected there.
#ifndef SOILBIN_IO_DEWESOFT_H_
#define SOILBIN_IO_DEWESOFT_H_

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/io/units.h"

namespace soilbin::io {

enum class ExportFormat { kText, kMat, kDxd };
const char* ToString(ExportFormat f);  // "text", "mat", "dxd".
std::optional<ExportFormat> ExportFormatFromString(std::string_view s);

enum class TimeBase { kRelative, kAbsolute };
const char* ToString(TimeBase t);  // "relative", "absolute".
std::optional<TimeBase> TimeBaseFromString(std::string_view s);

enum class DecimalSeparator { kAuto, kPoint, kComma };
const char* ToString(DecimalSeparator d);  // "auto", "point", "comma".
std::optional<DecimalSeparator> DecimalSeparatorFromString(std::string_view s);

struct DewesoftReadOptions {
  char delimiter = '\0';  // '\0': detect among tab, ';' and ','.
  DecimalSeparator decimal = DecimalSeparator::kAuto;
  int max_preamble_lines = 64;  // The header row must start within this many lines.
  int classify_rows = 20;       // Rows inspected to tell numeric from non-numeric columns.

  bool IsValid(std::string* error) const;
};

struct LogChannel {
  std::string name;          // "AI 1/Draft Fx" (text) or "AI_1_Draft_Fx" (.mat).
  std::string unit;          // As written in the header ("kN"); "" when none (always for .mat).
  bool unit_stated = false;  // The header had "(unit)".
  std::optional<Unit> parsed_unit;  // std::nullopt: a unit this reader does not know.
  int column = 0;                   // 1-based text column; 0 for .mat.
  std::string variable;             // .mat variable name; "" for text.
  // Samples, converted to SI when the unit is a known force or time unit, else as recorded.
  std::vector<double> values;
};

struct IgnoredColumn {
  std::string header;  // The header cell as written.
  int column = 0;      // 1-based (0 for a .mat variable).
  std::string reason;  // "not numeric: line 13 holds 'cam0_000001.jpg'".
};

struct DewesoftLog {
  std::string source;  // The path as given, for messages.
  ExportFormat format = ExportFormat::kText;
  char delimiter = ',';
  bool decimal_comma = false;
  int preamble_lines = 0;  // Lines before the header (text).
  int header_line = 0;     // 1-based line of the header row; 0 for .mat.
  TimeBase time_base = TimeBase::kRelative;
  std::string time_header;           // "Time (s)" or, for .mat, the time variable's name.
  std::string start_time;            // ISO 8601 of the first sample when absolute, else "".
  std::vector<double> time_s;        // Seconds since the first sample.
  std::vector<int> sample_lines;     // Text: 1-based line of each sample; empty for .mat.
  std::vector<LogChannel> channels;  // Numeric channels in file order (time excluded).
  std::vector<IgnoredColumn> ignored;
  std::vector<std::string> notes;  // Human-readable remarks (ignored columns, assumed units).

  std::size_t num_samples() const { return time_s.size(); }
  // Where sample `i` came from: "run.csv:57" or "run.mat:Data1_time_AI_1[56]".
  std::string Where(std::size_t sample) const;
  // The channel whose name is `name`; also accepts the part after the last '/' ("Draft Fx" for
  // "AI 1/Draft Fx") and, for .mat, the name with non-alphanumerics replaced by '_'. The error
  // names the header line, lists the channels, and points at the closest name with its column.
  Result<const LogChannel*> FindChannel(std::string_view name) const;
};

// Detects the format from the extension and the first bytes (a MAT-file or HDF5 signature).
ExportFormat DetectExportFormat(const std::filesystem::path& path, std::string_view head);

// Reads any accepted export; .dxd gives kUnimplemented with export instructions.
Result<DewesoftLog> ReadDewesoftFile(const std::filesystem::path& path,
                                     const DewesoftReadOptions& options = {});
// Parses a text export held in memory; `source` names it in messages.
Result<DewesoftLog> ParseDewesoftText(std::string_view text, std::string source,
                                      const DewesoftReadOptions& options = {});
// Reads a MATLAB export with matio.
Result<DewesoftLog> ReadDewesoftMat(const std::filesystem::path& path);

// The message for a .dxd input: how to export CSV or .mat from DEWESoft X instead.
Status DxdNotSupported(const std::filesystem::path& path);

// Parses an absolute time stamp into microseconds since 1970-01-01 00:00 (no time zone: the
// DAQ clock's local time). Accepts "03-Aug-26 12:23:05.757" (two-digit year = 20yy),
// "03.08.2026 12:23:05.757", "2026-08-03 12:23:05.757" and "2026-08-03T12:23:05.757"; the
// fraction may use ',' and is optional.
std::optional<std::int64_t> ParseAbsoluteTime(std::string_view s);
// Formats microseconds since 1970 as "2026-08-03T12:23:05.757000".
std::string FormatIsoTime(std::int64_t micros_since_epoch);
// MATLAB datenum (days since year 0, 1970-01-01 = 719529) to microseconds since 1970.
std::int64_t DatenumToMicros(double datenum);
constexpr double kDatenumUnixEpoch = 719529.0;

// ---- Sampling checks ----------------------------------------------------------------------

enum class TimingIssueKind { kGap, kDuplicate, kBackwards };
const char* ToString(TimingIssueKind k);  // "gap", "duplicate", "backwards".
std::optional<TimingIssueKind> TimingIssueKindFromString(std::string_view s);

struct TimingIssue {
  TimingIssueKind kind = TimingIssueKind::kGap;
  std::size_t sample = 0;  // Index of the later sample of the offending step.
  double step_s = 0.0;     // t[sample] - t[sample - 1].
  std::string where;       // DewesoftLog::Where(sample).
};

struct TimingOptions {
  double expected_rate_hz = 100.0;  // 0 disables the rate check.
  double rate_tolerance = 0.02;     // Allowed |rate / expected - 1|.
  double gap_factor = 1.5;          // A step longer than gap_factor x median is a gap.
  bool IsValid(std::string* error) const;
};

struct TimingReport {
  double median_step_s = 0.0;
  double rate_hz = 0.0;  // 1 / median step.
  std::vector<TimingIssue> issues;
  int gaps = 0, duplicates = 0, backwards = 0;
  // "2 gaps (run.csv:120 0.05 s, ...)" or "" when clean.
  std::string Describe(std::size_t max_listed = 5) const;
};

// Median step and every gap, duplicate and backwards step. Errors: fewer than 2 samples, or a
// rate outside the tolerance of the expected rate (the message gives both rates).
Result<TimingReport> CheckTiming(const DewesoftLog& log, const TimingOptions& options);

// ---- Channel roles ------------------------------------------------------------------------

enum class ChannelRole { kDraft, kVertical, kLateral };
const char* ToString(ChannelRole r);  // "draft", "vertical", "lateral".
std::optional<ChannelRole> ChannelRoleFromString(std::string_view s);

struct ChannelSpec {
  std::string name;   // Channel name as in the header (see DewesoftLog::FindChannel).
  double sign = 1.0;  // +1 or -1: multiplies the recorded force (draft positive when resisting).
  std::string unit;   // Overrides the header's unit ("" keeps it); needed for .mat in kN etc.
};

// The force of one role in newtons with the sign applied. Errors name the file, the header line
// and the channel's column: a missing channel, a non-numeric one, or a unit that is not a force.
Result<std::vector<double>> ForceInNewtons(const DewesoftLog& log, const ChannelSpec& spec,
                                           std::string* note = nullptr);

}  // namespace soilbin::io

#endif  // SOILBIN_IO_DEWESOFT_H_
