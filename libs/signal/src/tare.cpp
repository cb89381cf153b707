#include "soilbin/signal/tare.h"

#include <fmt/format.h>

#include <cmath>

namespace soilbin::signal {

const char* ToString(TareSource s) {
  switch (s) {
    case TareSource::kSegment:
      return "segment";
    case TareSource::kZeroFile:
      return "zero-file";
    case TareSource::kNone:
      return "none";
  }
  return "segment";
}

std::optional<TareSource> TareSourceFromString(std::string_view s) {
  for (auto v : {TareSource::kSegment, TareSource::kZeroFile, TareSource::kNone})
    if (s == ToString(v)) return v;
  return std::nullopt;
}

bool TareOptions::IsValid(std::string* error) const {
  if (!(start_s >= 0.0) || !std::isfinite(start_s)) {
    *error = fmt::format("tare start {} s, expected >= 0", start_s);
    return false;
  }
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    *error = fmt::format("tare duration {} s, expected > 0", duration_s);
    return false;
  }
  if (min_samples < 1) {
    *error = "tare min_samples must be >= 1";
    return false;
  }
  return true;
}

namespace {

void MeanAndSd(std::span<const double> v, double* mean, double* sd) {
  double sum = 0.0;
  for (double x : v) sum += x;
  *mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - *mean) * (x - *mean);
  *sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
}

}  // namespace

Result<TareResult> ComputeTare(std::span<const double> t, std::span<const double> f,
                               const TareOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError("tare options: " + error);
  if (t.size() != f.size() || t.empty())
    return InvalidArgumentError("tare: time and force must be non-empty and of equal length");
  TareResult r;
  r.source = TareSource::kSegment;
  r.start_s = t.front() + options.start_s;
  r.end_s = r.start_s + options.duration_s;
  std::size_t first = t.size(), last = 0;
  const double eps = 1e-9;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= r.start_s - eps && t[i] <= r.end_s + eps) {
      first = std::min(first, i);
      last = i;
    }
  }
  if (first == t.size() || static_cast<int>(last - first + 1) < options.min_samples)
    return FailedPreconditionError(fmt::format(
        "tare segment {:.3f}-{:.3f} s holds {} samples, expected at least {} (the record spans "
        "{:.3f} s)",
        options.start_s, options.start_s + options.duration_s,
        first == t.size() ? 0 : last - first + 1, options.min_samples, t.back() - t.front()));
  r.samples = last - first + 1;
  MeanAndSd(f.subspan(first, r.samples), &r.offset, &r.sd);
  return r;
}

Result<TareResult> ComputeTareFromZeroRecording(std::span<const double> zero_force) {
  if (zero_force.empty())
    return FailedPreconditionError("zero recording has no samples, expected at least 1");
  TareResult r;
  r.source = TareSource::kZeroFile;
  r.samples = zero_force.size();
  MeanAndSd(zero_force, &r.offset, &r.sd);
  return r;
}

std::vector<double> ApplyTare(std::span<const double> force, const TareResult& tare) {
  std::vector<double> out(force.size());
  for (std::size_t i = 0; i < force.size(); ++i) out[i] = force[i] - tare.offset;
  return out;
}

}  // namespace soilbin::signal
