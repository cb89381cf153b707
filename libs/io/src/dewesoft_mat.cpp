// The DEWESoft MATLAB export reader (matio; MAT v5 and, when matio has HDF5, v7.3).
#include <fmt/format.h>
#if SOILBIN_WITH_MATIO
#include <matio.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>

#include "soilbin/core/file_util.h"
#include "soilbin/core/strings.h"
#include "soilbin/io/dewesoft.h"

#if SOILBIN_WITH_MATIO  // libs/io/CMakeLists.txt: SOILBIN_WITH_MATIO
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

// The MAT-file header (the first 128 bytes of v5 and v7.3 files): descriptive text, then at byte
// 124 the version (0x0100 for v5, 0x0200 for v7.3, whose HDF5 data starts at byte 512) and at
// 126 the endian indicator "IM" (little-endian writer) or "MI". A v5 body is a sequence of data
// elements, each an 8-byte tag (type, byte count; or a small element packed in the tag itself)
// and its bytes, padded to 8 bytes unless compressed. Checked here before matio sees the file,
// so a damaged file gets a message that names the byte instead of matio's or HDF5's noise.
// matio takes a file for v5 or v7.3 when bytes 126-127 hold the endian indicator, whatever its
// descriptive text says, so the check keys on the same bytes (a damaged "MATLAB" text must not
// skip it). Files without the indicator and without the text are v4 (no header): their matrix
// headers are checked by CheckMatV4Structure.
// A v4 file is a sequence of matrices, each a header of five int32 (type MOPT, rows, columns,
// imaginary flag, name length with its NUL), the name, then rows x columns numbers of the
// precision P (x2 when imaginary). M (0 little-endian, 1 big-endian IEEE) gives the byte order;
// O is 0; T is 0 (numeric), 1 (text) or 2 (sparse). matio allocates the name and the data from
// the header, so every size must fit the bytes that follow.
Status CheckMatV4Structure(const std::string& bytes, const std::string& source) {
  auto i32 = [&](std::size_t at, bool big) {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) {
      const auto b = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + k]));
      v |= big ? b << (8 * (3 - k)) : b << (8 * k);
    }
    return static_cast<std::int32_t>(v);
  };
  auto valid_type = [](std::int32_t type) {
    return type >= 0 && type < 2000 && (type / 100) % 10 == 0 && (type / 10) % 10 <= 5 &&
           type % 10 <= 2;
  };
  constexpr std::uint64_t kPrecisionBytes[] = {8, 4, 4, 2, 2, 1};
  std::size_t at = 0;
  while (at < bytes.size()) {
    if (bytes.size() - at < 20)
      return ParseError(fmt::format(
          "{}: truncated: {} byte(s) at byte {}, too few for a MAT-file v4 matrix header (20), "
          "expected a MATLAB v5 or v7.3 export",
          source, bytes.size() - at, at));
    bool big = false;
    if (!valid_type(i32(at, false))) big = true;
    const std::int32_t type = i32(at, big);
    if (!valid_type(type) || (type / 1000) != (big ? 1 : 0))
      return ParseError(fmt::format(
          "{}: not a MAT-file: no v5 header (no endian indicator at byte 126) and no v4 matrix "
          "header at byte {}, expected a MATLAB v5 or v7.3 export",
          source, at));
    const std::int32_t rows = i32(at + 4, big), cols = i32(at + 8, big);
    const std::int32_t imag = i32(at + 12, big), name = i32(at + 16, big);
    if (rows < 0 || cols < 0 || (imag != 0 && imag != 1) || name < 1)
      return ParseError(fmt::format(
          "{}: the MAT-file v4 matrix header at byte {} holds {} rows, {} columns, imaginary "
          "flag {} and name length {}, expected counts >= 0, a flag 0 or 1 and a name (is it "
          "damaged?)",
          source, at, rows, cols, imag, name));
    const std::uint64_t data = static_cast<std::uint64_t>(rows) * static_cast<std::uint64_t>(cols) *
                               kPrecisionBytes[(type / 10) % 10] * (imag ? 2 : 1);
    const std::uint64_t need = static_cast<std::uint64_t>(name) + data;
    if (need > bytes.size() - at - 20)
      return ParseError(fmt::format(
          "{}: truncated: the MAT-file v4 matrix at byte {} needs {} bytes ({} x {} and its name), "
          "the file ends {} bytes later",
          source, at, need, rows, cols, bytes.size() - at - 20));
    at += 20 + static_cast<std::size_t>(need);
  }
  return Status::Ok();
}

