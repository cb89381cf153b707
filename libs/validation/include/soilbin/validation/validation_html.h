// The HTML validation report: the tables of report_format.h with their figures, in one
// self-contained file (report/html_report.h).
//
// Per response:
//  - a parity plot: simulated against measured, the 1:1 line and ±10 % lines, horizontal error
//    bars of ±1 SD of the measured mean (the replicate scatter, not the standard error);
//  - the standardised residual z = (ŷ − y)/SE against each factor, with the ±2 SE band shaded, so
//    a trend with speed or depth (a missing effect) stands out from scatter;
//  - the validation table with every |z| > 2 cell marked (|z| > 3 in red).
// Figures are also written as PNG and SVG next to the report (figures/<prefix>_<response>.*),
// for papers.
#ifndef SOILBIN_VALIDATION_VALIDATION_HTML_H_
#define SOILBIN_VALIDATION_VALIDATION_HTML_H_

#include <filesystem>
#include <string>

#include "soilbin/core/status.h"
#include "soilbin/validation/report_format.h"
#include "soilbin/validation/validation_table.h"

namespace soilbin::validation {

struct HtmlReportOptions {
  std::filesystem::path out_dir = ".";  // Figures go to out_dir/figures/.
  std::string prefix = "validation";
  double parity_band_pct = 10.0;  // The ±lines of the parity plot.
  FormatOptions format;
  bool IsValid(std::string* error) const;
};

struct HtmlReportSummary {
  std::filesystem::path html;
  std::vector<std::filesystem::path> figures;
};

// Renders the figures (gnuplot must be installed) and writes out_dir/<prefix>.html atomically.
Result<HtmlReportSummary> WriteValidationHtml(const ValidationReport& report,
                                              const HtmlReportOptions& options);

}  // namespace soilbin::validation

#endif  // SOILBIN_VALIDATION_VALIDATION_HTML_H_
