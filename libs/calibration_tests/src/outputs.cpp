#include "outputs.h"

#include <fmt/format.h>

#include <cmath>

#include "soilbin/core/file_util.h"

namespace soilbin::calibration_tests::internal {
namespace {

std::string Number(double v) {
  if (!std::isfinite(v)) return "";
  return fmt::format("{:.10g}", v);
}

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

Status WriteCurveCsv(const std::filesystem::path& path, const std::vector<Column>& columns) {
  std::string text;
  std::size_t rows = columns.empty() ? 0 : columns[0].values->size();
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c].values->size() != rows)
      return InternalError("curve columns of unequal length for " + path.string());
    text += (c ? "," : "") + columns[c].name;
  }
  text += "\n";
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c)
      text += (c ? "," : "") + Number((*columns[c].values)[r]);
    text += "\n";
  }
  return WriteFileAtomically(path, text);
}

Field Num(std::string name, double v) { return Field{std::move(name), v, "", false}; }
Field Text(std::string name, std::string v) {
  return Field{std::move(name), 0, std::move(v), true};
}

Status WriteResultRow(const std::filesystem::path& stem, const std::vector<Field>& fields,
                      std::vector<std::filesystem::path>* written) {
  std::string header, row, json = "{\n";
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const Field& f = fields[i];
    header += (i ? "," : "") + f.name;
    row += (i ? "," : "") + (f.is_text ? f.text : Number(f.number));
    json += fmt::format(
        "  {}: {}{}\n", JsonString(f.name),
        f.is_text ? JsonString(f.text) : (std::isfinite(f.number) ? Number(f.number) : "null"),
        i + 1 < fields.size() ? "," : "");
  }
  json += "}\n";
  std::filesystem::path csv = stem, js = stem;
  csv += ".csv";
  js += ".json";
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(csv, header + "\n" + row + "\n"));
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(js, json));
  if (written) {
    written->push_back(csv);
    written->push_back(js);
  }
  return Status::Ok();
}

}  // namespace soilbin::calibration_tests::internal
