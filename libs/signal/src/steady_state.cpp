#include "soilbin/signal/steady_state.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace soilbin::signal {
namespace {

constexpr double kMadToSigma = 1.4826;  // 1 / Phi^-1(3/4): MAD of a normal sample -> SD.

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  const double upper = *mid;
  const double lower = *std::max_element(v.begin(), mid);
  return 0.5 * (lower + upper);
}

// Range-minimum and range-maximum queries in O(1) after O(n log n) set-up.
class SparseTable {
 public:
  SparseTable(const std::vector<double>& v, bool max) : max_(max) {
    const std::size_t n = v.size();
    log_.assign(n + 1, 0);
    for (std::size_t i = 2; i <= n; ++i) log_[i] = log_[i / 2] + 1;
    table_.push_back(v);
    for (std::size_t k = 1; (std::size_t{1} << k) <= n; ++k) {
      const std::size_t len = std::size_t{1} << k;
      std::vector<double> row(n - len + 1);
      const auto& prev = table_.back();
      for (std::size_t i = 0; i + len <= n; ++i) row[i] = Pick(prev[i], prev[i + len / 2]);
      table_.push_back(std::move(row));
    }
  }
  double Query(std::size_t a, std::size_t b) const {  // inclusive
    const std::size_t k = log_[b - a + 1];
    return Pick(table_[k][a], table_[k][b + 1 - (std::size_t{1} << k)]);
  }

 private:
  double Pick(double x, double y) const { return max_ ? std::max(x, y) : std::min(x, y); }
  bool max_;
  std::vector<std::size_t> log_;
  std::vector<std::vector<double>> table_;
};

// Flags |v_k - med_k| > threshold * sigma, sigma = 1.4826 median |v - med| over `mask` samples.
std::vector<bool> HampelFlags(const std::vector<double>& v, const std::vector<double>& med,
                              const std::vector<bool>& mask, double threshold, double* sigma) {
  std::vector<double> abs_res;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (mask[k]) abs_res.push_back(std::abs(v[k] - med[k]));
  *sigma = kMadToSigma * Median(abs_res);
  std::vector<bool> flags(v.size(), false);
  if (threshold <= 0.0 || !(*sigma > 0.0)) return flags;
  for (std::size_t k = 0; k < v.size(); ++k)
    flags[k] = std::abs(v[k] - med[k]) > threshold * *sigma;
  // A clod impact rises in one sample and decays over the next few: the sample before each
  // detected spike and the kTailSamples after it are excluded too. The dilation does not look at
  // the values, so it removes no noise selectively and cannot bias the mean.
  constexpr std::size_t kTailSamples = 2;
  const std::vector<bool> core = flags;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!core[k]) continue;
    if (k > 0) flags[k - 1] = true;
    for (std::size_t j = 1; j <= kTailSamples && k + j < v.size(); ++j) flags[k + j] = true;
  }
  return flags;
}

}  // namespace

bool SteadyStateOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    *error = std::move(m);
    return false;
  };
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    return fail(fmt::format("rate {} Hz, expected > 0", rate_hz));
  if (!(tolerance > 0.0 && tolerance < 1.0))
    return fail(fmt::format("tolerance {}, expected in (0, 1) (0.05 = +/-5 %)", tolerance));
  if (!(running_window_s > 0.0) || HalfWindow() < 1)
    return fail(fmt::format("running-average window {} s, expected at least 3 samples at {} Hz",
                            running_window_s, rate_hz));
  if (!(min_duration_s > 0.0)) return fail("min_duration_s must be > 0");
  if (!(engage_fraction >= 0.0 && engage_fraction < 1.0))
    return fail(fmt::format("engage_fraction {}, expected in [0, 1)", engage_fraction));
  if (!(spike_threshold >= 0.0)) return fail("spike_threshold must be >= 0 (0 disables)");
  if (spike_threshold > 0.0 && (!(spike_window_s > 0.0) || SpikeHalfWindow() < 1))
    return fail(fmt::format("spike window {} s, expected at least 3 samples", spike_window_s));
  if (resample == ResampleMethod::kNone) return fail("resample method 'none' is not an option");
  return true;
}

int SteadyStateOptions::HalfWindow() const {
  return static_cast<int>(std::lround(rate_hz * running_window_s / 2.0));
}
int SteadyStateOptions::SpikeHalfWindow() const {
  return static_cast<int>(std::lround(rate_hz * spike_window_s / 2.0));
}
int SteadyStateOptions::MinSamples() const {
  return static_cast<int>(std::ceil(rate_hz * min_duration_s - 1e-9));
}

