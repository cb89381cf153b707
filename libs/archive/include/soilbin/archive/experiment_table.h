// The experiment side of a comparison taken from the lab archive: the condition table of the
// sessions a filter selects (replicates of sessions that share a condition pooled,
// ExportConditions) in the experiment layout that soilbin-validate and soilbin-diagnose read
// (speed_mm_s, depth_mm, R_mean, R_sd, R_n per response), parsed as a CSV table whose rows are
// named `label`:line.
#ifndef SOILBIN_ARCHIVE_EXPERIMENT_TABLE_H_
#define SOILBIN_ARCHIVE_EXPERIMENT_TABLE_H_

#include <filesystem>
#include <string>

#include "soilbin/archive/archive.h"
#include "soilbin/core/status.h"
#include "soilbin/io/csv_table.h"

namespace soilbin::archive {

// Opens `archive` read-only (its errors first), then InvalidArgument for invalid options; the
// export's own errors otherwise (e.g. NotFound when no selected condition has a response).
Result<io::CsvTable> ExportExperimentTable(const std::filesystem::path& archive,
                                           const ExportOptions& options, const std::string& label);

}  // namespace soilbin::archive

#endif  // SOILBIN_ARCHIVE_EXPERIMENT_TABLE_H_
