// The commands of soilbin-archive (add, list, show, export, remove) as library calls: each takes
// its typed flags (parsed by apps/soilbin-archive, each command its own, with libs/cli flags.h) and
// returns the Status the tool turns into its exit code (InvalidArgument: a usage error, exit 2).
// Machine-readable output goes to `output` (written atomically) or, empty or "-", to stdout;
// messages go to the log (stderr). Every command and flag is documented in
// docs/soilbin-archive.md.
#ifndef SOILBIN_ARCHIVE_COMMANDS_H_
#define SOILBIN_ARCHIVE_COMMANDS_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/archive/archive.h"
#include "soilbin/core/status.h"
#include "soilbin/io/csv_table.h"

namespace soilbin::archive {

inline constexpr char kTool[] = "soilbin-archive";

// $SOILBIN_ARCHIVE where set and not empty, else ./soilbin-archive.sqlite.
std::string DefaultArchivePath();

enum class OutputFormat { kText, kCsv, kJson };
const char* ToString(OutputFormat format);
// InvalidArgument "--format 'xml': expected text, csv or json".
Result<OutputFormat> OutputFormatFromString(std::string_view s);
// export writes CSV only: "text" (the tool's default) and "csv" give kCsv, anything else is
// InvalidArgument "export: --format 'json': only csv is written".
Result<OutputFormat> ExportFormatFromString(std::string_view s);

// The flags every command takes.
struct ArchiveFlags {
  std::string archive;   // The archive file.
  double wait_s = 30.0;  // How long to wait for another writer (busy timeout), 0 to 86400 s.
};

// The filters of list and export as given: ids comma-separated or repeated; speed and depth as
// text so that a bad number is reported with its flag. Empty: no condition.
struct FilterFlags {
  std::vector<std::string> sessions;
  std::string soil;
  std::string tool;
  std::string speed;  // mm/s.
  std::string depth;  // mm.
  std::string date_from;
  std::string date_to;
};
// InvalidArgument "--speed 'fast': expected a number" or SessionFilter::IsValid's message.
Result<SessionFilter> BuildFilter(const FilterFlags& flags);

struct AddFlags {
  ArchiveFlags archive;
  std::string folder;    // The processed-session folder.
  bool replace = false;  // Replace a session with the same id (default: refuse).
};
struct ListFlags {
  ArchiveFlags archive;
  FilterFlags filter;
  OutputFormat format = OutputFormat::kText;
  std::string output;
};
struct ShowFlags {
  ArchiveFlags archive;
  std::string session_id;
  OutputFormat format = OutputFormat::kText;  // kCsv is refused (InvalidArgument).
  std::string output;
};
struct ExportFlags {
  ArchiveFlags archive;
  FilterFlags filter;
  std::vector<std::string> responses;  // Empty: every response.
  // The table is CSV: kText (the tool's default) and kCsv write it, kJson is refused.
  OutputFormat format = OutputFormat::kCsv;
  std::string output;
};
struct RemoveFlags {
  ArchiveFlags archive;
  std::string session_id;
  bool yes = false;  // Without it nothing is removed (InvalidArgument).
};

Status RunAdd(const AddFlags& flags);
Status RunList(const ListFlags& flags);
Status RunShow(const ShowFlags& flags);
Status RunExport(const ExportFlags& flags);
Status RunRemove(const RemoveFlags& flags);

// The experiment side of soilbin-validate --experiment-archive: the condition table of the
// sessions `filter` selects (pooled where several share a condition; every response when
// `responses` is empty) parsed as the CSV table that export writes (without its comment lines),
// named "<path> (archive export)". The archive is opened read-only.
Result<io::CsvTable> LoadExperimentTable(const std::string& path, const FilterFlags& filter,
                                         const std::vector<std::string>& responses);

// What list writes: a text table (columns padded to their widest cell, two spaces apart), CSV or
// a JSON array, one row or object per session in the given order.
std::string FormatSessionList(const std::vector<SessionSummary>& sessions, OutputFormat format);
// What show writes (kText or kJson): metadata, soil, tool, runs, conditions, provenance. The
// text form gives the condition means and SDs to 0.1 and lists the runs that are not ok.
std::string FormatSessionDetails(const SessionDetails& details, OutputFormat format);

}  // namespace soilbin::archive

#endif  // SOILBIN_ARCHIVE_COMMANDS_H_
