#include "soilbin/io/dem_traces.h"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>

#include "soilbin/core/file_util.h"
#include "soilbin/core/numbers.h"
#include "soilbin/core/strings.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/io/units.h"

namespace soilbin::io {
namespace {

struct TraceLine {
  int number;  // 1-based.
  std::string_view text;
};

std::vector<TraceLine> SplitTraceLines(std::string_view text) {
  if (StartsWith(text, "\xEF\xBB\xBF")) text.remove_prefix(3);
  std::vector<TraceLine> lines;
  int number = 1;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({number++, line});
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
  return lines;
}

// Splits one line at `delimiter`, honouring double quotes ("" inside quotes is a quote). Fields are
// trimmed; a trailing empty field (a line ending in the delimiter) is dropped.
std::vector<std::string> SplitFields(std::string_view line, char delimiter) {
  std::vector<std::string> fields;
  std::string field;
  bool in_quotes = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field.push_back('"');
        ++i;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        field.push_back(c);
      }
    } else if (c == '"') {
      in_quotes = true;
    } else if (c == delimiter) {
      fields.emplace_back(Trim(field));
      field.clear();
    } else {
      field.push_back(c);
    }
  }
  fields.emplace_back(Trim(field));
  if (fields.size() > 1 && fields.back().empty()) fields.pop_back();
  return fields;
}

std::vector<std::string> SplitWhitespace(std::string_view line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) out.emplace_back(line.substr(start, i - start));
  }
  return out;
}

bool IsBlank(std::string_view s) { return Trim(s).empty(); }

// A label split into lowercase words of letters and digits: "Q01: Total Force X (N)" ->
// {"q01", "total", "force", "x", "n"}.
std::vector<std::string> Words(std::string_view label) {
  std::vector<std::string> words;
  std::string word;
  for (char c : label) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      word.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    } else if (!word.empty()) {
      words.push_back(std::move(word));
      word.clear();
    }
  }
  if (!word.empty()) words.push_back(std::move(word));
  return words;
}

// The unit written at the end of a label in parentheses or brackets, or "" if none.
std::string TrailingUnit(std::string_view label) {
  label = Trim(label);
  if (label.empty()) return "";
  const char close = label.back();
  const char open = close == ')' ? '(' : close == ']' ? '[' : '\0';
  if (open == '\0') return "";
  const std::size_t pos = label.rfind(open);
  if (pos == std::string_view::npos) return "";
  return std::string(Trim(label.substr(pos + 1, label.size() - pos - 2)));
}

// The label without its trailing unit, trimmed.
std::string LabelName(std::string_view label) {
  label = Trim(label);
  const std::string unit = TrailingUnit(label);
  if (!unit.empty() || (!label.empty() && (label.back() == ')' || label.back() == ']'))) {
    const std::size_t pos = label.rfind(label.back() == ')' ? '(' : '[');
    if (pos != std::string_view::npos) label = Trim(label.substr(0, pos));
  }
  return std::string(label);
}

bool LabelMatches(std::string_view label, std::string_view wanted) {
  return ToLower(Trim(label)) == ToLower(Trim(wanted)) ||
         ToLower(LabelName(label)) == ToLower(Trim(wanted));
}

bool IsTimeLabel(std::string_view label) {
  const auto w = Words(label);
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i] == "timestep") return false;
    if (w[i] == "time") return !(i + 1 < w.size() && w[i + 1] == "step");
  }
  return false;
}

// 'x', 'y' or 'z' when the label names a force component, else '\0'.
char ForceComponent(std::string_view label) {
  const auto w = Words(label);
  bool force_seen = false;
  for (const auto& word : w) {
    if (word == "fx" || word == "fy" || word == "fz") return word[1];
    if (word == "force") {
      force_seen = true;
    } else if (force_seen && (word == "x" || word == "y" || word == "z")) {
      return word[0];
    }
  }
  return '\0';
}

// Conversion factor to SI for the unit in `label`, or an error naming the column.
Result<double> UnitFactor(std::string_view label, Quantity expected, const std::string& where) {
  const std::string symbol = TrailingUnit(label);
  if (symbol.empty()) return 1.0;
  const auto unit = ParseUnit(symbol);
  if (!unit || unit->quantity != expected) {
    return ParseError(fmt::format(
        "{} '{}': unit '{}' is not a {} unit (expected {})", where, label, symbol,
        ToString(expected),
        expected == Quantity::kForce ? KnownForceUnits() : std::string("s, ms, us, min, h")));
  }
  return unit->to_si;
}

