// Format-independent parts of the Dewesoft readers: enums, time stamps, channel lookup, sampling
// checks and channel roles.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>

#include "soilbin/core/strings.h"
#include "soilbin/io/dewesoft.h"

namespace soilbin::io {
namespace {

// Days from 1970-01-01 to y-m-d in the proleptic Gregorian calendar (H. Hinnant's algorithm).
std::int64_t DaysFromCivil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

void CivilFromDays(std::int64_t z, int* y, unsigned* m, unsigned* d) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  *d = doy - (153 * mp + 2) / 5 + 1;
  *m = mp < 10 ? mp + 3 : mp - 9;
  *y = static_cast<int>(static_cast<std::int64_t>(yoe) + era * 400 + (*m <= 2));
}

// Reads exactly `digits` decimal digits at s[*pos].
bool ReadDigits(std::string_view s, std::size_t* pos, int digits, int* out) {
  if (*pos + static_cast<std::size_t>(digits) > s.size()) return false;
  int v = 0;
  for (int i = 0; i < digits; ++i) {
    const char c = s[*pos + static_cast<std::size_t>(i)];
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  *pos += static_cast<std::size_t>(digits);
  *out = v;
  return true;
}

bool Expect(std::string_view s, std::size_t* pos, char c) {
  if (*pos >= s.size() || s[*pos] != c) return false;
  ++*pos;
  return true;
}

int MonthFromAbbreviation(std::string_view s) {
  static constexpr std::array<const char*, 12> kMonths = {"jan", "feb", "mar", "apr", "may", "jun",
                                                          "jul", "aug", "sep", "oct", "nov", "dec"};
  const std::string lower = ToLower(s);
  for (std::size_t i = 0; i < kMonths.size(); ++i)
    if (lower == kMonths[i]) return static_cast<int>(i) + 1;
  return 0;
}

// Edit distance, for "did you mean" hints on channel names.
std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string MatSafeName(std::string_view name) {
  std::string out(name);
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return out;
}

std::string AfterLastSlash(std::string_view name) {
  const auto p = name.rfind('/');
  return std::string(p == std::string_view::npos ? name : name.substr(p + 1));
}

}  // namespace

const char* ToString(ExportFormat f) {
  switch (f) {
    case ExportFormat::kText:
      return "text";
    case ExportFormat::kMat:
      return "mat";
    case ExportFormat::kDxd:
      return "dxd";
  }
  return "text";
}

std::optional<ExportFormat> ExportFormatFromString(std::string_view s) {
  for (auto f : {ExportFormat::kText, ExportFormat::kMat, ExportFormat::kDxd})
    if (s == ToString(f)) return f;
  return std::nullopt;
}

const char* ToString(TimeBase t) { return t == TimeBase::kRelative ? "relative" : "absolute"; }

std::optional<TimeBase> TimeBaseFromString(std::string_view s) {
  if (s == "relative") return TimeBase::kRelative;
  if (s == "absolute") return TimeBase::kAbsolute;
  return std::nullopt;
}

const char* ToString(DecimalSeparator d) {
  switch (d) {
    case DecimalSeparator::kAuto:
      return "auto";
    case DecimalSeparator::kPoint:
      return "point";
    case DecimalSeparator::kComma:
      return "comma";
  }
  return "auto";
}

std::optional<DecimalSeparator> DecimalSeparatorFromString(std::string_view s) {
  for (auto d : {DecimalSeparator::kAuto, DecimalSeparator::kPoint, DecimalSeparator::kComma})
    if (s == ToString(d)) return d;
  return std::nullopt;
}

const char* ToString(TimingIssueKind k) {
  switch (k) {
    case TimingIssueKind::kGap:
      return "gap";
    case TimingIssueKind::kDuplicate:
      return "duplicate";
    case TimingIssueKind::kBackwards:
      return "backwards";
  }
  return "gap";
}

std::optional<TimingIssueKind> TimingIssueKindFromString(std::string_view s) {
  for (auto k : {TimingIssueKind::kGap, TimingIssueKind::kDuplicate, TimingIssueKind::kBackwards})
    if (s == ToString(k)) return k;
  return std::nullopt;
}

const char* ToString(ChannelRole r) {
  switch (r) {
    case ChannelRole::kDraft:
      return "draft";
    case ChannelRole::kVertical:
      return "vertical";
    case ChannelRole::kLateral:
      return "lateral";
  }
  return "draft";
}

std::optional<ChannelRole> ChannelRoleFromString(std::string_view s) {
  for (auto r : {ChannelRole::kDraft, ChannelRole::kVertical, ChannelRole::kLateral})
    if (s == ToString(r)) return r;
  return std::nullopt;
}

bool DewesoftReadOptions::IsValid(std::string* error) const {
  if (delimiter != '\0' && delimiter != ',' && delimiter != ';' && delimiter != '\t') {
    *error = "delimiter must be ',', ';' or tab";
    return false;
  }
  if (delimiter == ',' && decimal == DecimalSeparator::kComma) {
    *error = "a ',' delimiter cannot be used with a ',' decimal separator";
    return false;
  }
  if (max_preamble_lines < 0) {
    *error = "max_preamble_lines must be >= 0";
    return false;
  }
  if (classify_rows < 1) {
    *error = "classify_rows must be >= 1";
    return false;
  }
  return true;
}

bool TimingOptions::IsValid(std::string* error) const {
  if (!(expected_rate_hz >= 0.0) || !std::isfinite(expected_rate_hz)) {
    *error = "expected_rate_hz must be >= 0 (0 disables the check)";
    return false;
  }
  if (!(rate_tolerance > 0.0 && rate_tolerance < 1.0)) {
    *error = "rate_tolerance must be in (0, 1)";
    return false;
  }
  if (!(gap_factor > 1.0)) {
    *error = "gap_factor must be > 1";
    return false;
  }
  return true;
}

std::optional<std::int64_t> ParseAbsoluteTime(std::string_view s) {
  s = Trim(s);
  std::size_t pos = 0;
  int year = 0, month = 0, day = 0;
  if (s.size() >= 10 && s[4] == '-') {  // 2026-08-03
    if (!ReadDigits(s, &pos, 4, &year) || !Expect(s, &pos, '-') ||
        !ReadDigits(s, &pos, 2, &month) || !Expect(s, &pos, '-') || !ReadDigits(s, &pos, 2, &day))
      return std::nullopt;
  } else if (s.size() >= 10 && s[2] == '.') {  // 03.08.2026
    if (!ReadDigits(s, &pos, 2, &day) || !Expect(s, &pos, '.') || !ReadDigits(s, &pos, 2, &month) ||
        !Expect(s, &pos, '.') || !ReadDigits(s, &pos, 4, &year))
      return std::nullopt;
  } else if (s.size() >= 9 && s[2] == '-') {  // 03-Aug-26
    if (!ReadDigits(s, &pos, 2, &day) || !Expect(s, &pos, '-')) return std::nullopt;
    month = MonthFromAbbreviation(s.substr(3, 3));
    pos += 3;
    if (month == 0 || !Expect(s, &pos, '-')) return std::nullopt;
    if (!ReadDigits(s, &pos, 2, &year)) return std::nullopt;
    year += 2000;
  } else {
    return std::nullopt;
  }
  if (pos >= s.size() || (s[pos] != ' ' && s[pos] != 'T')) return std::nullopt;
  while (pos < s.size() && (s[pos] == ' ' || s[pos] == 'T')) ++pos;
  int hour = 0, minute = 0, second = 0;
  if (!ReadDigits(s, &pos, 2, &hour) || !Expect(s, &pos, ':') || !ReadDigits(s, &pos, 2, &minute) ||
      !Expect(s, &pos, ':') || !ReadDigits(s, &pos, 2, &second))
    return std::nullopt;
  std::int64_t micros = 0;
  if (pos < s.size() && (s[pos] == '.' || s[pos] == ',')) {
    ++pos;
    int digits = 0;
    while (pos < s.size() && s[pos] >= '0' && s[pos] <= '9') {
      if (digits < 6) micros = micros * 10 + (s[pos] - '0');
      ++digits;
      ++pos;
    }
    if (digits == 0) return std::nullopt;
    for (int i = digits; i < 6; ++i) micros *= 10;
  }
  if (pos != s.size()) return std::nullopt;
  if (month < 1 || month > 12 || day < 1 || day > 31 || hour > 23 || minute > 59 || second > 60)
    return std::nullopt;
  const std::int64_t days =
      DaysFromCivil(year, static_cast<unsigned>(month), static_cast<unsigned>(day));
  return ((days * 24 + hour) * 60 + minute) * 60 * 1000000LL + second * 1000000LL + micros;
}

std::string FormatIsoTime(std::int64_t micros) {
  std::int64_t days = micros / 86400000000LL;
  std::int64_t rest = micros % 86400000000LL;
  if (rest < 0) {
    rest += 86400000000LL;
    --days;
  }
  int y = 0;
  unsigned m = 0, d = 0;
  CivilFromDays(days, &y, &m, &d);
  const std::int64_t secs = rest / 1000000;
  return fmt::format("{:04d}-{:02d}-{:02d}T{:02d}:{:02d}:{:02d}.{:06d}", y, m, d, secs / 3600,
                     (secs / 60) % 60, secs % 60, rest % 1000000);
}

std::int64_t DatenumToMicros(double datenum) {
  return static_cast<std::int64_t>(std::llround((datenum - kDatenumUnixEpoch) * 86400e6));
}

std::string DewesoftLog::Where(std::size_t sample) const {
  if (!sample_lines.empty() && sample < sample_lines.size())
    return fmt::format("{}:{}", source, sample_lines[sample]);
  return fmt::format("{}:{}[{}]", source, time_header, sample);
}

Result<const LogChannel*> DewesoftLog::FindChannel(std::string_view name) const {
  const std::string wanted(Trim(name));
  for (const auto& c : channels)
    if (c.name == wanted) return &c;
  const LogChannel* by_suffix = nullptr;
  int suffix_matches = 0;
  for (const auto& c : channels) {
    // .mat variable names replace non-alphanumerics by '_': compare in that form there.
    const bool mat = format == ExportFormat::kMat;
    if (AfterLastSlash(c.name) == wanted ||
        (mat && (MatSafeName(c.name) == MatSafeName(wanted) ||
                 MatSafeName(AfterLastSlash(c.name)) == MatSafeName(wanted) ||
                 MatSafeName(c.name) == MatSafeName(AfterLastSlash(wanted)) ||
                 EndsWith(c.name, "_" + MatSafeName(wanted))))) {
      by_suffix = &c;
      ++suffix_matches;
    }
  }
  if (suffix_matches == 1) return by_suffix;
  const std::string where =
      header_line > 0 ? fmt::format("{}:{}", source, header_line) : fmt::format("{}", source);
  if (suffix_matches > 1)
    return NotFoundError(
        fmt::format("{}: channel name '{}' is ambiguous, expected the full name", where, wanted));
  // Ignored (non-numeric) columns with that name get their own message.
  for (const auto& ig : ignored) {
    const std::string_view h = ig.header;
    if (StartsWith(h, wanted) || AfterLastSlash(h).find(wanted) == 0) {
      return DataError(fmt::format("{}:{}: channel '{}' is {}, expected numbers", where, ig.column,
                                   ig.header, ig.reason));
    }
  }
  std::string have;
  const LogChannel* closest = nullptr;
  std::size_t best = std::string::npos;
  for (const auto& c : channels) {
    have += (have.empty() ? "" : ", ") +
            (c.column > 0 ? fmt::format("{} '{}'", c.column, c.name) : fmt::format("'{}'", c.name));
    const std::size_t d =
        std::min(EditDistance(c.name, wanted), EditDistance(AfterLastSlash(c.name), wanted));
    if (d < best) {
      best = d;
      closest = &c;
    }
  }
  std::string hint;
  if (closest != nullptr && best <= std::max<std::size_t>(3, wanted.size() / 3)) {
    hint = closest->column > 0
               ? fmt::format("; closest is column {} '{}'", closest->column, closest->name)
               : fmt::format("; closest is variable '{}'", closest->variable);
    if (closest->column > 0)
      return NotFoundError(fmt::format("{}:{}: no channel '{}', expected one of: {}{}", where,
                                       closest->column, wanted, have, hint));
  }
  return NotFoundError(
      fmt::format("{}: no channel '{}', expected one of: {}{}", where, wanted, have, hint));
}

ExportFormat DetectExportFormat(const std::filesystem::path& path, std::string_view head) {
  if (StartsWith(head, "MATLAB")) return ExportFormat::kMat;
  if (head.size() >= 520 && head.substr(512, 4) == "\x89HDF") return ExportFormat::kMat;
  const std::string ext = ToLower(path.extension().string());
  if (ext == ".mat") return ExportFormat::kMat;
  if (ext == ".dxd" || ext == ".d7d" || ext == ".dxz") return ExportFormat::kDxd;
  return ExportFormat::kText;
}

Status DxdNotSupported(const std::filesystem::path& path) {
  return UnimplementedError(fmt::format(
      "{}: DEWESoft native {} files need Dewesoft's proprietary reader, expected a text or MATLAB "
      "export; in DEWESoft X open the file, choose Export, pick 'Text (*.txt, *.csv)' or 'MATLAB "
      "(*.mat)', keep the time channel, and run this tool on the exported file",
      path.string(), path.extension().string()));
}

Result<DewesoftLog> ReadDewesoftFile(const std::filesystem::path& path,
                                     const DewesoftReadOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError("read options: " + error);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return NotFoundError(path.string() + ": no such file");
  if (std::filesystem::is_directory(path, ec))
    return InvalidArgumentError(path.string() + ": is a directory, expected an export file");
  std::string head(600, '\0');
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) return IoError(path.string() + ": cannot open");
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
  }
  switch (DetectExportFormat(path, head)) {
    case ExportFormat::kDxd:
      return DxdNotSupported(path);
    case ExportFormat::kMat:
      return ReadDewesoftMat(path);
    case ExportFormat::kText:
      break;
  }
  std::ifstream in(path, std::ios::binary);
  std::string text;
  in.seekg(0, std::ios::end);
  text.resize(static_cast<std::size_t>(in.tellg()));
  in.seekg(0);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (!in) return IoError(path.string() + ": read failed");
  return ParseDewesoftText(text, path.string(), options);
}