std::vector<double> CenteredMovingAverage(std::span<const double> v, int h) {
  const std::size_t n = v.size();
  std::vector<double> out(n, std::numeric_limits<double>::quiet_NaN());
  const std::size_t hw = static_cast<std::size_t>(h);
  if (n < 2 * hw + 1) return out;
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + v[i];
  const double w = static_cast<double>(2 * hw + 1);
  for (std::size_t k = hw; k + hw < n; ++k) out[k] = (prefix[k + hw + 1] - prefix[k - hw]) / w;
  return out;
}

std::vector<double> RunningMedian(std::span<const double> v, int h) {
  const std::size_t n = v.size();
  std::vector<double> out(n);
  std::vector<double> buf;
  const std::size_t hw = static_cast<std::size_t>(std::max(h, 0));
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t lo = k >= hw ? k - hw : 0;
    const std::size_t hi = std::min(n - 1, k + hw);
    buf.assign(v.begin() + static_cast<std::ptrdiff_t>(lo),
               v.begin() + static_cast<std::ptrdiff_t>(hi + 1));
    out[k] = Median(buf);
  }
  return out;
}

Result<SteadyStateSummary> FindSteadyState(std::span<const double> time_s,
                                           std::span<const double> force,
                                           const SteadyStateOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError("steady-state options: " + error);
  SteadyStateSummary s;
  ResampleOptions ro;
  ro.rate_hz = options.rate_hz;
  ro.method = options.resample;
  SOILBIN_ASSIGN_OR_RETURN(s.series, Resample(time_s, force, ro));
  const std::vector<double>& f = s.series.values;
  const std::size_t n = f.size();
  const std::size_t h = static_cast<std::size_t>(options.HalfWindow());
  const std::size_t min_len = static_cast<std::size_t>(options.MinSamples());

  // 2. Spikes.
  std::vector<double> g = f;
  s.spike.assign(n, false);
  if (options.spike_threshold > 0.0) {
    const std::vector<double> med = RunningMedian(f, options.SpikeHalfWindow());
    const double peak_med = *std::max_element(med.begin(), med.end());
    std::vector<bool> loaded(n, true);
    if (peak_med > 0.0)
      for (std::size_t k = 0; k < n; ++k) loaded[k] = med[k] >= options.engage_fraction * peak_med;
    s.spike = HampelFlags(f, med, loaded, options.spike_threshold, &s.robust_sd);
    for (std::size_t k = 0; k < n; ++k) {
      if (s.spike[k]) {
        g[k] = med[k];
        ++s.spikes_total;
      }
    }
  }
  // 3. Running average.
  s.running_average = CenteredMovingAverage(g, static_cast<int>(h));
  if (n < 2 * h + 1 || n - 2 * h < min_len) {
    s.reason = fmt::format(
        "the record ({:.3f} s at {} Hz) is shorter than the running-average "
        "window plus the minimum steady duration ({:.3f} s)",
        static_cast<double>(n) / options.rate_hz, options.rate_hz,
        static_cast<double>(2 * h + min_len) / options.rate_hz);
    return s;
  }
  const std::size_t lo = h, hi = n - 1 - h;  // Where m_k exists.
  std::vector<double> m(s.running_average.begin() + static_cast<std::ptrdiff_t>(lo),
                        s.running_average.begin() + static_cast<std::ptrdiff_t>(hi + 1));
  s.peak_running_average = *std::max_element(m.begin(), m.end());
  if (!(s.peak_running_average > 0.0)) {
    s.reason = fmt::format(
        "the running average never exceeds 0 (peak {:.4g}): no draft; check "
        "the channel sign and the tare",
        s.peak_running_average);
    return s;
  }
  const SparseTable mmax(m, true), mmin(m, false);
  // Prefix sums of non-spike f and their count.
  std::vector<double> psum(n + 1, 0.0);
  std::vector<std::size_t> pcount(n + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    psum[k + 1] = psum[k] + (s.spike[k] ? 0.0 : f[k]);
    pcount[k + 1] = pcount[k] + (s.spike[k] ? 0 : 1);
  }
  // 4-5. Longest acceptable window; ties: smaller deviation, then earlier start.
  const std::size_t span_len = hi - lo + 1;
  const double engage = options.engage_fraction * s.peak_running_average;
  bool found = false;
  std::size_t best_a = 0, best_b = 0;
  double best_dev = std::numeric_limits<double>::infinity(), best_mean = 0.0;
  double closest_dev = std::numeric_limits<double>::infinity();  // For the reason.
  for (std::size_t len = span_len; len >= min_len && !found; --len) {
    for (std::size_t i = 0; i + len <= span_len; ++i) {
      const std::size_t a = lo + i, b = a + len - 1;
      const std::size_t cnt = pcount[b + 1] - pcount[a];
      if (cnt == 0) continue;
      const double mean = (psum[b + 1] - psum[a]) / static_cast<double>(cnt);
      if (!(mean >= engage) || !(mean > 0.0)) continue;
      const double dev =
          std::max(mmax.Query(i, i + len - 1) - mean, mean - mmin.Query(i, i + len - 1)) / mean;
      if (len == min_len) closest_dev = std::min(closest_dev, dev);
      if (dev > options.tolerance) continue;
      if (!found || dev < best_dev) {
        found = true;
        best_a = a;
        best_b = b;
        best_dev = dev;
        best_mean = mean;
      }
    }
    if (len == min_len) break;
  }
  if (!found) {
    s.reason = fmt::format(
        "no window of at least {:.3f} s where the running average ({:.3f} s) stays within "
        "+/-{:.3g} % of the window mean with the mean above {:.0f} % of the peak {:.4g}; the best "
        "{:.3f} s window deviates by {:.3g} %",
        static_cast<double>(min_len) / options.rate_hz,
        static_cast<double>(2 * h + 1) / options.rate_hz, 100.0 * options.tolerance,
        100.0 * options.engage_fraction, s.peak_running_average,
        static_cast<double>(min_len) / options.rate_hz,
        std::isfinite(closest_dev) ? 100.0 * closest_dev : 100.0);
    return s;
  }
  s.found = true;
  s.start_index = best_a;
  s.end_index = best_b;
  s.start_s = s.series.TimeAt(best_a);
  s.end_s = s.series.TimeAt(best_b);
  s.window_samples = best_b - best_a + 1;
  s.mean = best_mean;
  s.max_deviation = best_dev;
  s.samples_used = pcount[best_b + 1] - pcount[best_a];
  s.spikes_in_window = s.window_samples - s.samples_used;
  double ss = 0.0;
  std::size_t in_band = 0;
  for (std::size_t k = best_a; k <= best_b; ++k) {
    if (!s.spike[k]) ss += (f[k] - s.mean) * (f[k] - s.mean);
    const double mk = s.running_average[k];
    if (std::abs(f[k] - mk) <= options.tolerance * std::abs(mk)) ++in_band;
  }
  s.sd = s.samples_used > 1 ? std::sqrt(ss / static_cast<double>(s.samples_used - 1)) : 0.0;
  s.in_band_share = static_cast<double>(in_band) / static_cast<double>(s.window_samples);
  return s;
}

