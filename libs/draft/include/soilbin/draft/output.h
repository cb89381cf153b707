// soilbin-draft's outputs: per-run and per-condition tables (CSV, JSON) and per-run figures.
// Column meanings: data_schema/draft_runs.schema.json and draft_conditions.schema.json.
#ifndef SOILBIN_DRAFT_OUTPUT_H_
#define SOILBIN_DRAFT_OUTPUT_H_

#include <filesystem>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/draft/pipeline.h"
#include "soilbin/figure/figure.h"

namespace soilbin::draft {

std::string RunsCsv(const std::vector<RunRecord>& runs);
std::string ConditionsCsv(const std::vector<ConditionRecord>& conditions);
std::string RunsJson(const std::vector<RunRecord>& runs, const DraftOptions& options);
std::string ConditionsJson(const std::vector<ConditionRecord>& conditions);

// The run's figure: draft trace, running average, +/-tolerance band over the window, the window
// and the tare segment shaded, spikes marked; a second panel with the vertical and lateral force.
figure::Figure RunFigure(const RunRecord& run, const DraftOptions& options);

// A file-system-safe stem for a run's outputs ("runs/350_100_r1.csv" -> "runs_350_100_r1").
std::string OutputStem(const std::filesystem::path& run, const std::filesystem::path& root);

}  // namespace soilbin::draft

#endif  // SOILBIN_DRAFT_OUTPUT_H_
