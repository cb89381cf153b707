// Renders a ValidationReport in the layout of the article's Tables 6 and 7: one row per
// condition (factors, measured mean, SD, n, simulated value, RE, and the residual in standard
// errors), then AARE, RMSE and R² as summary rows. The RE denominator is always stated.
#ifndef SOILBIN_VALIDATION_REPORT_FORMAT_H_
#define SOILBIN_VALIDATION_REPORT_FORMAT_H_

#include <string>
#include <string_view>

#include "soilbin/core/status.h"
#include "soilbin/validation/validation_table.h"

namespace soilbin::validation {

enum class TableFormat { kMarkdown, kCsv, kLatex, kJson };
const char* ToString(TableFormat f);                            // "md", "csv", "tex", "json"
Result<TableFormat> TableFormatFromString(std::string_view s);  // accepts the names above

struct FormatOptions {
  int value_decimals = 1;   // Measured and simulated values (the article prints one decimal).
  int re_decimals = 1;      // RE per row.
  int metric_decimals = 2;  // AARE and RMSE.
  // Provenance recorded in JSON and as a comment in the other formats; empty to omit.
  std::string generator;
};

// The sentence that states the RE definition, e.g.
// "RE = (DEM − Experiment) / Experiment × 100 % (Eq. 2; denominator: measured)".
std::string DescribeDenominator(const ValidationReport& report);

std::string FormatMarkdown(const ValidationReport& report, const FormatOptions& options = {});
// Long format: one line per response and condition, full precision (round-trip doubles).
std::string FormatCsv(const ValidationReport& report);
// One line per response: n, AARE, RMSE, MAE, bias, R², χ², p and the counts beyond 2 and 3 SE.
std::string FormatSummaryCsv(const ValidationReport& report);
std::string FormatLatex(const ValidationReport& report, const FormatOptions& options = {});
std::string FormatJson(const ValidationReport& report, const FormatOptions& options = {});

std::string Format(const ValidationReport& report, TableFormat format,
                   const FormatOptions& options = {});

}  // namespace soilbin::validation

#endif  // SOILBIN_VALIDATION_REPORT_FORMAT_H_
