// Frictionless Table Schema (https://specs.frictionlessdata.io/table-schema/) for the project's
// CSV tables: the columns a table must have, their types and constraints, titles and units.
//
// Supported: `fields` with `name`, `type` (string, number, integer, boolean, any), `title`,
// `description`, `unit` (a soilbin extension: the physical unit, e.g. "N", "mm2"), and
// `constraints` (`required`, `minimum`, `maximum`, `enum`); `missingValues` (default [""]);
// `primaryKey` (a name or a list of names: no two rows may share it); and `fieldsMatch`
// ("exact" requires the same columns in the same order, "equal" the same set, "subset"/"superset"
// allow the table to have additional columns: the default here is "superset", which is what
// tools that read some columns of a wider table need).
#ifndef SOILBIN_IO_TABLE_SCHEMA_H_
#define SOILBIN_IO_TABLE_SCHEMA_H_

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/io/csv_table.h"

namespace soilbin::io {

enum class FieldType { kString, kNumber, kInteger, kBoolean, kAny };
const char* ToString(FieldType t);
Result<FieldType> FieldTypeFromString(std::string_view s);

enum class FieldsMatch { kExact, kEqual, kSuperset };

struct FieldSchema {
  std::string name;
  FieldType type = FieldType::kAny;
  std::string title;
  std::string description;
  std::string unit;
  bool required = false;
  std::optional<double> minimum;
  std::optional<double> maximum;
  std::vector<std::string> enum_values;
};

struct TableSchema {
  std::string source;  // Where the schema came from, for messages.
  std::vector<FieldSchema> fields;
  std::vector<std::string> missing_values = {""};
  std::vector<std::string> primary_key;
  FieldsMatch fields_match = FieldsMatch::kSuperset;

  const FieldSchema* Find(std::string_view name) const;
};

Result<TableSchema> ParseTableSchema(std::string_view json_text, std::string source_name);
Result<TableSchema> ReadTableSchema(const std::filesystem::path& path);

// Checks `table` against `schema`. On failure the message lists every problem found (up to
// `max_errors`), each as "file:line:column 'field': what was found, what was expected".
Status ValidateTable(const CsvTable& table, const TableSchema& schema, int max_errors = 20);

}  // namespace soilbin::io

#endif  // SOILBIN_IO_TABLE_SCHEMA_H_