std::string TimingReport::Describe(std::size_t max_listed) const {
  if (issues.empty()) return "";
  std::string out;
  auto add = [&](int count, TimingIssueKind kind, const char* plural) {
    if (count == 0) return;
    if (!out.empty()) out += "; ";
    out += fmt::format("{} {}", count, count == 1 ? ToString(kind) : plural);
    std::size_t listed = 0;
    std::string where;
    for (const auto& i : issues) {
      if (i.kind != kind) continue;
      if (listed == max_listed) {
        where += ", ...";
        break;
      }
      where += fmt::format("{}{} (step {:.4g} s)", listed == 0 ? "" : ", ", i.where, i.step_s);
      ++listed;
    }
    out += " at " + where;
  };
  add(gaps, TimingIssueKind::kGap, "gaps");
  add(duplicates, TimingIssueKind::kDuplicate, "duplicates");
  add(backwards, TimingIssueKind::kBackwards, "backwards steps");
  return out;
}

Result<TimingReport> CheckTiming(const DewesoftLog& log, const TimingOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError("timing options: " + error);
  const auto& t = log.time_s;
  if (t.size() < 2)
    return FailedPreconditionError(
        fmt::format("{}: {} sample(s), expected at least 2", log.source, t.size()));
  std::vector<double> steps(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i) steps[i - 1] = t[i] - t[i - 1];
  std::vector<double> sorted = steps;
  const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  TimingReport report;
  report.median_step_s = *mid;
  if (!(report.median_step_s > 0.0))
    return DataError(fmt::format("{}: the median time step is {} s, expected a positive step",
                                 log.source, report.median_step_s));
  report.rate_hz = 1.0 / report.median_step_s;
  if (options.expected_rate_hz > 0.0 &&
      std::abs(report.rate_hz / options.expected_rate_hz - 1.0) > options.rate_tolerance) {
    return DataError(fmt::format(
        "{}: sample rate {:.4g} Hz (median step {:.6g} s), expected {:.4g} Hz within {:.3g} %",
        log.source, report.rate_hz, report.median_step_s, options.expected_rate_hz,
        100.0 * options.rate_tolerance));
  }
  const double tiny = 1e-9 * report.median_step_s;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    TimingIssue issue;
    issue.sample = i + 1;
    issue.step_s = steps[i];
    if (steps[i] < -tiny) {
      issue.kind = TimingIssueKind::kBackwards;
      ++report.backwards;
    } else if (steps[i] <= tiny) {
      issue.kind = TimingIssueKind::kDuplicate;
      ++report.duplicates;
    } else if (steps[i] > options.gap_factor * report.median_step_s) {
      issue.kind = TimingIssueKind::kGap;
      ++report.gaps;
    } else {
      continue;
    }
    issue.where = log.Where(i + 1);
    report.issues.push_back(std::move(issue));
  }
  return report;
}

