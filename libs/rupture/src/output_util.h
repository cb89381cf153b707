// Helpers shared by the commands' table and JSON writers (private to libs/rupture).
#ifndef SOILBIN_RUPTURE_SRC_OUTPUT_UTIL_H_
#define SOILBIN_RUPTURE_SRC_OUTPUT_UTIL_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "soilbin/profile/rupture.h"

namespace soilbin::rupture::internal {

// `v` with `digits` decimals; empty for NaN and infinities (an empty CSV cell).
std::string Fmt(double v, int digits = 3);
// Characters that are safe in output file names; "frame" for an empty name.
std::string SafeName(std::string s);
// A CSV field, quoted when it holds a comma, a quote or a newline (newlines become spaces).
std::string CsvField(const std::string& s);

struct Stats {
  int n = 0;
  double mean = std::nan("");
  double sd = std::nan("");  // n - 1 denominator; NaN for n < 2.
};
Stats MeanSd(const std::vector<double>& v);

nlohmann::json JsonNumber(double v);  // null for NaN and infinities.
nlohmann::json RuptureJson(const profile::RuptureSummary& r);

}  // namespace soilbin::rupture::internal

#endif  // SOILBIN_RUPTURE_SRC_OUTPUT_UTIL_H_