// Checks time order and finiteness; `lines` holds the source line of each sample.
Status CheckTrace(const DemForceTrace& trace, const std::vector<int>& lines) {
  if (trace.size() == 0)
    return DataError(fmt::format("{}: no data rows, expected at least one sample", trace.source));
  for (std::size_t i = 0; i < trace.size(); ++i) {
    if (!std::isfinite(trace.time_s[i]))
      return DataError(fmt::format("{}:{}: time is {}, expected a finite number", trace.source,
                                   lines[i], trace.time_s[i]));
    const double f[3] = {trace.fx_n[i], trace.fy_n[i], trace.fz_n[i]};
    for (int k = 0; k < 3; ++k) {
      if (std::isinf(f[k]))
        return DataError(fmt::format("{}:{}: F{} is infinite, expected a finite force",
                                     trace.source, lines[i], "xyz"[k]));
    }
    if (std::isnan(trace.fx_n[i]))
      return DataError(
          fmt::format("{}:{}: Fx is NaN, expected a finite force", trace.source, lines[i]));
    if (i > 0 && !(trace.time_s[i] > trace.time_s[i - 1]))
      return DataError(fmt::format(
          "{}:{}: time {} s is not after {} s on line {}, expected strictly increasing time",
          trace.source, lines[i], trace.time_s[i], trace.time_s[i - 1], lines[i - 1]));
  }
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------------
// EDEM

bool AllNumeric(const std::vector<std::string>& fields, bool decimal_comma) {
  if (fields.size() < 2) return false;
  for (const auto& f : fields)
    if (!ParseDouble(f, decimal_comma)) return false;
  return true;
}

// Finds the column for one role: the label given in the options, or the automatic choice.
Result<int> PickColumn(const std::vector<std::string>& labels, const std::string& wanted,
                       const std::string& option_name, const std::string& where,
                       const std::function<bool(const std::string&)>& automatic,
                       const std::string& role, bool required) {
  if (!wanted.empty()) {
    for (std::size_t i = 0; i < labels.size(); ++i)
      if (LabelMatches(labels[i], wanted)) return static_cast<int>(i);
    return NotFoundError(fmt::format("{}: no column labelled '{}' ({}); the labels are: '{}'",
                                     where, wanted, option_name, fmt::join(labels, "', '")));
  }
  std::vector<int> candidates;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (automatic(labels[i])) candidates.push_back(static_cast<int>(i));
  if (candidates.size() > 1) {
    std::vector<std::string> names;
    for (int c : candidates) names.push_back(labels[c]);
    return InvalidArgumentError(
        fmt::format("{}: {} columns could be the {}: '{}'; choose one with {}", where,
                    candidates.size(), role, fmt::join(names, "', '"), option_name));
  }
  if (candidates.empty()) {
    if (!required) return -1;
    return NotFoundError(
        fmt::format("{}: no {} column, expected a label like {}; the labels are: "
                    "'{}' (or name it with {})",
                    where, role, role == "time" ? "'Time (s)'" : "'Total Force X (N)'",
                    fmt::join(labels, "', '"), option_name));
  }
  return candidates[0];
}

Result<DemForceTrace> ParseEdem(const std::vector<TraceLine>& lines, const std::string& source,
                                const DemTraceReadOptions& options) {
  // The delimiter is the first of ',', tab, ';' that splits some line into two or more numbers.
  char delimiter = '\0';
  bool decimal_comma = false;
  std::size_t first_data = lines.size();
  for (char d : {',', '\t', ';'}) {
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const auto fields = SplitFields(lines[i].text, d);
      const bool comma = d == ';' && !AllNumeric(fields, false) && AllNumeric(fields, true);
      if (AllNumeric(fields, comma)) {
        delimiter = d;
        decimal_comma = comma;
        first_data = i;
        break;
      }
    }
    if (delimiter != '\0') break;
  }
  if (delimiter == '\0')
    return ParseError(fmt::format(
        "{}: no numeric data rows, expected rows of time and force values separated by ',', ';' "
        "or tab after the header",
        source));
  std::size_t label_index = first_data;
  while (label_index > 0 && IsBlank(lines[label_index - 1].text)) --label_index;
  if (label_index == 0)
    return ParseError(fmt::format(
        "{}:{}: the data rows have no column-label row above them, expected a row of labels such "
        "as 'Time (s),Total Force X (N),...' (export without 'Omit All Text')",
        source, lines[first_data].number));
  const TraceLine& label_line = lines[label_index - 1];
  const std::vector<std::string> labels = SplitFields(label_line.text, delimiter);
  const std::string where = fmt::format("{}:{}", source, label_line.number);

  SOILBIN_ASSIGN_OR_RETURN(const int t_col,
                           PickColumn(
                               labels, options.time_column, "time_column", where,
                               [](const std::string& l) { return IsTimeLabel(l); }, "time", true));
  int f_col[3];
  const std::string* wanted[3] = {&options.fx_column, &options.fy_column, &options.fz_column};
  const char* option_names[3] = {"fx_column", "fy_column", "fz_column"};
  for (int k = 0; k < 3; ++k) {
    const char component = "xyz"[k];
    SOILBIN_ASSIGN_OR_RETURN(
        f_col[k], PickColumn(
                      labels, *wanted[k], option_names[k], where,
                      [component](const std::string& l) { return ForceComponent(l) == component; },
                      fmt::format("force {}", static_cast<char>(std::toupper(component))), k == 0));
  }
  const auto col_where = [&](int c) { return fmt::format("{}:{}", where, c + 1); };
  SOILBIN_ASSIGN_OR_RETURN(const double t_scale,
                           UnitFactor(labels[t_col], Quantity::kTime, col_where(t_col)));
  double f_scale[3] = {1.0, 1.0, 1.0};
  for (int k = 0; k < 3; ++k) {
    if (f_col[k] < 0) continue;
    SOILBIN_ASSIGN_OR_RETURN(f_scale[k],
                             UnitFactor(labels[f_col[k]], Quantity::kForce, col_where(f_col[k])));
  }

  DemForceTrace trace;
  trace.source = source;
  trace.format = DemTraceFormat::kEdemCsv;
  trace.column_labels = {labels[t_col]};
  for (int k = 0; k < 3; ++k) trace.column_labels.push_back(f_col[k] < 0 ? "" : labels[f_col[k]]);
  std::vector<int> sample_lines;
  for (std::size_t i = label_index; i < lines.size(); ++i) {
    if (IsBlank(lines[i].text)) continue;
    const auto fields = SplitFields(lines[i].text, delimiter);
    if (fields.size() != labels.size())
      return ParseError(fmt::format("{}:{}: {} fields, expected {} as in the label row (line {})",
                                    source, lines[i].number, fields.size(), labels.size(),
                                    label_line.number));
    auto number = [&](int c) -> Result<double> {
      const auto v = ParseDouble(fields[c], decimal_comma);
      if (!v)
        return ParseError(fmt::format("{}:{}:{} '{}': expected a number, found '{}'", source,
                                      lines[i].number, c + 1, labels[c], fields[c]));
      return *v;
    };
    SOILBIN_ASSIGN_OR_RETURN(const double t, number(t_col));
    trace.time_s.push_back(t * t_scale);
    std::vector<double>* out[3] = {&trace.fx_n, &trace.fy_n, &trace.fz_n};
    for (int k = 0; k < 3; ++k) {
      if (f_col[k] < 0) {
        out[k]->push_back(kNaN);
        continue;
      }
      SOILBIN_ASSIGN_OR_RETURN(const double f, number(f_col[k]));
      out[k]->push_back(f * f_scale[k]);
    }
    sample_lines.push_back(lines[i].number);
  }
  SOILBIN_RETURN_IF_ERROR(CheckTrace(trace, sample_lines));
  return trace;
}

