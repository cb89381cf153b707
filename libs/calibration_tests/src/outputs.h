// Result files shared by the virtual tests: a CSV curve, a one-row result CSV and the same row
// as a JSON object, all written atomically.
#ifndef SOILBIN_CALIBRATION_TESTS_OUTPUTS_H_
#define SOILBIN_CALIBRATION_TESTS_OUTPUTS_H_

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::calibration_tests::internal {

struct Column {
  std::string name;
  const std::vector<double>* values;
};
// Writes columns of equal length with a header row.
Status WriteCurveCsv(const std::filesystem::path& path, const std::vector<Column>& columns);

// A value of the one-row result: a number, or text when `text` is set.
struct Field {
  std::string name;
  double number = 0;
  std::string text;
  bool is_text = false;
};
Field Num(std::string name, double v);
Field Text(std::string name, std::string v);
// <stem>.csv (header + one row) and <stem>.json (one object).
Status WriteResultRow(const std::filesystem::path& stem, const std::vector<Field>& fields,
                      std::vector<std::filesystem::path>* written);

}  // namespace soilbin::calibration_tests::internal

#endif  // SOILBIN_CALIBRATION_TESTS_OUTPUTS_H_