Result<WindowStats> StatsOverWindow(std::span<const double> time_s, std::span<const double> values,
                                    const SteadyStateSummary& steady,
                                    const SteadyStateOptions& options) {
  if (!steady.found)
    return FailedPreconditionError("no steady window to take the channel's statistics over");
  ResampleOptions ro;
  ro.rate_hz = options.rate_hz;
  ro.method = options.resample;
  SOILBIN_ASSIGN_OR_RETURN(UniformSeries series, Resample(time_s, values, ro));
  const double t0 = steady.series.start_s;
  if (std::abs(series.start_s - t0) > 0.5 / options.rate_hz || series.size() <= steady.end_index)
    return InvalidArgumentError(fmt::format(
        "channel record ({:.3f}-{:.3f} s) does not cover the steady window ({:.3f}-{:.3f} s)",
        series.start_s, series.TimeAt(series.size() - 1), steady.start_s, steady.end_s));
  const std::vector<double>& v = series.values;
  std::vector<bool> spike(v.size(), false);
  if (options.spike_threshold > 0.0) {
    const std::vector<double> med = RunningMedian(v, options.SpikeHalfWindow());
    std::vector<bool> mask(v.size(), false);
    for (std::size_t k = steady.start_index; k <= steady.end_index; ++k) mask[k] = true;
    double sigma = 0.0;
    spike = HampelFlags(v, med, mask, options.spike_threshold, &sigma);
  }
  WindowStats w;
  double sum = 0.0;
  for (std::size_t k = steady.start_index; k <= steady.end_index; ++k) {
    if (spike[k]) {
      ++w.spikes;
      continue;
    }
    sum += v[k];
    ++w.samples;
  }
  if (w.samples == 0) return DataError("every sample of the window is a spike");
  w.mean = sum / static_cast<double>(w.samples);
  double ss = 0.0;
  for (std::size_t k = steady.start_index; k <= steady.end_index; ++k)
    if (!spike[k]) ss += (v[k] - w.mean) * (v[k] - w.mean);
  w.sd = w.samples > 1 ? std::sqrt(ss / static_cast<double>(w.samples - 1)) : 0.0;
  return w;
}

}  // namespace soilbin::signal
