#include "soilbin/synth/dewesoft_log.h"

#include <fmt/format.h>
#include <matio.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "soilbin/core/file_util.h"
#include "soilbin/core/strings.h"
#include "soilbin/io/dewesoft.h"
#include "soilbin/io/units.h"

namespace soilbin::synth {
namespace {

// Portable normal deviates: Box-Muller on mt19937_64 (whose output the standard fixes), so a seed
// gives the same run with every standard library.
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : engine_(seed) {}
  double Uniform() {  // (0, 1)
    return (static_cast<double>(engine_() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  }
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = Uniform(), u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

struct Style {
  bool mat = false;
  int mat_version = 5;
  char delimiter = ',';
  bool decimal_comma = false;
  bool preamble = false;
  bool absolute = false;
  bool dewesoft_numbers = false;  // 1.00000000000000E+002 instead of fixed decimals.
  bool video = false;
  std::string unit = "N";
};

Style StyleOf(ExportVariant v) {
  Style s;
  switch (v) {
    case ExportVariant::kCsv:
      break;
    case ExportVariant::kCsvVideo:
      s.video = true;
      break;
    case ExportVariant::kTxtTab:
      s.delimiter = '\t';
      s.preamble = true;
      s.dewesoft_numbers = true;
      break;
    case ExportVariant::kTxtSemicolonComma:
      s.delimiter = ';';
      s.decimal_comma = true;
      s.preamble = true;
      s.dewesoft_numbers = true;
      break;
    case ExportVariant::kCsvAbsolute:
      s.absolute = true;
      break;
    case ExportVariant::kTxtTabAbsoluteCommaKn:
      s.delimiter = '\t';
      s.decimal_comma = true;
      s.preamble = true;
      s.absolute = true;
      s.dewesoft_numbers = true;
      s.unit = "kN";
      break;
    case ExportVariant::kCsvKn:
      s.unit = "kN";
      s.dewesoft_numbers = true;
      break;
    case ExportVariant::kCsvSemicolonLbf:
      s.delimiter = ';';
      s.unit = "lbf";
      break;
    case ExportVariant::kTxtTabKgf:
      s.delimiter = '\t';
      s.preamble = true;
      s.unit = "kgf";
      break;
    case ExportVariant::kMat5:
      s.mat = true;
      break;
    case ExportVariant::kMat5Datenum:
      s.mat = true;
      s.absolute = true;
      break;
    case ExportVariant::kMat73:
      s.mat = true;
      s.mat_version = 73;
      break;
  }
  return s;
}

constexpr std::array<ExportVariant, 12> kVariants = {
    ExportVariant::kCsv,         ExportVariant::kCsvVideo,
    ExportVariant::kTxtTab,      ExportVariant::kTxtSemicolonComma,
    ExportVariant::kCsvAbsolute, ExportVariant::kTxtTabAbsoluteCommaKn,
    ExportVariant::kCsvKn,       ExportVariant::kCsvSemicolonLbf,
    ExportVariant::kTxtTabKgf,   ExportVariant::kMat5,
    ExportVariant::kMat5Datenum, ExportVariant::kMat73};

// Dewesoft's number style: 14 decimals and a three-digit exponent, "-5.02480569563517E-015".
void AppendNumber(fmt::memory_buffer* out, double v, const Style& s) {
  const std::size_t start = out->size();
  if (s.dewesoft_numbers) {
    char buf[48];
    const auto r = fmt::format_to_n(buf, sizeof(buf), "{:.14E}", v);
    std::string_view text(buf, r.size);
    const std::size_t e = text.find('E');
    out->append(text.substr(0, e + 2));  // Mantissa, 'E' and sign.
    std::string_view digits = text.substr(e + 2);
    for (std::size_t i = digits.size(); i < 3; ++i) out->push_back('0');
    out->append(digits);
  } else {
    fmt::format_to(std::back_inserter(*out), "{:.4f}", v);
  }
  if (s.decimal_comma)
    for (std::size_t i = start; i < out->size(); ++i)
      if ((*out)[i] == '.') (*out)[i] = ',';
}

const char* kMonths[] = {"Jan", "Feb", "Mar", "Apr", "May", "Jun",
                         "Jul", "Aug", "Sep", "Oct", "Nov", "Dec"};

// "03-Aug-26 12:23:05.757" from microseconds since 1970 (ms resolution, like the export).
std::string DewesoftStamp(std::int64_t micros, bool decimal_comma) {
  const std::string iso = io::FormatIsoTime(micros);  // 2026-08-03T12:23:05.757000
  const int month = std::stoi(iso.substr(5, 2));
  return fmt::format("{}-{}-{} {}{}{}", iso.substr(8, 2), kMonths[month - 1], iso.substr(2, 2),
                     iso.substr(11, 8), decimal_comma ? ',' : '.', iso.substr(20, 3));
}

std::string MatName(std::string_view name) {
  std::string out(name);
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return out;
}

Status WriteMat(const SynthRun& run, const Style& style, const std::filesystem::path& path,
                const ChannelNames& names, std::int64_t start_micros) {
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  const auto parent = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::filesystem::create_directories(parent, ec);
  const auto tmp = parent / fmt::format(".{}.tmp.{}.{}", path.filename().string(), ::getpid(),
                                        counter.fetch_add(1));
  const mat_ft version = style.mat_version == 73 ? MAT_FT_MAT73 : MAT_FT_MAT5;
  mat_t* mat = Mat_CreateVer(tmp.c_str(), nullptr, version);
  if (mat == nullptr)
    return style.mat_version == 73
               ? UnimplementedError(path.string() + ": this matio has no MAT v7.3 (HDF5) support")
               : IoError(path.string() + ": cannot create the MAT-file");
  std::vector<double> time = run.time_s;
  if (style.absolute) {
    const double start_datenum =
        io::kDatenumUnixEpoch + static_cast<double>(start_micros) / 86400e6;
    for (double& t : time) t = start_datenum + t / 86400.0;
  }
  Status status;
  for (int r = 0; r < kNumRoles && status.ok(); ++r) {
    const std::string base = MatName(names.names[static_cast<std::size_t>(r)]);
    std::vector<double> values = run.recorded_n[static_cast<std::size_t>(r)];
    for (auto [name, data] :
         {std::pair<std::string, std::vector<double>*>{"Data1_" + base, &values},
          {"Data1_time_" + base, &time}}) {
      std::size_t dims[2] = {data->size(), 1};
      matvar_t* var =
          Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data->data(), 0);
      if (var == nullptr || Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE) != 0)
        status = IoError(fmt::format("{}: cannot write variable {}", path.string(), name));
      if (var != nullptr) Mat_VarFree(var);
      if (!status.ok()) break;
    }
  }
  Mat_Close(mat);
  if (status.ok()) {
    std::filesystem::rename(tmp, path, ec);
    if (ec) status = IoError(path.string() + ": cannot replace: " + ec.message());
  }
  if (!status.ok()) std::filesystem::remove(tmp, ec);
  return status;
}

// Line starts of `text`.
std::vector<std::size_t> LineStarts(std::string_view text) {
  std::vector<std::size_t> starts{0};
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n' && i + 1 < text.size()) starts.push_back(i + 1);
  return starts;
}

}  // namespace

bool RunProfile::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    *error = std::move(m);
    return false;
  };
  if (!(rate_hz > 0.0)) return fail("rate_hz must be > 0");
  if (!(speed_mm_s > 0.0)) return fail("speed_mm_s must be > 0");
  if (!(stroke_mm > 0.0)) return fail("stroke_mm must be > 0");
  if (!(pre_roll_s >= 0.0 && post_roll_s >= 0.0)) return fail("pre/post roll must be >= 0");
  if (!(accel_s > 0.0 && decel_s > 0.0)) return fail("accel_s and decel_s must be > 0");
  if (!(stroke_mm / speed_mm_s > 0.5 * (accel_s + decel_s)))
    return fail("the stroke is too short to reach the speed (no plateau)");
  if (!(mean_n[0] > 0.0)) return fail("the draft mean must be > 0");
  if (!(white_noise_fraction >= 0.0 && lf_noise_fraction >= 0.0 && drift_fraction >= 0.0 &&
        spike_rate_hz >= 0.0 && spike_amplitude_fraction >= 0.0 && sensor_noise_n >= 0.0))
    return fail("noise, drift and spike parameters must be >= 0");
  if (!(lf_time_constant_s > 0.0)) return fail("lf_time_constant_s must be > 0");
  for (double s : recorded_sign)
    if (s != 1.0 && s != -1.0) return fail("recorded signs must be +1 or -1");
  return true;
}