// ---------------------------------------------------------------------------------------------
// LIGGGHTS fix ave/time

Result<DemForceTrace> ParseLiggghts(const std::vector<TraceLine>& lines, const std::string& source,
                                    const DemTraceReadOptions& options) {
  std::vector<std::string> names;
  int names_line = 0;
  std::size_t i = 0;
  for (; i < lines.size(); ++i) {
    const std::string_view t = Trim(lines[i].text);
    if (t.empty()) continue;
    if (t.front() != '#') break;
    auto words = SplitWhitespace(t.substr(1));
    if (!words.empty() && words[0] == "TimeStep") {
      if (words.size() >= 2 && words[1] == "Number-of-rows")
        return UnimplementedError(fmt::format(
            "{}:{}: fix ave/time in vector mode ('# TimeStep Number-of-rows'), expected scalar "
            "mode: one row per output step with the force components as columns",
            source, lines[i].number));
      names = std::move(words);
      names_line = lines[i].number;
    }
  }
  if (names.empty())
    return ParseError(fmt::format(
        "{}:1: no '# TimeStep ...' header line, expected the header that LIGGGHTS fix ave/time "
        "writes ('# Time-averaged data for fix ID' then '# TimeStep f_tool[1] f_tool[2] ...')",
        source));
  if (names.size() < 2)
    return ParseError(
        fmt::format("{}:{}: the header names no value columns after TimeStep", source, names_line));
  const std::string where = fmt::format("{}:{}", source, names_line);
  int f_col[3] = {1, names.size() > 2 ? 2 : -1, names.size() > 3 ? 3 : -1};
  const std::string* wanted[3] = {&options.fx_column, &options.fy_column, &options.fz_column};
  const char* option_names[3] = {"fx_column", "fy_column", "fz_column"};
  for (int k = 0; k < 3; ++k) {
    if (wanted[k]->empty()) continue;
    f_col[k] = -1;
    for (std::size_t c = 1; c < names.size(); ++c)
      if (names[c] == *wanted[k]) f_col[k] = static_cast<int>(c);
    if (f_col[k] < 0)
      return NotFoundError(fmt::format("{}: no column '{}' ({}); the header has: {}", where,
                                       *wanted[k], option_names[k], fmt::join(names, " ")));
  }

  DemForceTrace trace;
  trace.source = source;
  trace.format = DemTraceFormat::kLiggghtsAveTime;
  trace.column_labels = {names[0]};
  for (int k = 0; k < 3; ++k) trace.column_labels.push_back(f_col[k] < 0 ? "" : names[f_col[k]]);
  std::vector<int> sample_lines;
  for (; i < lines.size(); ++i) {
    const std::string_view t = Trim(lines[i].text);
    if (t.empty() || t.front() == '#') continue;
    const auto fields = SplitWhitespace(t);
    if (fields.size() != names.size())
      return ParseError(fmt::format("{}:{}: {} values, expected {} as named on line {} ({})",
                                    source, lines[i].number, fields.size(), names.size(),
                                    names_line, fmt::join(names, " ")));
    std::int64_t step = 0;
    const auto [ptr, ec] =
        std::from_chars(fields[0].data(), fields[0].data() + fields[0].size(), step);
    if (ec != std::errc() || ptr != fields[0].data() + fields[0].size())
      return ParseError(fmt::format("{}:{}:1 'TimeStep': expected an integer step, found '{}'",
                                    source, lines[i].number, fields[0]));
    trace.time_s.push_back(static_cast<double>(step - options.step_origin) * options.timestep_s);
    std::vector<double>* out[3] = {&trace.fx_n, &trace.fy_n, &trace.fz_n};
    for (int k = 0; k < 3; ++k) {
      if (f_col[k] < 0) {
        out[k]->push_back(kNaN);
        continue;
      }
      const auto v = ParseDouble(fields[f_col[k]]);
      if (!v)
        return ParseError(fmt::format("{}:{}:{} '{}': expected a number, found '{}'", source,
                                      lines[i].number, f_col[k] + 1, names[f_col[k]],
                                      fields[f_col[k]]));
      out[k]->push_back(*v * options.force_scale);
    }
    sample_lines.push_back(lines[i].number);
  }
  SOILBIN_RETURN_IF_ERROR(CheckTrace(trace, sample_lines));
  return trace;
}

