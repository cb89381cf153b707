// Resampling of force traces onto a uniform time grid.
//
// Experiment logs (100 Hz DAQ) and DEM force histories (irregular or much finer steps) are put on
// the same uniform grid before any steady-state analysis, so both are extracted identically:
//   t_k = t_0 + k / rate,  k = 0 .. floor((t_last - t_0) * rate).
// Methods:
//  * kLinear: f_k = the piecewise-linear interpolant f^(t) of the samples at t_k.
//  * kCellAverage: f_k = (1 / |C_k|) * integral over C_k of f^(t) dt, with the cell
//    C_k = [t_k - 1/(2 rate), t_k + 1/(2 rate)] clipped to [t_0, t_last]. For input much finer
//    than the grid this is an exact box-car anti-alias filter of the interpolant.
//  * kAuto: the samples themselves when they already lie on the grid (every |t_i - t_k| below
//    1e-3 / rate), else kCellAverage when the median input step is below half the grid step,
//    else kLinear.
#ifndef SOILBIN_SIGNAL_RESAMPLE_H_
#define SOILBIN_SIGNAL_RESAMPLE_H_

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::signal {

enum class ResampleMethod { kAuto, kLinear, kCellAverage, kNone };
const char* ToString(ResampleMethod m);  // "auto", "linear", "cell-average", "none".
std::optional<ResampleMethod> ResampleMethodFromString(std::string_view s);

struct ResampleOptions {
  double rate_hz = 100.0;
  ResampleMethod method = ResampleMethod::kAuto;
  bool IsValid(std::string* error) const;
};

// Samples on t_k = start_s + k / rate_hz.
struct UniformSeries {
  double start_s = 0.0;
  double rate_hz = 0.0;
  std::vector<double> values;
  ResampleMethod method_used = ResampleMethod::kNone;  // kNone: input was already on the grid.

  std::size_t size() const { return values.size(); }
  double TimeAt(std::size_t k) const { return start_s + static_cast<double>(k) / rate_hz; }
};

// Checks that time and values have equal length >= 2, are finite, and time strictly increases;
// the error names the first offending index and what was expected. `what` names the series.
Status ValidateTrace(std::span<const double> time_s, std::span<const double> values,
                     std::string_view what = "trace");

Result<UniformSeries> Resample(std::span<const double> time_s, std::span<const double> values,
                               const ResampleOptions& options);

}  // namespace soilbin::signal

#endif  // SOILBIN_SIGNAL_RESAMPLE_H_