double RunProfile::MotionDuration() const {
  return stroke_mm / speed_mm_s + 0.5 * (accel_s + decel_s);
}

double RunProfile::TotalNoiseFraction() const {
  return std::hypot(white_noise_fraction, lf_noise_fraction);
}

Result<SynthRun> SynthesizeRun(const RunProfile& p) {
  std::string error;
  if (!p.IsValid(&error)) return InvalidArgumentError("run profile: " + error);
  SynthRun run;
  SynthTruth& truth = run.truth;
  const double motion = p.MotionDuration();
  const double total = p.pre_roll_s + motion + p.post_roll_s;
  const auto n = static_cast<std::size_t>(std::floor(total * p.rate_hz)) + 1;
  const double dt = 1.0 / p.rate_hz;
  truth.rate_hz = p.rate_hz;
  truth.speed_mm_s = p.speed_mm_s;
  truth.samples = n;
  truth.seed = p.seed;
  truth.motion_start_s = p.pre_roll_s;
  truth.motion_end_s = p.pre_roll_s + motion;
  truth.plateau_start_s = p.pre_roll_s + p.accel_s;
  truth.plateau_end_s = truth.motion_end_s - p.decel_s;
  truth.tare_offset_n = p.tare_offset_n;
  truth.recorded_sign = p.recorded_sign;
  truth.steady_mean_n = p.mean_n;

  run.time_s.resize(n);
  std::vector<double> shape(n);
  std::vector<bool> plateau(n);
  std::size_t plateau_count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    run.time_s[i] = t;
    double s = 0.0;
    if (t <= truth.motion_start_s || t >= truth.motion_end_s) {
      s = 0.0;
    } else if (t < truth.plateau_start_s) {
      s = 0.5 * (1.0 - std::cos(std::numbers::pi * (t - truth.motion_start_s) / p.accel_s));
    } else if (t <= truth.plateau_end_s) {
      s = 1.0;
    } else {
      s = 0.5 * (1.0 + std::cos(std::numbers::pi * (t - truth.plateau_end_s) / p.decel_s));
    }
    shape[i] = s;
    plateau[i] = t >= truth.plateau_start_s && t <= truth.plateau_end_s;
    plateau_count += plateau[i] ? 1 : 0;
  }
  if (plateau_count < 2) return InvalidArgumentError("run profile: the plateau has < 2 samples");

  Gaussian rng(p.seed);
  const double phi = std::exp(-dt / p.lf_time_constant_s);
  const double innovation = std::sqrt(1.0 - phi * phi);
  const double plateau_mid = 0.5 * (truth.plateau_start_s + truth.plateau_end_s);
  const double plateau_len = truth.plateau_end_s - truth.plateau_start_s;
  std::array<std::vector<double>, kNumRoles> force;
  for (int r = 0; r < kNumRoles; ++r) {
    const double mean = p.mean_n[static_cast<std::size_t>(r)];
    const double scale = std::abs(mean);
    std::vector<double> noise(n), sensor(n);
    double lf = rng.Normal();
    for (std::size_t i = 0; i < n; ++i) {
      lf = phi * lf + innovation * rng.Normal();
      noise[i] = scale * (p.white_noise_fraction * rng.Normal() + p.lf_noise_fraction * lf +
                          p.drift_fraction * (run.time_s[i] - plateau_mid) / plateau_len);
      sensor[i] = p.sensor_noise_n * rng.Normal();
    }
    // Shift the noise so that the spike-free plateau mean is exactly `mean`.
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      if (plateau[i]) sum += noise[i] + sensor[i];
    const double shift = sum / static_cast<double>(plateau_count);
    auto& f = force[static_cast<std::size_t>(r)];
    f.resize(n);
    for (std::size_t i = 0; i < n; ++i) f[i] = shape[i] * (mean + noise[i] - shift) + sensor[i];
  }
  // Clod spikes during the motion: draft fully, vertical at half the relative amplitude.
  const double draft_mean = p.mean_n[0];
  for (std::size_t i = 0; i < n; ++i) {
    if (shape[i] <= 0.0) continue;
    if (rng.Uniform() >= p.spike_rate_hz * dt) continue;
    const double amplitude = p.spike_amplitude_fraction * draft_mean * (0.5 + rng.Uniform());
    const int width = 1 + static_cast<int>(rng.Uniform() * 3.0);
    for (int w = 0; w < width && i + static_cast<std::size_t>(w) < n; ++w) {
      const double a = amplitude * std::pow(0.5, w);
      force[0][i + static_cast<std::size_t>(w)] += a;
      force[1][i + static_cast<std::size_t>(w)] += 0.5 * a * p.mean_n[1] / draft_mean;
    }
    ++truth.spikes;
    i += static_cast<std::size_t>(width);
  }
  for (int r = 0; r < kNumRoles; ++r) {
    const auto ru = static_cast<std::size_t>(r);
    run.recorded_n[ru].resize(n);
    for (std::size_t i = 0; i < n; ++i)
      run.recorded_n[ru][i] = p.recorded_sign[ru] * force[ru][i] + p.tare_offset_n[ru];
  }
  return run;
}

