#include "soilbin/io/csv_table.h"

#include <fmt/format.h>

#include "soilbin/core/file_util.h"
#include "soilbin/core/strings.h"

namespace soilbin::io {

CsvTable::CsvTable(std::string source, std::vector<std::string> header,
                   std::vector<std::vector<std::string>> rows, std::vector<int> row_lines)
    : source_(std::move(source)),
      header_(std::move(header)),
      rows_(std::move(rows)),
      row_lines_(std::move(row_lines)) {
  SOILBIN_CHECK_EQ(rows_.size(), row_lines_.size());
}

const std::string& CsvTable::cell(std::size_t row, std::size_t column) const {
  SOILBIN_CHECK_LT(row, rows_.size());
  SOILBIN_CHECK_LT(column, rows_[row].size());
  return rows_[row][column];
}

bool CsvTable::HasColumn(std::string_view name) const {
  for (const auto& h : header_)
    if (h == name) return true;
  return false;
}

Result<std::size_t> CsvTable::ColumnIndex(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  std::string have;
  for (const auto& h : header_) have += (have.empty() ? "" : ", ") + h;
  return NotFoundError(
      fmt::format("{}:1: no column '{}' (the header has: {})", source_, name, have));
}

std::string CsvTable::Where(std::size_t row) const {
  return fmt::format("{}:{}", source_, row_lines_[row]);
}

Result<double> CsvTable::Number(std::size_t row, std::size_t column) const {
  const std::string& text = cell(row, column);
  const auto v = ParseDouble(text);
  if (!v) {
    return ParseError(fmt::format("{}:{}:{} '{}': expected a number, found '{}'", source_,
                                  row_lines_[row], column + 1, header_[column], text));
  }
  return *v;
}

Result<double> CsvTable::NumberOr(std::size_t row, std::size_t column, double fallback) const {
  if (Trim(cell(row, column)).empty()) return fallback;
  return Number(row, column);
}

Result<CsvTable> ParseCsv(std::string_view text, std::string source_name,
                          const CsvReadOptions& options) {
  if (StartsWith(text, "\xEF\xBB\xBF")) text.remove_prefix(3);
  std::vector<std::vector<std::string>> records;
  std::vector<int> record_lines;
  std::vector<std::string> fields;
  std::string field;
  int line = 1;
  int record_line = 1;
  bool in_quotes = false;
  bool at_record_start = true;
  bool field_was_quoted = false;
  std::size_t i = 0;
  auto end_record = [&]() {
    fields.push_back(std::move(field));
    field.clear();
    bool blank = fields.size() == 1 && Trim(fields[0]).empty() && !field_was_quoted;
    if (!blank) {
      records.push_back(std::move(fields));
      record_lines.push_back(record_line);
    }
    fields.clear();
    field_was_quoted = false;
    at_record_start = true;
  };
  while (i < text.size()) {
    const char c = text[i];
    if (at_record_start) {
      record_line = line;
      at_record_start = false;
      if (options.comment != '\0' && c == options.comment) {
        while (i < text.size() && text[i] != '\n') ++i;
        if (i < text.size()) ++i;
        ++line;
        at_record_start = true;
        continue;
      }
    }
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field.push_back('"');
          i += 2;
          continue;
        }
        in_quotes = false;
        ++i;
        continue;
      }
      if (c == '\n') ++line;
      field.push_back(c);
      ++i;
      continue;
    }
    if (c == '"' && Trim(field).empty()) {
      field.clear();
      in_quotes = true;
      field_was_quoted = true;
      ++i;
      continue;
    }
    if (c == options.delimiter) {
      fields.push_back(std::move(field));
      field.clear();
      ++i;
      continue;
    }
    if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') {
      ++i;
      continue;
    }
    if (c == '\n') {
      end_record();
      ++line;
      ++i;
      continue;
    }
    field.push_back(c);
    ++i;
  }
  if (in_quotes) {
    return ParseError(fmt::format("{}:{}: a quoted field is not closed before the end of the file",
                                  source_name, record_line));
  }
  if (!at_record_start) end_record();
  if (records.empty()) {
    return ParseError(fmt::format("{}: empty file, expected a header row", source_name));
  }
  std::vector<std::string> header;
  for (auto& h : records.front()) header.emplace_back(Trim(h));
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (header[c].empty())
      return ParseError(fmt::format("{}:{}:{}: empty column name in the header", source_name,
                                    record_lines.front(), c + 1));
    for (std::size_t d = 0; d < c; ++d)
      if (header[d] == header[c])
        return ParseError(fmt::format("{}:{}:{}: column '{}' appears twice in the header",
                                      source_name, record_lines.front(), c + 1, header[c]));
  }
  std::vector<std::vector<std::string>> rows(records.begin() + 1, records.end());
  std::vector<int> lines(record_lines.begin() + 1, record_lines.end());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != header.size()) {
      return ParseError(fmt::format("{}:{}: {} fields, expected {} as in the header", source_name,
                                    lines[r], rows[r].size(), header.size()));
    }
  }
  return CsvTable(std::move(source_name), std::move(header), std::move(rows), std::move(lines));
}

Result<CsvTable> ReadCsvFile(const std::filesystem::path& path, const CsvReadOptions& options) {
  SOILBIN_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParseCsv(text, path.string(), options);
}

std::string CsvEscape(std::string_view field, char delimiter) {
  if (field.find_first_of(std::string{delimiter, '"', '\n', '\r'}) == std::string_view::npos)
    return std::string(field);
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
  return out;
}

std::string FormatCsv(const std::vector<std::string>& header,
                      const std::vector<std::vector<std::string>>& rows, char delimiter) {
  std::string out;
  auto append_row = [&](const std::vector<std::string>& row) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i > 0) out.push_back(delimiter);
      out += CsvEscape(row[i], delimiter);
    }
    out.push_back('\n');
  };
  append_row(header);
  for (const auto& r : rows) append_row(r);
  return out;
}

}  // namespace soilbin::io
