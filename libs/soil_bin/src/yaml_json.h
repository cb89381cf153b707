// YAML to JSON with the line:column of every value (for schema messages).
#ifndef SOILBIN_SOIL_BIN_SRC_YAML_JSON_H_
#define SOILBIN_SOIL_BIN_SRC_YAML_JSON_H_

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "soilbin/core/status.h"

namespace soilbin::soil_bin {

nlohmann::json YamlToJson(const YAML::Node& n, const std::string& path,
                          std::map<std::string, std::string>* marks);
// Parses, converts and validates against `schema`; errors "file:line:col: path: message".
Result<nlohmann::json> LoadValidatedYaml(std::string_view yaml, const std::filesystem::path& source,
                                         const std::string& schema);

}  // namespace soilbin::soil_bin

#endif  // SOILBIN_SOIL_BIN_SRC_YAML_JSON_H_
