#include "soilbin/profile/profile_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "soilbin/core/file_util.h"
#include "soilbin/core/strings.h"

namespace soilbin::profile {
namespace {

std::vector<std::string_view> Lines(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    out.push_back(line);
    start = end + 1;
  }
  return out;
}

std::string_view StripBom(std::string_view text) {
  if (StartsWith(text, "\xEF\xBB\xBF")) text.remove_prefix(3);
  return text;
}

// Splits on tabs, commas, semicolons or runs of spaces.
std::vector<std::string_view> Fields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() &&
           (line[i] == ' ' || line[i] == '\t' || line[i] == ',' || line[i] == ';')) {
      // A delimiter other than a space separates an empty field, ImageJ writes none.
      ++i;
    }
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != ',' &&
           line[j] != ';') {
      ++j;
    }
    out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

}  // namespace

bool ImageJOptions::IsValid(std::string* error) const {
  if (!(mm_per_unit > 0.0) || !std::isfinite(mm_per_unit)) {
    *error = fmt::format("mm_per_unit must be a positive number, got {}", mm_per_unit);
    return false;
  }
  return true;
}

Result<std::vector<ProfilePoint>> ParseProfileCsv(std::string_view text,
                                                  const std::string& source) {
  const auto lines = Lines(StripBom(text));
  std::size_t line_no = 0;
  int x_col = -1, z_col = -1;
  std::size_t num_cols = 0;
  std::vector<ProfilePoint> points;
  for (std::string_view raw : lines) {
    ++line_no;
    const std::string_view line = Trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const auto cells = Split(line, ',');
    if (x_col < 0) {
      for (std::size_t c = 0; c < cells.size(); ++c) {
        const std::string name = ToLower(Trim(cells[c]));
        if (name == "x_mm") x_col = static_cast<int>(c);
        if (name == "z_mm") z_col = static_cast<int>(c);
      }
      if (x_col < 0 || z_col < 0) {
        return ParseError(
            fmt::format("{}:{}: expected a header with columns x_mm and z_mm, found '{}'", source,
                        line_no, std::string(line)));
      }
      num_cols = cells.size();
      continue;
    }
    if (cells.size() != num_cols) {
      return ParseError(fmt::format("{}:{}: expected {} fields, found {}", source, line_no,
                                    num_cols, cells.size()));
    }
    const auto x = ParseDouble(cells[static_cast<std::size_t>(x_col)]);
    const auto z = ParseDouble(cells[static_cast<std::size_t>(z_col)]);
    if (!x || !z || !std::isfinite(*x) || !std::isfinite(*z)) {
      return ParseError(fmt::format("{}:{}: expected finite numbers for x_mm and z_mm, found '{}'",
                                    source, line_no, std::string(line)));
    }
    points.push_back({*x, *z});
  }
  if (x_col < 0) return ParseError(fmt::format("{}: empty file, expected x_mm,z_mm", source));
  if (points.empty()) return DataError(fmt::format("{}: no profile points", source));
  return points;
}

Result<std::vector<ProfilePoint>> ReadProfileCsv(const std::filesystem::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParseProfileCsv(text, path.string());
}

Result<std::vector<ProfilePoint>> ParseImageJCoordinates(std::string_view text,
                                                         const std::string& source,
                                                         const ImageJOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError("ImageJ options: " + error);
  const auto lines = Lines(StripBom(text));
  std::vector<ProfilePoint> points;
  std::size_t line_no = 0;
  bool seen_data = false;
  for (std::string_view raw : lines) {
    ++line_no;
    const std::string_view line = Trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const auto fields = Fields(line);
    std::vector<double> values;
    bool numeric = true;
    for (auto f : fields) {
      const auto v = ParseDouble(f);
      if (!v || !std::isfinite(*v)) {
        numeric = false;
        break;
      }
      values.push_back(*v);
    }
    if (!numeric) {
      if (!seen_data && points.empty()) continue;  // A header line such as " \tX\tY".
      return ParseError(fmt::format("{}:{}: expected X and Y numbers, found '{}'", source, line_no,
                                    std::string(line)));
    }
    if (values.size() < 2 || values.size() > 3) {
      return ParseError(fmt::format("{}:{}: expected 2 values (X Y) or 3 (index X Y), found {}",
                                    source, line_no, values.size()));
    }
    seen_data = true;
    const double X = values[values.size() - 2];
    const double Y = values[values.size() - 1];
    points.push_back({X * options.mm_per_unit, (options.y_down ? -Y : Y) * options.mm_per_unit});
  }
  if (points.size() < 2) {
    return DataError(fmt::format("{}: expected an ImageJ XY coordinate list, found {} points",
                                 source, points.size()));
  }
  if (points.back().x_mm < points.front().x_mm) std::reverse(points.begin(), points.end());
  return points;
}

Result<std::vector<ProfilePoint>> ReadImageJCoordinates(const std::filesystem::path& path,
                                                        const ImageJOptions& options) {
  SOILBIN_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParseImageJCoordinates(text, path.string(), options);
}

std::string FormatProfileCsv(const std::vector<ProfilePoint>& points) {
  std::string out = "x_mm,z_mm\n";
  for (const auto& p : points) {
    out += FormatDoubleRoundTrip(p.x_mm);
    out += ',';
    out += FormatDoubleRoundTrip(p.z_mm);
    out += '\n';
  }
  return out;
}

}  // namespace soilbin::profile
