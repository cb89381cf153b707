#include "soilbin/signal/resample.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace soilbin::signal {

const char* ToString(ResampleMethod m) {
  switch (m) {
    case ResampleMethod::kAuto:
      return "auto";
    case ResampleMethod::kLinear:
      return "linear";
    case ResampleMethod::kCellAverage:
      return "cell-average";
    case ResampleMethod::kNone:
      return "none";
  }
  return "auto";
}

std::optional<ResampleMethod> ResampleMethodFromString(std::string_view s) {
  for (auto m : {ResampleMethod::kAuto, ResampleMethod::kLinear, ResampleMethod::kCellAverage,
                 ResampleMethod::kNone})
    if (s == ToString(m)) return m;
  return std::nullopt;
}

bool ResampleOptions::IsValid(std::string* error) const {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    *error = fmt::format("rate_hz is {}, expected a positive rate", rate_hz);
    return false;
  }
  if (method == ResampleMethod::kNone) {
    *error = "method 'none' is a result, not an option; use 'auto'";
    return false;
  }
  return true;
}

Status ValidateTrace(std::span<const double> t, std::span<const double> v, std::string_view what) {
  if (t.size() != v.size())
    return InvalidArgumentError(
        fmt::format("{}: {} time stamps but {} values, expected equal "
                    "lengths",
                    what, t.size(), v.size()));
  if (t.size() < 2)
    return FailedPreconditionError(
        fmt::format("{}: {} sample(s), expected at least 2", what, t.size()));
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]))
      return DataError(fmt::format("{}: time[{}] is {}, expected a finite time", what, i, t[i]));
    if (!std::isfinite(v[i]))
      return DataError(fmt::format("{}: value[{}] is {}, expected a finite number", what, i, v[i]));
    if (i > 0 && !(t[i] > t[i - 1]))
      return DataError(
          fmt::format("{}: time[{}] = {} s does not exceed time[{}] = {} s, expected "
                      "strictly increasing time",
                      what, i, t[i], i - 1, t[i - 1]));
  }
  return Status::Ok();
}

namespace {

// Piecewise-linear interpolant with its running integral, evaluated at increasing times.
class Interpolant {
 public:
  Interpolant(std::span<const double> t, std::span<const double> v) : t_(t), v_(v) {
    cumulative_.resize(t.size());
    cumulative_[0] = 0.0;
    for (std::size_t i = 1; i < t.size(); ++i)
      cumulative_[i] = cumulative_[i - 1] + 0.5 * (v[i] + v[i - 1]) * (t[i] - t[i - 1]);
  }
  // Segment j with t_j <= x <= t_{j+1}; `hint` advances monotonically.
  std::size_t Segment(double x, std::size_t* hint) const {
    std::size_t j = *hint;
    while (j + 2 < t_.size() && t_[j + 1] < x) ++j;
    *hint = j;
    return j;
  }
  double Value(double x, std::size_t* hint) const {
    if (x <= t_.front()) return v_.front();
    if (x >= t_.back()) return v_.back();
    const std::size_t j = Segment(x, hint);
    const double w = (x - t_[j]) / (t_[j + 1] - t_[j]);
    return v_[j] + w * (v_[j + 1] - v_[j]);
  }
  // Integral from t_0 to x (x clipped to the data range).
  double Integral(double x, std::size_t* hint) const {
    if (x <= t_.front()) return 0.0;
    if (x >= t_.back()) return cumulative_.back();
    const std::size_t j = Segment(x, hint);
    std::size_t h = j;
    const double fx = Value(x, &h);
    return cumulative_[j] + 0.5 * (v_[j] + fx) * (x - t_[j]);
  }

 private:
  std::span<const double> t_;
  std::span<const double> v_;
  std::vector<double> cumulative_;
};

}  // namespace

Result<UniformSeries> Resample(std::span<const double> t, std::span<const double> v,
                               const ResampleOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError("resample options: " + error);
  SOILBIN_RETURN_IF_ERROR(ValidateTrace(t, v));
  UniformSeries out;
  out.start_s = t.front();
  out.rate_hz = options.rate_hz;
  const double step = 1.0 / options.rate_hz;
  const auto n =
      static_cast<std::size_t>(std::floor((t.back() - t.front()) * options.rate_hz + 1e-6)) + 1;
  ResampleMethod method = options.method;
  if (method == ResampleMethod::kAuto) {
    bool on_grid = t.size() == n;
    for (std::size_t i = 0; on_grid && i < t.size(); ++i)
      on_grid = std::abs(t[i] - (t.front() + static_cast<double>(i) * step)) < 1e-3 * step;
    if (on_grid) {
      out.values.assign(v.begin(), v.end());
      out.method_used = ResampleMethod::kNone;
      return out;
    }
    std::vector<double> steps(t.size() - 1);
    for (std::size_t i = 1; i < t.size(); ++i) steps[i - 1] = t[i] - t[i - 1];
    auto mid = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
    std::nth_element(steps.begin(), mid, steps.end());
    method = *mid < 0.5 * step ? ResampleMethod::kCellAverage : ResampleMethod::kLinear;
  }
  out.method_used = method;
  out.values.resize(n);
  const Interpolant f(t, v);
  std::size_t hint = 0, hint_lo = 0, hint_hi = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double tk = t.front() + static_cast<double>(k) * step;
    if (method == ResampleMethod::kLinear) {
      out.values[k] = f.Value(tk, &hint);
    } else {
      const double lo = std::max(t.front(), tk - 0.5 * step);
      const double hi = std::min(t.back(), tk + 0.5 * step);
      if (hi - lo <= 0.0) {
        out.values[k] = f.Value(tk, &hint);
      } else {
        out.values[k] = (f.Integral(hi, &hint_hi) - f.Integral(lo, &hint_lo)) / (hi - lo);
      }
    }
  }
  return out;
}

}  // namespace soilbin::signal
