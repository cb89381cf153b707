#include "soilbin/io/table_schema.h"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "soilbin/core/file_util.h"
#include "soilbin/core/strings.h"

namespace soilbin::io {

const char* ToString(FieldType t) {
  switch (t) {
    case FieldType::kString:
      return "string";
    case FieldType::kNumber:
      return "number";
    case FieldType::kInteger:
      return "integer";
    case FieldType::kBoolean:
      return "boolean";
    case FieldType::kAny:
      return "any";
  }
  return "any";
}

Result<FieldType> FieldTypeFromString(std::string_view s) {
  for (FieldType t : {FieldType::kString, FieldType::kNumber, FieldType::kInteger,
                      FieldType::kBoolean, FieldType::kAny}) {
    if (s == ToString(t)) return t;
  }
  return InvalidArgumentError(
      fmt::format("unknown field type '{}', expected string, number, integer, boolean or any", s));
}

const FieldSchema* TableSchema::Find(std::string_view name) const {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

Result<TableSchema> ParseTableSchema(std::string_view json_text, std::string source_name) {
  using nlohmann::json;
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range: a number overflows.
    return ParseError(fmt::format("{}: not valid JSON: {}", source_name, e.what()));
  }
  auto fail = [&](const std::string& path, const std::string& what) {
    return ParseError(fmt::format("{}: {}: {}", source_name, path, what));
  };
  if (!doc.is_object()) return fail("/", "expected a JSON object with a 'fields' array");
  if (!doc.contains("fields") || !doc["fields"].is_array())
    return fail("/fields", "missing, expected an array of field descriptors");
  TableSchema schema;
  schema.source = source_name;
  for (std::size_t i = 0; i < doc["fields"].size(); ++i) {
    const json& f = doc["fields"][i];
    const std::string path = fmt::format("/fields/{}", i);
    if (!f.is_object() || !f.contains("name") || !f["name"].is_string())
      return fail(path, "expected an object with a string 'name'");
    FieldSchema field;
    field.name = f["name"].get<std::string>();
    if (schema.Find(field.name) != nullptr)
      return fail(path + "/name", "field '" + field.name + "' is declared twice");
    if (f.contains("type")) {
      if (!f["type"].is_string()) return fail(path + "/type", "expected a string");
      auto t = FieldTypeFromString(f["type"].get<std::string>());
      if (!t.ok()) return fail(path + "/type", t.status().message());
      field.type = *t;
    }
    for (const char* key : {"title", "description", "unit"}) {
      if (!f.contains(key)) continue;
      if (!f[key].is_string()) return fail(path + "/" + key, "expected a string");
      const std::string v = f[key].get<std::string>();
      if (std::string_view(key) == "title") field.title = v;
      if (std::string_view(key) == "description") field.description = v;
      if (std::string_view(key) == "unit") field.unit = v;
    }
    if (f.contains("constraints")) {
      const json& c = f["constraints"];
      if (!c.is_object()) return fail(path + "/constraints", "expected an object");
      if (c.contains("required")) {
        if (!c["required"].is_boolean())
          return fail(path + "/constraints/required", "expected true or false");
        field.required = c["required"].get<bool>();
      }
      for (const char* key : {"minimum", "maximum"}) {
        if (!c.contains(key)) continue;
        if (!c[key].is_number()) return fail(path + "/constraints/" + key, "expected a number");
        (std::string_view(key) == "minimum" ? field.minimum : field.maximum) = c[key].get<double>();
      }
      if (c.contains("enum")) {
        if (!c["enum"].is_array()) return fail(path + "/constraints/enum", "expected an array");
        for (const json& v : c["enum"])
          field.enum_values.push_back(v.is_string() ? v.get<std::string>() : v.dump());
      }
    }
    schema.fields.push_back(std::move(field));
  }
  if (doc.contains("missingValues")) {
    if (!doc["missingValues"].is_array()) return fail("/missingValues", "expected an array");
    schema.missing_values.clear();
    for (const json& v : doc["missingValues"]) {
      if (!v.is_string()) return fail("/missingValues", "expected strings");
      schema.missing_values.push_back(v.get<std::string>());
    }
  }
  if (doc.contains("primaryKey")) {
    const json& pk = doc["primaryKey"];
    if (pk.is_string()) {
      schema.primary_key.push_back(pk.get<std::string>());
    } else if (pk.is_array()) {
      for (const json& v : pk) {
        if (!v.is_string()) return fail("/primaryKey", "expected field names");
        schema.primary_key.push_back(v.get<std::string>());
      }
    } else {
      return fail("/primaryKey", "expected a field name or an array of names");
    }
    for (const auto& k : schema.primary_key)
      if (schema.Find(k) == nullptr)
        return fail("/primaryKey", "names '" + k + "', which is not a declared field");
  }
  if (doc.contains("fieldsMatch")) {
    const std::string m =
        doc["fieldsMatch"].is_string() ? doc["fieldsMatch"].get<std::string>() : "";
    if (m == "exact") {
      schema.fields_match = FieldsMatch::kExact;
    } else if (m == "equal") {
      schema.fields_match = FieldsMatch::kEqual;
    } else if (m == "superset" || m == "subset" || m == "partial") {
      schema.fields_match = FieldsMatch::kSuperset;
    } else {
      return fail("/fieldsMatch", "expected 'exact', 'equal', 'subset' or 'superset'");
    }
  }
  return schema;
}

Result<TableSchema> ReadTableSchema(const std::filesystem::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParseTableSchema(text, path.string());
}

namespace {

bool IsMissing(const TableSchema& schema, std::string_view cell) {
  for (const auto& m : schema.missing_values)
    if (Trim(cell) == m) return true;
  return false;
}

// Returns an empty string when `cell` is a valid value of `field`, else what is wrong.
std::string CheckCell(const FieldSchema& field, std::string_view cell) {
  const std::string_view v = Trim(cell);
  std::optional<double> number;
  switch (field.type) {
    case FieldType::kString:
    case FieldType::kAny:
      break;
    case FieldType::kNumber:
      number = ParseDouble(v);
      if (!number) return fmt::format("found '{}', expected a number", v);
      break;
    case FieldType::kInteger:
      number = ParseDouble(v);
      if (!number || std::floor(*number) != *number || !std::isfinite(*number))
        return fmt::format("found '{}', expected an integer", v);
      break;
    case FieldType::kBoolean: {
      const std::string lower = ToLower(v);
      if (lower != "true" && lower != "false" && lower != "1" && lower != "0")
        return fmt::format("found '{}', expected true or false", v);
      break;
    }
  }
  if (number) {
    if (field.minimum && *number < *field.minimum)
      return fmt::format("found {}, expected at least {}", v, *field.minimum);
    if (field.maximum && *number > *field.maximum)
      return fmt::format("found {}, expected at most {}", v, *field.maximum);
  }
  if (!field.enum_values.empty()) {
    bool found = false;
    for (const auto& e : field.enum_values) found = found || e == v;
    if (!found) return fmt::format("found '{}', expected one of the allowed values", v);
  }
  return "";
}

}  // namespace

Status ValidateTable(const CsvTable& table, const TableSchema& schema, int max_errors) {
  std::vector<std::string> errors;
  auto add = [&](std::string e) {
    if (static_cast<int>(errors.size()) < max_errors) errors.push_back(std::move(e));
  };
  const auto& header = table.header();
  std::vector<std::optional<std::size_t>> column(schema.fields.size());
  for (std::size_t f = 0; f < schema.fields.size(); ++f) {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == schema.fields[f].name) column[f] = c;
    if (!column[f])
      add(fmt::format("{}:1: missing column '{}' (schema {})", table.source(),
                      schema.fields[f].name, schema.source));
  }
  if (schema.fields_match != FieldsMatch::kSuperset) {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (schema.Find(header[c]) == nullptr)
        add(fmt::format("{}:1:{}: column '{}' is not in schema {}", table.source(), c + 1,
                        header[c], schema.source));
  }
  if (schema.fields_match == FieldsMatch::kExact && errors.empty()) {
    for (std::size_t f = 0; f < schema.fields.size(); ++f)
      if (*column[f] != f)
        add(fmt::format("{}:1:{}: column '{}' is out of order, schema {} has it at position {}",
                        table.source(), *column[f] + 1, schema.fields[f].name, schema.source,
                        f + 1));
  }
  std::map<std::string, int> keys;
  for (std::size_t r = 0; r < table.num_rows(); ++r) {
    for (std::size_t f = 0; f < schema.fields.size(); ++f) {
      if (!column[f]) continue;
      const FieldSchema& field = schema.fields[f];
      const std::string& cell = table.cell(r, *column[f]);
      if (IsMissing(schema, cell)) {
        if (field.required)
          add(fmt::format("{}:{}:{} '{}': empty, expected a value (required)", table.source(),
                          table.line_of_row(r), *column[f] + 1, field.name));
        continue;
      }
      const std::string problem = CheckCell(field, cell);
      if (!problem.empty())
        add(fmt::format("{}:{}:{} '{}': {}", table.source(), table.line_of_row(r), *column[f] + 1,
                        field.name, problem));
    }
    if (!schema.primary_key.empty()) {
      std::string key;
      bool complete = true;
      for (const auto& k : schema.primary_key) {
        auto c = table.ColumnIndex(k);
        if (!c.ok()) {
          complete = false;
          break;
        }
        const auto number = ParseDouble(table.cell(r, *c));
        key += (number ? FormatDoubleRoundTrip(*number) : std::string(Trim(table.cell(r, *c)))) +
               "\x1f";
      }
      if (complete) {
        auto [it, inserted] = keys.emplace(key, table.line_of_row(r));
        if (!inserted)
          add(fmt::format("{}:{}: the primary key repeats line {}", table.source(),
                          table.line_of_row(r), it->second));
      }
    }
  }
  if (errors.empty()) return Status::Ok();
  std::string message = fmt::format("{} does not match its table schema:", table.source());
  for (const auto& e : errors) message += "\n  " + e;
  return DataError(message);
}

}  // namespace soilbin::io