Status CheckMatStructure(const std::string& bytes, const std::string& source) {
  const bool v5_header = bytes.size() >= 128 && ((bytes[126] == 'I' && bytes[127] == 'M') ||
                                                 (bytes[126] == 'M' && bytes[127] == 'I'));
  if (!v5_header && bytes.compare(0, 6, "MATLAB") != 0) return CheckMatV4Structure(bytes, source);
  if (bytes.size() < 128)
    return ParseError(fmt::format(
        "{}: truncated: {} bytes, fewer than the 128-byte MAT-file header, expected a MATLAB v5 "
        "or v7.3 export",
        source, bytes.size()));
  const bool little = bytes[126] == 'I' && bytes[127] == 'M';
  const bool big = bytes[126] == 'M' && bytes[127] == 'I';
  if (!little && !big)
    return ParseError(fmt::format(
        "{}: MAT-file header without its endian indicator at byte 126 (found 0x{:02x}{:02x}, "
        "expected 'IM' or 'MI'), expected a MATLAB v5 or v7.3 export (is it damaged?)",
        source, static_cast<unsigned char>(bytes[126]), static_cast<unsigned char>(bytes[127])));
  auto u16 = [&](std::size_t at) {
    const auto b0 = static_cast<unsigned char>(bytes[at]);
    const auto b1 = static_cast<unsigned char>(bytes[at + 1]);
    return static_cast<unsigned>(little ? b0 | (b1 << 8) : (b0 << 8) | b1);
  };
  auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) {
      const auto b = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + k]));
      v |= little ? b << (8 * k) : b << (8 * (3 - k));
    }
    return v;
  };
  const unsigned version = u16(124);
  if (version == 0x0200) {
    if (bytes.size() < 520 || bytes.compare(512, 8, "\x89HDF\r\n\x1a\n") != 0)
      return ParseError(fmt::format(
          "{}: the header says MAT-file v7.3 (HDF5) but there is no HDF5 signature at byte 512, "
          "expected a MATLAB v5 or v7.3 export (is it damaged or mislabelled?)",
          source));
    return Status::Ok();
  }
  if (version != 0x0100)
    return ParseError(fmt::format(
        "{}: MAT-file version 0x{:04x} at byte 124, expected 0x0100 (v5) or 0x0200 (v7.3)", source,
        version));
  // One element's tag: its type, where its data starts and how many bytes it declares.
  struct Tag {
    std::uint32_t type;
    std::size_t data;
    std::uint64_t n;
    bool small;
  };
  auto tag_at = [&](std::size_t at) {
    const std::uint32_t word = u32(at);
    if ((word >> 16) != 0)  // A small element: type and up to 4 bytes inside the tag.
      return Tag{word & 0xffff, at + 4, word >> 16, true};
    return Tag{word, at + 8, u32(at + 4), false};
  };
  // The sub-elements of an uncompressed miMATRIX (type 14) in [begin, end): array flags (the
  // class in the low byte), dimensions (int32), name, then the data or, for cells and structs,
  // nested matrices. matio allocates from these numbers before it reads the data, so each must
  // fit its parent and the declared element count must fit the bytes there (every element
  // takes at least one byte; sparse arrays are exempt: their size is the nonzero count).
  // Compressed elements (type 15) are inflated by matio and not checked here.
  std::function<Status(std::size_t, std::size_t, std::size_t, int)> check_matrix;
  check_matrix = [&](std::size_t matrix_at, std::size_t begin, std::size_t end,
                     int depth) -> Status {
    if (depth > 16)
      return ParseError(fmt::format(
          "{}: the variable at byte {} nests more than 16 levels of cells or structs, expected a "
          "DEWESoft export of plain vectors (is it damaged?)",
          source, matrix_at));
    std::size_t at = begin;
    int index = 0;
    std::uint32_t class_type = 0;
    std::uint64_t count = 1;
    while (at + 8 <= end) {
      const Tag t = tag_at(at);
      if (t.small ? t.n > 4 : t.n > end - t.data)
        return ParseError(fmt::format(
            "{}: the data element at byte {} inside the variable at byte {} declares {} bytes, "
            "only {} remain in the variable (is it damaged?)",
            source, at, matrix_at, t.n, t.small ? 4 : end - t.data));
      if (index == 0 && t.n >= 4) class_type = u32(t.data) & 0xff;
      if (index == 1 && !t.small) {
        for (std::uint64_t k = 0; k + 4 <= t.n; k += 4) {
          const std::uint64_t d = u32(t.data + k);
          count =
              d == 0 || count == 0 ? 0 : (count > (end - begin) / d ? end - begin + 1 : count * d);
        }
        if (class_type != 5 /* mxSPARSE */ && count > end - begin)
          return ParseError(fmt::format(
              "{}: the variable at byte {} declares more elements than its {} bytes can hold "
              "(is it damaged?)",
              source, matrix_at, end - begin));
      }
      if (index >= 3 && t.type == 14)
        SOILBIN_RETURN_IF_ERROR(
            check_matrix(at, t.data, t.data + static_cast<std::size_t>(t.n), depth + 1));
      const std::size_t padded = t.small ? 8 : static_cast<std::size_t>((t.n + 7) / 8 * 8);
      at = std::min(end, (t.small ? at : t.data) + padded);
      ++index;
    }
    return Status::Ok();
  };
  std::size_t at = 128;
  while (at + 8 <= bytes.size()) {
    const Tag t = tag_at(at);
    std::size_t next = at + 8;
    if (!t.small) {
      const std::uint64_t padded = t.type == 15 /* miCOMPRESSED */ ? t.n : (t.n + 7) / 8 * 8;
      if (padded > bytes.size() - at - 8)
        return ParseError(fmt::format(
            "{}: truncated: the data element at byte {} needs {} bytes, the file ends {} bytes "
            "later (expected a complete MATLAB v5 export)",
            source, at, t.n, bytes.size() - at - 8));
      if (t.type == 14 /* miMATRIX */)
        SOILBIN_RETURN_IF_ERROR(
            check_matrix(at, t.data, t.data + static_cast<std::size_t>(t.n), 0));
      next = at + 8 + static_cast<std::size_t>(padded);
    }
    at = next;
  }
  // Fewer than 8 bytes left: zero padding is harmless, anything else is a cut-off tag.
  if (at < bytes.size() && bytes.find_first_not_of('\0', at) != std::string::npos)
    return ParseError(fmt::format(
        "{}: truncated: {} byte(s) after the last data element at byte {}, too few for a tag",
        source, bytes.size() - at, at));
  return Status::Ok();
}