Result<std::vector<double>> ForceInNewtons(const DewesoftLog& log, const ChannelSpec& spec,
                                           std::string* note) {
  if (spec.sign != 1.0 && spec.sign != -1.0)
    return InvalidArgumentError(
        fmt::format("channel '{}': sign {} , expected +1 or -1", spec.name, spec.sign));
  SOILBIN_ASSIGN_OR_RETURN(const LogChannel* channel, log.FindChannel(spec.name));
  const std::string where =
      channel->column > 0 ? fmt::format("{}:{}:{}", log.source, log.header_line, channel->column)
                          : fmt::format("{}:{}", log.source, channel->variable);
  double scale = 1.0;  // From the stored values to newtons.
  if (!spec.unit.empty()) {
    const auto wanted = ParseUnit(spec.unit);
    if (!wanted || wanted->quantity != Quantity::kForce)
      return InvalidArgumentError(
          fmt::format("channel '{}': configured unit '{}' is not a force "
                      "unit, expected one of {}",
                      spec.name, spec.unit, KnownForceUnits()));
    if (channel->unit_stated) {
      // The header states a unit: the values are already in SI if it is a known force unit.
      if (channel->parsed_unit && channel->parsed_unit->quantity == Quantity::kForce) {
        if (channel->parsed_unit->symbol != wanted->symbol && note != nullptr)
          *note = fmt::format("{}: configured unit '{}' overrides the header's '{}'", where,
                              wanted->symbol, channel->unit);
        scale = wanted->to_si / channel->parsed_unit->to_si;
      } else {
        scale = wanted->to_si;
      }
    } else {
      scale = wanted->to_si;
    }
  } else if (!channel->unit_stated) {
    if (note != nullptr)
      *note = fmt::format(
          "{}: channel '{}' states no unit; newtons assumed (set the unit in the "
          "channel configuration if not)",
          where, channel->name);
  } else if (!channel->parsed_unit) {
    return ParseError(fmt::format("{} '{}': unknown unit '{}', expected a force unit ({})", where,
                                  channel->name, channel->unit, KnownForceUnits()));
  } else if (channel->parsed_unit->quantity != Quantity::kForce) {
    return DataError(fmt::format("{} '{}': unit '{}' is a {}, expected a force unit ({})", where,
                                 channel->name, channel->unit,
                                 ToString(channel->parsed_unit->quantity), KnownForceUnits()));
  }
  std::vector<double> out(channel->values.size());
  const double k = scale * spec.sign;
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = channel->values[i] * k;
  return out;
}

}  // namespace soilbin::io
