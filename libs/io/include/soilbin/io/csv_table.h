// A CSV table read whole into memory, with the source position of every cell kept, so that every
// error can name the file, the line and the column.
//
// Dialect: RFC 4180 (fields may be double-quoted, "" is a literal quote, quoted fields may hold
// the delimiter), one header row, LF or CRLF line ends, an optional UTF-8 byte-order mark, and
// lines starting with the comment character (default '#') or blank lines skipped. Every data row
// must have as many fields as the header.
#ifndef SOILBIN_IO_CSV_TABLE_H_
#define SOILBIN_IO_CSV_TABLE_H_

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::io {

struct CsvReadOptions {
  char delimiter = ',';
  char comment = '#';  // '\0' disables comment lines.
};

class CsvTable {
 public:
  CsvTable() = default;
  CsvTable(std::string source, std::vector<std::string> header,
           std::vector<std::vector<std::string>> rows, std::vector<int> row_lines);

  const std::string& source() const { return source_; }
  const std::vector<std::string>& header() const { return header_; }
  std::size_t num_rows() const { return rows_.size(); }
  std::size_t num_columns() const { return header_.size(); }
  const std::string& cell(std::size_t row, std::size_t column) const;
  int line_of_row(std::size_t row) const { return row_lines_[row]; }

  bool HasColumn(std::string_view name) const;
  // The error lists the columns the table does have.
  Result<std::size_t> ColumnIndex(std::string_view name) const;
  // The cell as a number; the error reads "file:line:column 'name': expected a number, found '…'".
  Result<double> Number(std::size_t row, std::size_t column) const;
  // Like Number, but an empty cell gives `fallback` (for optional columns such as SD).
  Result<double> NumberOr(std::size_t row, std::size_t column, double fallback) const;
  // "file:line" of a data row, for messages.
  std::string Where(std::size_t row) const;

 private:
  std::string source_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<int> row_lines_;
};

Result<CsvTable> ParseCsv(std::string_view text, std::string source_name,
                          const CsvReadOptions& options = {});
Result<CsvTable> ReadCsvFile(const std::filesystem::path& path, const CsvReadOptions& options = {});

// Quotes a field when it holds the delimiter, a quote, or a line break.
std::string CsvEscape(std::string_view field, char delimiter = ',');
// Header plus rows, LF line ends, every line terminated.
std::string FormatCsv(const std::vector<std::string>& header,
                      const std::vector<std::vector<std::string>>& rows, char delimiter = ',');

}  // namespace soilbin::io

#endif  // SOILBIN_IO_CSV_TABLE_H_
