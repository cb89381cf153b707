// Small, locale-independent text helpers used by the parsers.
#ifndef SOILBIN_CORE_STRINGS_H_
#define SOILBIN_CORE_STRINGS_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace soilbin {

std::string_view Trim(std::string_view s);
std::vector<std::string_view> Split(std::string_view s, char delimiter);
// "a, b,,c" -> {"a", "b", "c"}: the trimmed, non-empty parts of a delimited list (flag values).
std::vector<std::string> SplitList(std::string_view s, char delimiter = ',');
bool StartsWith(std::string_view s, std::string_view prefix);
bool EndsWith(std::string_view s, std::string_view suffix);
std::string ToLower(std::string_view s);

// Parses the whole of `s` (after trimming) as a double in the C locale: "1.5", "-5.02E-015",
// "nan" and "inf" are accepted; "", "1.5x" and "1,5" are not (std::nullopt). With
// `decimal_comma`, ',' is the decimal separator instead of '.'.
std::optional<double> ParseDouble(std::string_view s, bool decimal_comma = false);

// Formats a double in the shortest form that reads back to the same value ("%.17g"-exact).
std::string FormatDoubleRoundTrip(double v);

}  // namespace soilbin

#endif  // SOILBIN_CORE_STRINGS_H_