template <typename T>
void Append(const void* data, std::size_t n, std::vector<double>* out) {
  const T* p = static_cast<const T*>(data);
  for (std::size_t i = 0; i < n; ++i) out->push_back(static_cast<double>(p[i]));
}

// deflate cannot expand its input more than 1032-fold (zlib's technical details), so a
// compressed variable declaring more elements than that is damaged.
constexpr std::uint64_t kMaxDeflateRatio = 1032;

// A numeric real vector as doubles; the error names the variable and what was expected.
// `file_bytes` bounds what the variable's header may declare: matio allocates the whole array
// from the declared dimensions before it reads a byte of data, so a flipped dimension would ask
// for gigabytes. An element takes at least one byte stored (int8), or 1/1032 of one compressed.
Result<std::vector<double>> ReadVector(mat_t* mat, const std::string& source,
                                       const std::string& name, std::uint64_t file_bytes) {
  {
    VarPtr head(Mat_VarReadInfo(mat, name.c_str()));
    if (!head) return ParseError(fmt::format("{}:{}: cannot read the variable", source, name));
    if (head->rank != 2 || head->dims == nullptr || (head->dims[0] != 1 && head->dims[1] != 1))
      return DataError(fmt::format("{}:{}: {}-dimensional array ({}x{}), expected a vector", source,
                                   name, head->rank,
                                   head->dims != nullptr && head->rank > 0 ? head->dims[0] : 0,
                                   head->dims != nullptr && head->rank > 1 ? head->dims[1] : 1));
    const std::uint64_t n = std::max<std::uint64_t>(head->dims[0], head->dims[1]);
    const std::uint64_t limit =
        head->compression == MAT_COMPRESSION_ZLIB ? kMaxDeflateRatio * file_bytes : file_bytes;
    if (n > limit)
      return DataError(fmt::format(
          "{}:{}: the header declares {}x{} samples, more than the file's {} bytes can hold{} "
          "(is it damaged?)",
          source, name, head->dims[0], head->dims[1], file_bytes,
          head->compression == MAT_COMPRESSION_ZLIB ? " compressed" : ""));
  }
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
  std::uint64_t file_bytes = 0;
  {
    SOILBIN_ASSIGN_OR_RETURN(const std::string bytes, ReadFileToString(path));
    SOILBIN_RETURN_IF_ERROR(CheckMatStructure(bytes, log.source));
    file_bytes = bytes.size();
  }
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
  if (data_names.empty() && others.empty() && log.ignored.empty() &&
      Mat_GetVersion(mat.get()) == MAT_FT_MAT73)
    return ParseError(fmt::format(
        "{}: a MAT-file v7.3 (HDF5) without one readable variable, expected a DEWESoft MATLAB "
        "export (is it damaged?)",
        log.source));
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
    SOILBIN_ASSIGN_OR_RETURN(std::vector<double> values,
                             ReadVector(mat.get(), log.source, name, file_bytes));
    SOILBIN_ASSIGN_OR_RETURN(std::vector<double> time,
                             ReadVector(mat.get(), log.source, time_name, file_bytes));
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
    // A datenum far outside a lab's dates overflows the microseconds (found by fuzzing: a stamp
    // of 1.3e241 days rounds to INT64_MIN µs, and its difference from the first stamp's
    // overflows); every stamp must be a date of the years 1900-2199.
    constexpr double kDatenum1900 = 693962.0, kDatenum2200 = 803535.0;
    for (std::size_t i = 0; i < master_raw.size(); ++i)
      if (!(master_raw[i] >= kDatenum1900 && master_raw[i] < kDatenum2200))
        return DataError(fmt::format(
            "{}:{}[{}]: absolute time {:g}, expected a MATLAB datenum (days) of the years "
            "1900-2199 ({:g} to {:g}; a first stamp above 1e5 makes the time base absolute)",
            log.source, log.time_header, i, master_raw[i], kDatenum1900, kDatenum2200));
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
#else   // SOILBIN_WITH_MATIO
namespace soilbin::io {

Result<DewesoftLog> ReadDewesoftMat(const std::filesystem::path& path) {
  return UnimplementedError(
      fmt::format("{}: this build of soilbin reads no MATLAB .mat exports (configured with "
                  "SOILBIN_WITH_MATIO=OFF): export the run as CSV or TXT, or rebuild with matio",
                  path.string()));
}

}  // namespace soilbin::io
#endif  // SOILBIN_WITH_MATIO
