// Synthetic soil-bin load-cell recordings with a known truth, written as DEWESoft exports.
//
// A run (SynthesizeRun) follows the hydraulic drive: a stationary pre-roll, a speed ramp of
// accel_s, constant speed until the stroke (stroke_mm) is used up, a deceleration of decel_s and a
// stationary post-roll. Motion time = stroke / speed + (accel_s + decel_s) / 2. The force of each
// role follows the shape s(t) in [0, 1] (half-cosine ramps, 1 on the plateau between the ramps):
//   F_role(t) = s(t) * (mean_role + noise_role(t)) + sensor noise, then spikes on top,
// where noise = white + AR(1) low-frequency noise (time constant lf_time_constant_s) + a linear
// drift of drift_fraction * mean over the plateau. The noise is shifted so that its mean over the
// plateau is exactly zero: the truth "steady mean" is the plateau mean of the spike-free force,
// exactly mean_role. Clod spikes (rate spike_rate_hz during the plateau, 1-3 samples, amplitude
// spike_amplitude_fraction * mean, decaying by half per sample) are excluded from the truth.
// The DAQ then records sign_role * F_role + tare_offset_role in newtons.
#ifndef SOILBIN_SYNTH_DEWESOFT_LOG_H_
#define SOILBIN_SYNTH_DEWESOFT_LOG_H_

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::synth {

constexpr int kNumRoles = 3;  // draft, vertical, lateral.

struct RunProfile {
  double rate_hz = 100.0;
  double speed_mm_s = 400.0;
  double stroke_mm = 1016.0;
  double pre_roll_s = 1.0;
  double post_roll_s = 0.8;
  double accel_s = 0.25;
  double decel_s = 0.2;
  // Steady means of draft, vertical and lateral force (N), in the analysis sign convention.
  std::array<double, kNumRoles> mean_n = {100.0, 35.0, 6.0};
  double white_noise_fraction = 0.04;  // White-noise SD / draft mean (all roles scale with it).
  double lf_noise_fraction = 0.01;     // Stationary SD of the AR(1) noise / draft mean.
  double lf_time_constant_s = 0.3;
  double drift_fraction = 0.02;  // Change over the plateau / draft mean.
  double spike_rate_hz = 1.0;
  double spike_amplitude_fraction = 0.4;
  double sensor_noise_n = 0.2;  // At rest.
  std::array<double, kNumRoles> tare_offset_n = {12.5, -7.3, 3.1};
  std::array<double, kNumRoles> recorded_sign = {1.0, -1.0, 1.0};
  std::uint64_t seed = 1;

  bool IsValid(std::string* error) const;
  double MotionDuration() const;      // s.
  double TotalNoiseFraction() const;  // sqrt(white^2 + lf^2).
};

struct SynthTruth {
  std::array<double, kNumRoles> steady_mean_n{};  // Exact plateau means (analysis convention).
  std::array<double, kNumRoles> tare_offset_n{};
  std::array<double, kNumRoles> recorded_sign{};
  double plateau_start_s = 0.0, plateau_end_s = 0.0;  // Relative to the first sample.
  double motion_start_s = 0.0, motion_end_s = 0.0;
  double rate_hz = 0.0;
  double speed_mm_s = 0.0;
  int spikes = 0;
  std::size_t samples = 0;
  std::uint64_t seed = 0;
};

struct SynthRun {
  std::vector<double> time_s;                             // From 0 at the rate.
  std::array<std::vector<double>, kNumRoles> recorded_n;  // As the DAQ records them (N).
  SynthTruth truth;
};

Result<SynthRun> SynthesizeRun(const RunProfile& profile);

// A DEM-like force history of the same run: irregular steps of mean mean_step_s (each step
// uniformly in [1 - jitter, 1 + jitter] x mean), linearly interpolated from a run synthesised at
// 1 / mean_step_s, untared and unsigned (analysis convention), draft only.
struct SimulatedTrace {
  std::vector<double> time_s;
  std::vector<double> force_n;
  SynthTruth truth;
};
Result<SimulatedTrace> SynthesizeSimulatedTrace(const RunProfile& profile, double mean_step_s,
                                                double jitter);

// ---- Export variants ----------------------------------------------------------------------

enum class ExportVariant {
  kCsv,                    // ',' '.', no preamble, relative time, N.
  kCsvVideo,               // kCsv plus a non-numeric "Video/Camera 0 ()" column.
  kTxtTab,                 // 11-line preamble, tab, '.', N, numbers like 1.0E+002.
  kTxtSemicolonComma,      // Preamble, ';', decimal ','.
  kCsvAbsolute,            // Time (-) with stamps "03-Aug-26 12:23:05.757".
  kTxtTabAbsoluteCommaKn,  // Preamble, tab, decimal ',', absolute stamps, kN.
  kCsvKn,                  // ',' '.', kN.
  kCsvSemicolonLbf,        // ';' '.', lbf.
  kTxtTabKgf,              // Preamble, tab, kgf.
  kMat5,                   // MATLAB v5, relative seconds.
  kMat5Datenum,            // MATLAB v5, absolute time as datenum (days).
  kMat73,                  // MATLAB v7.3 (HDF5), relative seconds.
};
const char* ToString(ExportVariant v);  // "csv", "csv-video", "txt-tab", ...
std::optional<ExportVariant> ExportVariantFromString(std::string_view s);
std::vector<ExportVariant> AllExportVariants();
std::string ExportVariantNames();  // "csv, csv-video, ..." for help texts.
bool IsMatVariant(ExportVariant v);
std::string FileExtension(ExportVariant v);  // ".csv", ".txt", ".mat".
std::string ForceUnit(ExportVariant v);      // "N", "kN", "lbf", "kgf".

struct ChannelNames {
  std::array<std::string, kNumRoles> names = {"AI 1/Draft Fx", "AI 2/Vertical Fz", "AI 3/Side Fy"};
};

// Absolute start of the recording for the absolute-time variants: 2026-08-03 12:23:05.757.
constexpr std::int64_t kDefaultStartMicros = 1785759785757000LL;

// The text of a text variant (error for .mat variants).
Result<std::string> FormatTextExport(const SynthRun& run, ExportVariant variant,
                                     const ChannelNames& names = {},
                                     std::int64_t start_micros = kDefaultStartMicros);
// Writes any variant atomically (text via WriteFileAtomically; .mat via matio into a temporary
// file that is then renamed). The .mat variables are Data1_<name> and Data1_time_<name> with
// non-alphanumerics in the name replaced by '_'.
Status WriteExport(const SynthRun& run, ExportVariant variant, const std::filesystem::path& path,
                   const ChannelNames& names = {}, std::int64_t start_micros = kDefaultStartMicros);

// ---- Bad inputs ---------------------------------------------------------------------------

enum class Corruption {
  kTruncated,        // The text stops in the middle of a row.
  kTextInCell,       // One draft cell holds "n/a".
  kMisnamedChannel,  // The draft header reads "AI 1/Draft_Fx".
  kEmpty,            // Zero bytes.
  kUnknownUnit,      // The draft unit is "kp2".
  kHeaderOnly,       // The header row and no samples.
  kDuplicateTime,    // One time stamp repeated.
  kBackwardsTime,    // Two time stamps swapped.
  kGap,              // Five samples removed.
};
const char* ToString(Corruption c);
std::optional<Corruption> CorruptionFromString(std::string_view s);

struct CorruptionSite {
  int line = 0;    // 1-based line of the damage in the corrupted text (0: whole file).
  int column = 0;  // 1-based column (0: whole line).
};
// Applies `c` to the text of a text export (a relative-time variant with a header row).
Result<std::string> Corrupt(std::string_view text, Corruption c, CorruptionSite* site = nullptr);

// The truth as JSON text (for --truth files and the hidden-effect tests).
std::string TruthToJson(const SynthTruth& truth, const std::string& file, ExportVariant variant);

}  // namespace soilbin::synth

#endif  // SOILBIN_SYNTH_DEWESOFT_LOG_H_
