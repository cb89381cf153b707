// Tare (zero offset) of a load-cell channel.
//
// The offset is the mean of the recorded force over a stationary segment, by default the first
// 0.5 s of the run (the pre-roll, before the tool moves), or over the whole of a separate zero
// recording taken with the tool at rest:
//   offset = (1 / n) * sum of f_i over the samples with start_s <= t_i - t_0 <= start_s +
//   duration_s.
// The tared force is f_i - offset.
#ifndef SOILBIN_SIGNAL_TARE_H_
#define SOILBIN_SIGNAL_TARE_H_

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::signal {

enum class TareSource { kSegment, kZeroFile, kNone };
const char* ToString(TareSource s);  // "segment", "zero-file", "none".
std::optional<TareSource> TareSourceFromString(std::string_view s);

struct TareOptions {
  double start_s = 0.0;     // Segment start, seconds after the first sample.
  double duration_s = 0.5;  // Segment length.
  int min_samples = 5;
  bool IsValid(std::string* error) const;
};

struct TareResult {
  TareSource source = TareSource::kSegment;
  double offset = 0.0;  // Same unit as the input (N).
  double sd = 0.0;      // Sample SD (n - 1) of the segment: the channel's noise at rest.
  std::size_t samples = 0;
  double start_s = 0.0;  // Absolute times of the segment (same clock as the input).
  double end_s = 0.0;
};

// The offset over the configured segment of (time, force); errors when the segment holds fewer
// than min_samples samples (the message gives the segment and the record length).
Result<TareResult> ComputeTare(std::span<const double> time_s, std::span<const double> force,
                               const TareOptions& options);
// The offset from a separate zero recording: the mean of all of `zero_force`.
Result<TareResult> ComputeTareFromZeroRecording(std::span<const double> zero_force);

// force - offset.
std::vector<double> ApplyTare(std::span<const double> force, const TareResult& tare);

}  // namespace soilbin::signal

#endif  // SOILBIN_SIGNAL_TARE_H_