Result<SimulatedTrace> SynthesizeSimulatedTrace(const RunProfile& profile, double mean_step_s,
                                                double jitter) {
  if (!(mean_step_s > 0.0) || !(jitter >= 0.0 && jitter < 1.0))
    return InvalidArgumentError("simulated trace: mean_step_s > 0 and jitter in [0, 1) expected");
  RunProfile fine = profile;
  fine.rate_hz = 1.0 / mean_step_s;
  fine.tare_offset_n = {0.0, 0.0, 0.0};
  fine.recorded_sign = {1.0, 1.0, 1.0};
  SOILBIN_ASSIGN_OR_RETURN(SynthRun run, SynthesizeRun(fine));
  SimulatedTrace trace;
  trace.truth = run.truth;
  Gaussian rng(profile.seed ^ 0x9E3779B97F4A7C15ULL);
  const auto& t = run.time_s;
  const auto& f = run.recorded_n[0];
  double x = 0.0;
  std::size_t j = 0;
  while (x <= t.back()) {
    while (j + 2 < t.size() && t[j + 1] < x) ++j;
    const double w = std::clamp((x - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0);
    trace.time_s.push_back(x);
    trace.force_n.push_back(f[j] + w * (f[j + 1] - f[j]));
    x += mean_step_s * (1.0 - jitter + 2.0 * jitter * rng.Uniform());
  }
  trace.truth.samples = trace.time_s.size();
  return trace;
}

const char* ToString(ExportVariant v) {
  switch (v) {
    case ExportVariant::kCsv:
      return "csv";
    case ExportVariant::kCsvVideo:
      return "csv-video";
    case ExportVariant::kTxtTab:
      return "txt-tab";
    case ExportVariant::kTxtSemicolonComma:
      return "txt-semicolon-comma";
    case ExportVariant::kCsvAbsolute:
      return "csv-absolute";
    case ExportVariant::kTxtTabAbsoluteCommaKn:
      return "txt-tab-absolute-comma-kn";
    case ExportVariant::kCsvKn:
      return "csv-kn";
    case ExportVariant::kCsvSemicolonLbf:
      return "csv-semicolon-lbf";
    case ExportVariant::kTxtTabKgf:
      return "txt-tab-kgf";
    case ExportVariant::kMat5:
      return "mat5";
    case ExportVariant::kMat5Datenum:
      return "mat5-datenum";
    case ExportVariant::kMat73:
      return "mat73";
  }
  return "csv";
}

std::optional<ExportVariant> ExportVariantFromString(std::string_view s) {
  for (auto v : kVariants)
    if (s == ToString(v)) return v;
  return std::nullopt;
}

std::vector<ExportVariant> AllExportVariants() { return {kVariants.begin(), kVariants.end()}; }

std::string ExportVariantNames() {
  std::string out;
  for (auto v : kVariants) out += (out.empty() ? "" : ", ") + std::string(ToString(v));
  return out;
}

bool IsMatVariant(ExportVariant v) { return StyleOf(v).mat; }

std::string FileExtension(ExportVariant v) {
  const Style s = StyleOf(v);
  if (s.mat) return ".mat";
  return s.preamble ? ".txt" : ".csv";
}

std::string ForceUnit(ExportVariant v) { return StyleOf(v).unit; }

Result<std::string> FormatTextExport(const SynthRun& run, ExportVariant variant,
                                     const ChannelNames& names, std::int64_t start_micros) {
  const Style s = StyleOf(variant);
  if (s.mat)
    return InvalidArgumentError(fmt::format("variant {} is not a text export", ToString(variant)));
  const auto unit = io::ParseUnit(s.unit);
  SOILBIN_CHECK(unit.has_value()) << s.unit;
  const double to_unit = 1.0 / unit->to_si;
  const char d = s.delimiter;
  fmt::memory_buffer out;
  auto line = [&](std::string_view text) {
    out.append(text);
    out.push_back('\n');
  };
  if (s.preamble) {
    line("DEWESoft X3 SP5 data export");
    line(fmt::format("Source file:{}run.dxd", d));
    line(fmt::format("Start time:{}{}", d, DewesoftStamp(start_micros, s.decimal_comma)));
    line(fmt::format("Sample rate:{}{} Hz", d, run.truth.rate_hz));
    line(fmt::format("Number of channels:{}{}", d, kNumRoles));
    line(fmt::format("Number of samples:{}{}", d, run.time_s.size()));
    line(fmt::format("Time format:{}{}", d, s.absolute ? "absolute" : "relative"));
    line(fmt::format("Decimal separator:{}{}", d, s.decimal_comma ? "comma" : "point"));
    line(fmt::format("Export type:{}Text", d));
    line("Exported by soilbin-synth (synthetic data)");
    line("");
  }
  out.append(std::string_view(s.absolute ? "Time (-)" : "Time (s)"));
  for (const auto& name : names.names)
    fmt::format_to(std::back_inserter(out), "{}{} ({})", d, name, s.unit);
  if (s.video) fmt::format_to(std::back_inserter(out), "{}Video/Camera 0 ()", d);
  out.push_back('\n');
  for (std::size_t i = 0; i < run.time_s.size(); ++i) {
    if (s.absolute) {
      const auto micros =
          start_micros + static_cast<std::int64_t>(std::llround(run.time_s[i] * 1e6));
      out.append(DewesoftStamp(micros, s.decimal_comma));
    } else {
      const std::size_t start = out.size();
      fmt::format_to(std::back_inserter(out), "{:.5f}", run.time_s[i]);
      if (s.decimal_comma)
        for (std::size_t k = start; k < out.size(); ++k)
          if (out[k] == '.') out[k] = ',';
    }
    for (int r = 0; r < kNumRoles; ++r) {
      out.push_back(d);
      AppendNumber(&out, run.recorded_n[static_cast<std::size_t>(r)][i] * to_unit, s);
    }
    if (s.video) fmt::format_to(std::back_inserter(out), "{}cam0_{:06d}.jpg", d, i / 3);
    out.push_back('\n');
  }
  return std::string(out.data(), out.size());
}

Status WriteExport(const SynthRun& run, ExportVariant variant, const std::filesystem::path& path,
                   const ChannelNames& names, std::int64_t start_micros) {
  const Style s = StyleOf(variant);
  if (s.mat) return WriteMat(run, s, path, names, start_micros);
  SOILBIN_ASSIGN_OR_RETURN(std::string text, FormatTextExport(run, variant, names, start_micros));
  return WriteFileAtomically(path, text);
}

const char* ToString(Corruption c) {
  switch (c) {
    case Corruption::kTruncated:
      return "truncated";
    case Corruption::kTextInCell:
      return "text-in-cell";
    case Corruption::kMisnamedChannel:
      return "misnamed-channel";
    case Corruption::kEmpty:
      return "empty";
    case Corruption::kUnknownUnit:
      return "unknown-unit";
    case Corruption::kHeaderOnly:
      return "header-only";
    case Corruption::kDuplicateTime:
      return "duplicate-time";
    case Corruption::kBackwardsTime:
      return "backwards-time";
    case Corruption::kGap:
      return "gap";
  }
  return "truncated";
}

std::optional<Corruption> CorruptionFromString(std::string_view s) {
  for (auto c : {Corruption::kTruncated, Corruption::kTextInCell, Corruption::kMisnamedChannel,
                 Corruption::kEmpty, Corruption::kUnknownUnit, Corruption::kHeaderOnly,
                 Corruption::kDuplicateTime, Corruption::kBackwardsTime, Corruption::kGap})
    if (s == ToString(c)) return c;
  return std::nullopt;
}

Result<std::string> Corrupt(std::string_view text, Corruption c, CorruptionSite* site) {
  CorruptionSite local;
  if (site == nullptr) site = &local;
  *site = {};
  if (c == Corruption::kEmpty) return std::string();
  const std::vector<std::size_t> starts = LineStarts(text);
  auto line_text = [&](std::size_t li) {
    const std::size_t b = starts[li];
    const std::size_t e = li + 1 < starts.size() ? starts[li + 1] - 1 : text.size();
    return text.substr(b, e - b);
  };
  std::size_t header = starts.size();
  for (std::size_t li = 0; li < starts.size(); ++li)
    if (StartsWith(line_text(li), "Time (")) {
      header = li;
      break;
    }
  if (header == starts.size()) return InvalidArgumentError("corrupt: no header row in the text");
  const std::string_view head = line_text(header);
  char delimiter = ',';
  for (char d : {'\t', ';', ','})
    if (head.find(d) != std::string_view::npos) {
      delimiter = d;
      break;
    }
  const std::size_t rows = starts.size() - header - 1;
  if (rows < 20) return InvalidArgumentError("corrupt: too few rows");
  const std::size_t target = header + 1 + rows / 2;  // A row in the middle of the run.
  std::string out(text);
  auto nth_delimiter = [&](std::string_view s, int k) {  // Position of the k-th delimiter.
    std::size_t pos = std::string_view::npos;
    for (int i = 0; i < k; ++i) {
      pos = s.find(delimiter, pos == std::string_view::npos ? 0 : pos + 1);
      if (pos == std::string_view::npos) break;
    }
    return pos;
  };
  switch (c) {
    case Corruption::kEmpty:
      return std::string();
    case Corruption::kTruncated: {
      const std::size_t cut = starts[target] + nth_delimiter(line_text(target), 2) + 1;
      site->line = static_cast<int>(target + 1);
      site->column = 4;
      return out.substr(0, cut);
    }
    case Corruption::kTextInCell: {
      const std::string_view row = line_text(target);
      const std::size_t b = nth_delimiter(row, 1) + 1, e = nth_delimiter(row, 2);
      site->line = static_cast<int>(target + 1);
      site->column = 2;
      return out.replace(starts[target] + b, e - b, "n/a");
    }
    case Corruption::kMisnamedChannel:
    case Corruption::kUnknownUnit: {
      const std::size_t b = nth_delimiter(head, 1) + 1, e = nth_delimiter(head, 2);
      std::string cell(head.substr(b, e - b));
      if (c == Corruption::kMisnamedChannel) {
        const std::size_t space = cell.rfind(' ', cell.rfind('(') - 2);
        cell[space] = '_';
      } else {
        cell = cell.substr(0, cell.rfind('(')) + "(kp2)";
      }
      site->line = static_cast<int>(header + 1);
      site->column = 2;
      return out.replace(starts[header] + b, e - b, cell);
    }
    case Corruption::kHeaderOnly:
      site->line = static_cast<int>(header + 1);
      return out.substr(0, starts[header + 1]);
    case Corruption::kDuplicateTime:
    case Corruption::kBackwardsTime: {
      const std::string_view a = line_text(target), b = line_text(target + 1);
      const std::string ta(a.substr(0, a.find(delimiter))), tb(b.substr(0, b.find(delimiter)));
      site->line = static_cast<int>(target + 2);
      site->column = 1;
      std::string result = out.substr(0, starts[target]);
      if (c == Corruption::kDuplicateTime) {
        result += std::string(a) + "\n" + ta + std::string(b.substr(tb.size())) + "\n";
      } else {
        result += tb + std::string(a.substr(ta.size())) + "\n" + ta +
                  std::string(b.substr(tb.size())) + "\n";
      }
      result += out.substr(starts[target + 2]);
      return result;
    }
    case Corruption::kGap:
      site->line = static_cast<int>(target + 1);
      site->column = 1;
      return out.substr(0, starts[target]) + out.substr(starts[target + 5]);
  }
  return out;
}

std::string TruthToJson(const SynthTruth& t, const std::string& file, ExportVariant variant) {
  nlohmann::ordered_json j;
  j["file"] = file;
  j["variant"] = ToString(variant);
  j["force_unit"] = ForceUnit(variant);
  j["seed"] = t.seed;
  j["rate_hz"] = t.rate_hz;
  j["speed_mm_s"] = t.speed_mm_s;
  j["samples"] = t.samples;
  j["steady_mean_n"] = {{"draft", t.steady_mean_n[0]},
                        {"vertical", t.steady_mean_n[1]},
                        {"lateral", t.steady_mean_n[2]}};
  j["tare_offset_n"] = {{"draft", t.tare_offset_n[0]},
                        {"vertical", t.tare_offset_n[1]},
                        {"lateral", t.tare_offset_n[2]}};
  j["recorded_sign"] = {{"draft", t.recorded_sign[0]},
                        {"vertical", t.recorded_sign[1]},
                        {"lateral", t.recorded_sign[2]}};
  j["plateau_s"] = {t.plateau_start_s, t.plateau_end_s};
  j["motion_s"] = {t.motion_start_s, t.motion_end_s};
  j["spikes"] = t.spikes;
  return j.dump(2);
}

}  // namespace soilbin::synth