// ---------------------------------------------------------------------------------------------
// Plain CSV

Result<DemForceTrace> ParsePlain(std::string_view text, const std::string& source) {
  SOILBIN_ASSIGN_OR_RETURN(CsvTable table, ParseCsv(text, source));
  const char* roles[4] = {"time", "Fx", "Fy", "Fz"};
  const std::vector<std::string> accepted[4] = {
      {"time", "time_s", "t"}, {"fx", "fx_n"}, {"fy", "fy_n"}, {"fz", "fz_n"}};
  std::size_t col[4];
  for (int k = 0; k < 4; ++k) {
    bool found = false;
    for (std::size_t c = 0; c < table.num_columns() && !found; ++c) {
      const std::string name = ToLower(Trim(table.header()[c]));
      for (const auto& a : accepted[k])
        if (name == a) {
          col[k] = c;
          found = true;
        }
    }
    if (!found)
      return NotFoundError(
          fmt::format("{}:1: no '{}' column, expected the header time,Fx,Fy,Fz "
                      "(the header has: {})",
                      source, roles[k], fmt::join(table.header(), ",")));
  }
  DemForceTrace trace;
  trace.source = source;
  trace.format = DemTraceFormat::kPlainCsv;
  for (int k = 0; k < 4; ++k) trace.column_labels.push_back(table.header()[col[k]]);
  std::vector<int> sample_lines;
  std::vector<double>* out[4] = {&trace.time_s, &trace.fx_n, &trace.fy_n, &trace.fz_n};
  for (std::size_t r = 0; r < table.num_rows(); ++r) {
    for (int k = 0; k < 4; ++k) {
      SOILBIN_ASSIGN_OR_RETURN(const double v, table.Number(r, col[k]));
      out[k]->push_back(v);
    }
    sample_lines.push_back(table.line_of_row(r));
  }
  // A plain CSV must have all three components: NaN is a missing value here.
  for (std::size_t r = 0; r < trace.size(); ++r)
    for (int k = 2; k < 4; ++k)
      if (std::isnan((*out[k])[r]))
        return DataError(fmt::format("{}:{}:{} '{}': NaN, expected a finite force", source,
                                     sample_lines[r], col[k] + 1, table.header()[col[k]]));
  SOILBIN_RETURN_IF_ERROR(CheckTrace(trace, sample_lines));
  return trace;
}

}  // namespace

