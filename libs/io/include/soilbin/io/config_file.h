// The one configuration loader of the project: a YAML or JSON configuration file (session
// manifest, DEM scenario, soil bin, sweep, calibration, draft channel configuration, optimisation
// problem, diagnosis manifest, ...) -> a JSON tree that remembers the line and column of every
// value and every mapping key -> validated against the file's JSON Schema (data_schema/, draft 7,
// by valijson).
//
// Contract:
// - YAML is read with the YAML 1.2 core schema: quoted (or !!str-tagged) scalars are strings;
//   plain scalars resolve to null (~, null, empty), true/false, integers (decimal, 0x, 0o),
//   floats (incl. .inf, .nan) or strings. A repeated mapping key is an error naming both lines.
// - JSON (ConfigSyntax::kJson) is parsed strictly (RFC 8259); a syntax error names the line and
//   column of the offending character. Positions of values come from the same text.
// - Every error message starts with "FILE:LINE:COLUMN: " (a violation whose value has no position,
//   e.g. a missing key of an empty document, gets the position of the nearest enclosing value).
// - A schema violation lists each violated leaf, sorted by position, as
//   "FILE:LINE:COLUMN: key.path[3].name: expected a number ≥ 0, found -200" (or "missing required
//   key 'x'", "unknown key 'x', expected one of: a, b"), at most ValidateOptions::max_errors of
//   them, under a first line naming the count and the schema.
#ifndef SOILBIN_IO_CONFIG_FILE_H_
#define SOILBIN_IO_CONFIG_FILE_H_

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "soilbin/core/status.h"

namespace soilbin::io {

enum class ConfigSyntax { kYaml, kJson };
const char* ToString(ConfigSyntax s);
Result<ConfigSyntax> ConfigSyntaxFromString(std::string_view s);
// kJson for a ".json" extension (any case), kYaml otherwise (.yaml, .yml, anything else).
ConfigSyntax ConfigSyntaxForPath(const std::filesystem::path& path);

struct TextPosition {
  int line = 0;  // 1-based; 0 = unknown.
  int column = 0;
};

// A configuration file as JSON, with where each value and each key stands in the text. Keys of
// both maps are JSON Pointers ("" = the root, "/runs/3/speed_mm_s").
struct ConfigDocument {
  std::string source;  // The file name used in messages.
  nlohmann::json root;
  std::map<std::string, TextPosition> value_at;
  std::map<std::string, TextPosition> key_at;

  // Position of the value at `pointer`, else of its nearest enclosing value, else 1:1.
  TextPosition At(std::string_view pointer) const;
  // "FILE:LINE:COLUMN" of At(pointer).
  std::string Where(std::string_view pointer) const;
  // "FILE:LINE:COLUMN: key.path: message" for the value at `pointer`: the form of every message
  // about a configuration value, for the checks a schema cannot express.
  std::string Message(std::string_view pointer, std::string_view message) const;
};

// "runs[3].speed_mm_s" for "/runs/3/speed_mm_s" (indices of arrays in `root`).
std::string KeyPathOfPointer(const nlohmann::json& root, std::string_view pointer);
// A value as messages quote it: "\"text\"", 12, -1.0, true, nothing, "a list of 3 item(s)",
// "a mapping".
std::string DescribeConfigValue(const nlohmann::json& value);
// Escapes '~' and '/' of one JSON Pointer reference token.
std::string EscapePointerToken(std::string_view token);

// Text -> located JSON. Errors: kParse with "FILE:LINE:COLUMN: YAML syntax error: ..." or
// "FILE:LINE:COLUMN: invalid JSON (...)".
Result<ConfigDocument> ParseConfigText(std::string_view text, const std::string& source,
                                       ConfigSyntax syntax = ConfigSyntax::kYaml);

struct ValidateOptions {
  // Name of the schema in the first line of the message, e.g.
  // "data_schema/session_manifest.schema.json".
  std::string schema_name;
  int max_errors = 10;  // Violations listed (the rest are counted).
  // Code of the returned status on a violation (tools map codes to exit statuses: soilbin-dem
  // exits 2 on an invalid argument, most tools 1 on a parse error).
  StatusCode code = StatusCode::kParseError;
  bool IsValid(std::string* error) const;
};

// Validates `doc` against a JSON Schema (draft 7) given as text. kInternal if the schema itself
// is not valid JSON or not a schema valijson reads.
Status ValidateConfig(const ConfigDocument& doc, std::string_view schema_json,
                      const ValidateOptions& options);

// ParseConfigText, then ValidateConfig.
Result<ConfigDocument> LoadConfig(std::string_view text, const std::string& source,
                                  std::string_view schema_json, const ValidateOptions& options,
                                  ConfigSyntax syntax = ConfigSyntax::kYaml);
// Reads `path` (syntax from its extension), then LoadConfig with source = path.string().
Result<ConfigDocument> LoadConfigFile(const std::filesystem::path& path,
                                      std::string_view schema_json, const ValidateOptions& options);

}  // namespace soilbin::io

#endif  // SOILBIN_IO_CONFIG_FILE_H_
