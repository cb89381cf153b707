// Steady-state force of a soil-bin run (or of a DEM force history).
//
// The article's definition, "the mean force over the central portion of the run where the
// fluctuations stay within +/-5 % of the running average", made exact (docs/steady-state.md
// derives and illustrates it):
//  1. Resample the (tared) force to a uniform grid f_k at rate R (resample.h).
//  2. Spikes: med_k is the running median of f over 2 s + 1 samples (s = round(R * spike_window_s
//     / 2)); r_k = f_k - med_k; sigma = 1.4826 * median |r_k| over the loaded samples (med_k >=
//     engage_fraction * max med). Sample k is a spike when |r_k| > spike_threshold * sigma
//     (clod impacts, stick-slip); the despiked series g_k is med_k at spikes and f_k elsewhere.
//  3. Running average m_k = (1 / w) * sum_{j=k-h}^{k+h} g_j with w = 2h + 1,
//     h = round(R * running_window_s / 2); m_k exists for h <= k <= N - 1 - h.
//  4. A window [a, b] (h <= a <= b <= N - 1 - h) has the mean F = mean of f_k over its non-spike
//     samples. It is acceptable when
//       b - a + 1 >= ceil(R * min_duration_s),
//       F >= engage_fraction * max_k m_k                      (the loaded, central part),
//       |m_k - F| <= tolerance * F   for every k in [a, b]   (fluctuations within the band).
//  5. The steady window is the longest acceptable window; ties go to the smaller maximum
//     deviation max |m_k - F| / F, then to the earlier start. No acceptable window: the run is
//     flagged with the reason and gets no number.
// Reported: F, the SD (n - 1) of the non-spike samples, the window in seconds and samples, the
// share of window samples with |f_k - m_k| <= tolerance * |m_k| (the "in band" share) and the
// spikes. The API takes plain vectors, so logs and DEM traces are analysed identically.
#ifndef SOILBIN_SIGNAL_STEADY_STATE_H_
#define SOILBIN_SIGNAL_STEADY_STATE_H_

#include <span>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/signal/resample.h"

namespace soilbin::signal {

struct SteadyStateOptions {
  double rate_hz = 100.0;          // Common analysis rate R.
  double tolerance = 0.05;         // +/-5 % band.
  double running_window_s = 0.25;  // Running-average window (w = 2h + 1 samples).
  double min_duration_s = 0.5;     // Shortest acceptable steady window.
  double engage_fraction = 0.5;    // The window mean must reach this share of the peak average.
  double spike_threshold = 3.5;    // Robust SDs; 0 disables spike rejection.
  double spike_window_s = 0.1;     // Running-median window for spike detection.
  ResampleMethod resample = ResampleMethod::kAuto;

  bool IsValid(std::string* error) const;
  int HalfWindow() const;  // h.
  int SpikeHalfWindow() const;
  int MinSamples() const;  // ceil(R * min_duration_s).
};

struct SteadyStateSummary {
  bool found = false;
  std::string reason;  // Why no window was accepted (empty when found).

  double mean = 0.0;                           // F, same unit as the input (N).
  double sd = 0.0;                             // SD (n - 1) of the non-spike window samples.
  double start_s = 0.0, end_s = 0.0;           // Times of samples a and b.
  std::size_t start_index = 0, end_index = 0;  // a, b on the uniform grid.
  std::size_t window_samples = 0;              // b - a + 1.
  std::size_t samples_used = 0;  // Non-spike samples in the window (the n of the mean).
  std::size_t spikes_in_window = 0;
  std::size_t spikes_total = 0;
  double in_band_share = 0.0;  // Share of window samples within +/-tolerance of m_k.
  double max_deviation = 0.0;  // max |m_k - F| / F over the window.
  double peak_running_average = 0.0;
  double robust_sd = 0.0;  // sigma of step 2.

  // The analysed series, for figures and for other channels over the same window.
  UniformSeries series;                 // f_k.
  std::vector<double> running_average;  // m_k; NaN where undefined (the first and last h).
  std::vector<bool> spike;              // Step 2 flags.
};

// Analyses one force trace. Errors are bad input (see ValidateTrace) or bad options; a trace
// without an acceptable window is not an error: found = false with the reason.
Result<SteadyStateSummary> FindSteadyState(std::span<const double> time_s,
                                           std::span<const double> force,
                                           const SteadyStateOptions& options);

struct WindowStats {
  double mean = 0.0;
  double sd = 0.0;
  std::size_t samples = 0;  // Non-spike samples used.
  std::size_t spikes = 0;
};

// Another channel (vertical, lateral force) over the steady window of `steady`: resampled like
// the draft, then the mean and SD over [a, b] of its non-spike samples (its own spikes, with
// sigma taken over the window). Time must cover the same record as the draft's.
Result<WindowStats> StatsOverWindow(std::span<const double> time_s, std::span<const double> values,
                                    const SteadyStateSummary& steady,
                                    const SteadyStateOptions& options);

// Centred moving average with window 2h + 1; NaN where the window does not fit.
std::vector<double> CenteredMovingAverage(std::span<const double> v, int half_window);
// Running median with window 2h + 1, shrinking at the ends.
std::vector<double> RunningMedian(std::span<const double> v, int half_window);

}  // namespace soilbin::signal

#endif  // SOILBIN_SIGNAL_STEADY_STATE_H_
