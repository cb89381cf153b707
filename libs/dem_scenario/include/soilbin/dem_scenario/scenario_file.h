// Scenario files: YAML, validated against data_schema/dem_scenario.schema.json, turned into the
// typed soilbin::dem::Scenario (docs/dem-scenario.md).
//
// Loaded by io's configuration loader (soilbin/io/config_file.h): errors name the file, the line
// and column, the key path and what was expected, e.g.
//   "bin.yaml:12:5: pairs[0].restitution: expected a number ≥ 0, ≤ 1, found 1.5"
// (a schema violation is kInvalidArgument, a YAML syntax error kParseError).
// Relative file names inside a scenario are relative to the scenario file.
#ifndef SOILBIN_DEM_SCENARIO_SCENARIO_FILE_H_
#define SOILBIN_DEM_SCENARIO_SCENARIO_FILE_H_

#include <filesystem>
#include <string>
#include <string_view>

#include "soilbin/core/status.h"
#include "soilbin/dem/scenario.h"

namespace soilbin::dem {

// The schema the loader validates against: data_schema/dem_scenario.schema.json as built into
// the library, with the effect names (pairs[].effects[].name) restricted to this build's catalogue.
const std::string& ScenarioSchemaText();

Result<Scenario> LoadScenarioFile(const std::filesystem::path& path);
// `source` is used for messages and to resolve relative paths.
Result<Scenario> ParseScenarioYaml(std::string_view yaml, const std::filesystem::path& source);

}  // namespace soilbin::dem

#endif  // SOILBIN_DEM_SCENARIO_SCENARIO_FILE_H_
