// Scenario files: YAML, validated against data_schema/dem_scenario.schema.json, turned into the
// typed soilbin::dem::Scenario (docs/dem-scenario.md).
//
// Validation errors name the file, the line and column, the key path and what was expected:
//   "bin.yaml:12:5: pairs[0].restitution: 1.5 is above the maximum 1".
// Relative file names inside a scenario are relative to the scenario file.
#ifndef SOILBIN_DEM_SCENARIO_SCENARIO_FILE_H_
#define SOILBIN_DEM_SCENARIO_SCENARIO_FILE_H_

#include <filesystem>
#include <string>
#include <string_view>

#include "soilbin/core/status.h"
#include "soilbin/dem/scenario.h"

namespace soilbin::dem {

// The schema, as built into the library.
const std::string& ScenarioSchemaText();

Result<Scenario> LoadScenarioFile(const std::filesystem::path& path);
// `source` is used for messages and to resolve relative paths.
Result<Scenario> ParseScenarioYaml(std::string_view yaml, const std::filesystem::path& source);

// Validates a JSON document (as text) against a JSON Schema (as text), supporting the subset
// the scenario schema uses: type, properties, required, additionalProperties (bool or schema),
// items, minItems, maxItems, enum, minimum, maximum, exclusiveMinimum, exclusiveMaximum and
// local $ref. Returns the first violation as "path: message".
Status ValidateJson(std::string_view document_json, std::string_view schema_json);

}  // namespace soilbin::dem

#endif  // SOILBIN_DEM_SCENARIO_SCENARIO_FILE_H_
