// The DEWESoft MATLAB export reader (matio; MAT v5 and, when matio has HDF5, v7.3).
#include <fmt/format.h>
#include <matio.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "soilbin/core/strings.h"
#include "soilbin/io/dewesoft.h"

namespace soilbin::io {
namespace {

constexpr std::string_view kDataPrefix = "Data1_";
constexpr std::string_view kTimePrefix = "Data1_time_";

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatPtr = std::unique_ptr<mat_t, MatCloser>;
using VarPtr = std::unique_ptr<matvar_t, VarFreer>;

template <typename T>
void Append(const void* data, std::size_t n, std::vector<double>* out) {
  const T* p = static_cast<const T*>(data);
  for (std::size_t i = 0; i < n; ++i) out->push_back(static_cast<double>(p[i]));
}

// A numeric real vector as doubles; the error names the variable and what was expected.
Result<std::vector<double>> ReadVector(mat_t* mat, const std::string& source,
                                       const std::string& name) {
  VarPtr var(Mat_VarRead(mat, name.c_str()));
  if (!var) return ParseError(fmt::format("{}:{}: cannot read the variable", source, name));
  if (var->isComplex)
    return DataError(fmt::format("{}:{}: complex data, expected real samples", source, name));
  if (var->rank != 2 || (var->dims[0] != 1 && var->dims[1] != 1))
    return DataError(fmt::format("{}:{}: {}-dimensional array ({}x{}), expected a vector", source,
                                 name, var->rank, var->dims[0], var->rank > 1 ? var->dims[1] : 1));
  const std::size_t n = var->dims[0] * var->dims[1];
  std::vector<double> out;
  out.reserve(n);
  switch (var->class_type) {
    case MAT_C_DOUBLE:
      Append<double>(var->data, n, &out);
      break;
    case MAT_C_SINGLE:
      Append<float>(var->data, n, &out);
      break;
    case MAT_C_INT8:
      Append<std::int8_t>(var->data, n, &out);
      break;
    case MAT_C_UINT8:
      Append<std::uint8_t>(var->data, n, &out);
      break;
    case MAT_C_INT16:
      Append<std::int16_t>(var->data, n, &out);
      break;
    case MAT_C_UINT16:
      Append<std::uint16_t>(var->data, n, &out);
      break;
    case MAT_C_INT32:
      Append<std::int32_t>(var->data, n, &out);
      break;
    case MAT_C_UINT32:
      Append<std::uint32_t>(var->data, n, &out);
      break;
    case MAT_C_INT64:
      Append<std::int64_t>(var->data, n, &out);
      break;
    case MAT_C_UINT64:
      Append<std::uint64_t>(var->data, n, &out);
      break;
    default:
      return DataError(fmt::format("{}:{}: not a numeric array, expected samples", source, name));
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!std::isfinite(out[i]))
      return DataError(
          fmt::format("{}:{}[{}]: {}, expected a finite number", source, name, i, out[i]));
  return out;
}

// Linear interpolation of (t, v) at `at` (both increasing); holds the end values outside.
std::vector<double> Interpolate(const std::vector<double>& t, const std::vector<double>& v,
                                const std::vector<double>& at) {
  std::vector<double> out(at.size());
  std::size_t j = 0;
  for (std::size_t i = 0; i < at.size(); ++i) {
    if (at[i] <= t.front()) {
      out[i] = v.front();
      continue;
    }
    if (at[i] >= t.back()) {
      out[i] = v.back();
      continue;
    }
    while (j + 1 < t.size() && t[j + 1] < at[i]) ++j;
    const double w = (at[i] - t[j]) / (t[j + 1] - t[j]);
    out[i] = v[j] + w * (v[j + 1] - v[j]);
  }
  return out;
}

}  // namespace

Result<DewesoftLog> ReadDewesoftMat(const std::filesystem::path& path) {
  DewesoftLog log;
  log.source = path.string();
  log.format = ExportFormat::kMat;
  log.header_line = 0;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return NotFoundError(log.source + ": no such file");
  if (std::filesystem::file_size(path, ec) == 0)
    return ParseError(log.source + ": empty file, expected a MATLAB MAT-file (v5 or v7.3)");
  MatPtr mat(Mat_Open(log.source.c_str(), MAT_ACC_RDONLY));
  if (!mat)
    return ParseError(
        fmt::format("{}: not a readable MAT-file, expected a MATLAB v5 or v7.3 "
                    "export (is it truncated?)",
                    log.source));
  // Pass 1: names, in file order.
  std::vector<std::string> data_names;
  std::map<std::string, bool> time_names;
  std::vector<std::string> others;
  while (true) {
    VarPtr info(Mat_VarReadNextInfo(mat.get()));
    if (!info) break;
    if (info->name == nullptr) continue;
    const std::string name = info->name;
    if (StartsWith(name, kTimePrefix)) {
      time_names[name] = true;
    } else if (StartsWith(name, kDataPrefix)) {
      const bool numeric = info->class_type != MAT_C_CHAR && info->class_type != MAT_C_STRUCT &&
                           info->class_type != MAT_C_CELL;
      if (numeric) {
        data_names.push_back(name);
      } else {
        log.ignored.push_back({name, 0, "not a numeric array"});
        log.notes.push_back(
            fmt::format("{}:{}: variable ignored: not a numeric array", log.source, name));
      }
    } else {
      others.push_back(name);
    }
  }
  if (data_names.empty()) {
    std::string have;
    for (const auto& o : others) have += (have.empty() ? "" : ", ") + o;
    return NotFoundError(fmt::format(
        "{}: no channel variables, expected 'Data1_<channel>' with 'Data1_time_<channel>' (a "
        "DEWESoft MATLAB export); the file has: {}",
        log.source, have.empty() ? "nothing" : have));
  }
  // Pass 2: data and time vectors.
  std::vector<double> master_raw;
  for (const auto& name : data_names) {
    const std::string channel = name.substr(kDataPrefix.size());
    const std::string time_name = std::string(kTimePrefix) + channel;
    if (!time_names.count(time_name))
      return NotFoundError(fmt::format("{}:{}: no time vector, expected a variable '{}'",
                                       log.source, name, time_name));
    SOILBIN_ASSIGN_OR_RETURN(std::vector<double> values, ReadVector(mat.get(), log.source, name));
    SOILBIN_ASSIGN_OR_RETURN(std::vector<double> time,
                             ReadVector(mat.get(), log.source, time_name));
    if (time.size() != values.size())
      return DataError(fmt::format("{}:{}: {} samples but '{}' has {}, expected equal lengths",
                                   log.source, name, values.size(), time_name, time.size()));
    if (time.empty())
      return DataError(fmt::format("{}:{}: no samples, expected at least 2", log.source, name));
    LogChannel ch;
    ch.name = channel;
    ch.variable = name;
    ch.column = 0;
    if (log.channels.empty()) {
      master_raw = time;
      log.time_header = time_name;
      ch.values = std::move(values);
    } else if (time == master_raw) {
      ch.values = std::move(values);
    } else {
      // A channel on its own time base: put it on the first channel's time stamps.
      bool increasing = true;
      for (std::size_t i = 1; i < time.size(); ++i) increasing &= time[i] > time[i - 1];
      if (!increasing)
        return DataError(
            fmt::format("{}:{}: time does not increase, expected increasing stamps "
                        "to align it with '{}'",
                        log.source, time_name, log.time_header));
      ch.values = Interpolate(time, values, master_raw);
      log.notes.push_back(fmt::format("{}:{}: own time base, interpolated onto '{}'", log.source,
                                      name, log.time_header));
    }
    log.channels.push_back(std::move(ch));
  }
  // Absolute time is a datenum in days (values near 7.4e5); relative time is in seconds.
  log.time_s.resize(master_raw.size());
  if (master_raw.front() > 1e5) {
    log.time_base = TimeBase::kAbsolute;
    const std::int64_t t0 = DatenumToMicros(master_raw.front());
    log.start_time = FormatIsoTime(t0);
    for (std::size_t i = 0; i < master_raw.size(); ++i)
      log.time_s[i] = static_cast<double>(DatenumToMicros(master_raw[i]) - t0) * 1e-6;
  } else {
    log.time_base = TimeBase::kRelative;
    for (std::size_t i = 0; i < master_raw.size(); ++i)
      log.time_s[i] = master_raw[i] - master_raw.front();
  }
  log.notes.push_back(
      fmt::format("{}: MATLAB export stores no units; force channels are taken as "
                  "newtons unless the channel configuration gives a unit",
                  log.source));
  return log;
}

}  // namespace soilbin::io
