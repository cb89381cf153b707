#include "soilbin/archive/experiment_table.h"

namespace soilbin::archive {

Result<io::CsvTable> ExportExperimentTable(const std::filesystem::path& archive,
                                           const ExportOptions& options, const std::string& label) {
  SOILBIN_ASSIGN_OR_RETURN(Archive db, Archive::Open(archive, Archive::Mode::kReadOnly));
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  SOILBIN_ASSIGN_OR_RETURN(ConditionTable table, db.ExportConditions(options));
  return io::ParseCsv(FormatConditionTableCsv(table, ""), label);
}

}  // namespace soilbin::archive