const char* ToString(DemTraceFormat format) {
  switch (format) {
    case DemTraceFormat::kAuto:
      return "auto";
    case DemTraceFormat::kEdemCsv:
      return "edem";
    case DemTraceFormat::kLiggghtsAveTime:
      return "liggghts";
    case DemTraceFormat::kPlainCsv:
      return "csv";
  }
  return "?";
}

Result<DemTraceFormat> DemTraceFormatFromString(std::string_view s) {
  for (auto f : {DemTraceFormat::kAuto, DemTraceFormat::kEdemCsv, DemTraceFormat::kLiggghtsAveTime,
                 DemTraceFormat::kPlainCsv})
    if (s == ToString(f)) return f;
  return InvalidArgumentError(
      fmt::format("unknown DEM trace format '{}', expected auto, edem, liggghts or csv", s));
}

bool DemTraceReadOptions::IsValid(std::string* error) const {
  if (!(std::isfinite(force_scale) && force_scale > 0)) {
    if (error) *error = fmt::format("force_scale must be a positive number, got {}", force_scale);
    return false;
  }
  if (format == DemTraceFormat::kLiggghtsAveTime &&
      !(std::isfinite(timestep_s) && timestep_s > 0)) {
    if (error)
      *error = fmt::format(
          "a LIGGGHTS trace needs the time step in s (timestep_s > 0, the input's `timestep`), "
          "got {}",
          timestep_s);
    return false;
  }
  if (!(std::isfinite(timestep_s) && timestep_s >= 0)) {
    if (error) *error = fmt::format("timestep_s must be >= 0, got {}", timestep_s);
    return false;
  }
  return true;
}

DemTraceFormat DetectDemTraceFormat(std::string_view text) {
  for (const TraceLine& line : SplitTraceLines(text)) {
    const std::string_view t = Trim(line.text);
    if (t.empty()) continue;
    if (t.front() == '#') {
      if (t.find("Time-averaged") != std::string_view::npos ||
          t.find("TimeStep") != std::string_view::npos)
        return DemTraceFormat::kLiggghtsAveTime;
      continue;  // A comment line of a plain CSV.
    }
    const auto fields = SplitFields(t, ',');
    if (fields.size() == 4) {
      const std::string a = ToLower(fields[0]), b = ToLower(fields[1]);
      const std::string c = ToLower(fields[2]), d = ToLower(fields[3]);
      if ((a == "time" || a == "time_s" || a == "t") && (b == "fx" || b == "fx_n") &&
          (c == "fy" || c == "fy_n") && (d == "fz" || d == "fz_n"))
        return DemTraceFormat::kPlainCsv;
    }
    return DemTraceFormat::kEdemCsv;
  }
  return DemTraceFormat::kEdemCsv;
}

Result<DemForceTrace> ParseDemTrace(std::string_view text, std::string source,
                                    const DemTraceReadOptions& options) {
  DemTraceReadOptions o = options;
  if (o.format == DemTraceFormat::kAuto) o.format = DetectDemTraceFormat(text);
  std::string error;
  if (!o.IsValid(&error)) return InvalidArgumentError(source + ": " + error);
  switch (o.format) {
    case DemTraceFormat::kEdemCsv:
      return ParseEdem(SplitTraceLines(text), source, o);
    case DemTraceFormat::kLiggghtsAveTime:
      return ParseLiggghts(SplitTraceLines(text), source, o);
    case DemTraceFormat::kPlainCsv:
      return ParsePlain(text, source);
    case DemTraceFormat::kAuto:
      break;
  }
  return InternalError("unreachable DEM trace format");
}

Result<DemForceTrace> ReadDemTrace(const std::filesystem::path& path,
                                   const DemTraceReadOptions& options) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParseDemTrace(text, path.string(), options);
}

}  // namespace soilbin::io
