#include "soilbin/stats/desirability.h"

#include <fmt/format.h>

#include <cmath>

namespace soilbin::stats {

const char* ToString(Goal goal) {
  switch (goal) {
    case Goal::kMinimize:
      return "minimize";
    case Goal::kMaximize:
      return "maximize";
    case Goal::kTarget:
      return "target";
    case Goal::kInRange:
      return "in-range";
  }
  return "unknown";
}

Result<Goal> GoalFromString(std::string_view s) {
  if (s == "minimize" || s == "minimise") return Goal::kMinimize;
  if (s == "maximize" || s == "maximise") return Goal::kMaximize;
  if (s == "target") return Goal::kTarget;
  if (s == "in-range") return Goal::kInRange;
  return InvalidArgumentError(
      fmt::format("unknown goal '{}', expected minimize, maximize, target or in-range", s));
}

bool DesirabilitySpec::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  if (!std::isfinite(lower) || !std::isfinite(upper)) return fail("limits must be finite");
  if (!(lower < upper))
    return fail(
        fmt::format("the lower limit ({}) must be below the upper limit ({})", lower, upper));
  if (goal == Goal::kTarget && !(lower < target && target < upper))
    return fail(fmt::format("the target ({}) must lie strictly between the limits ({}, {})", target,
                            lower, upper));
  if (!(shape > 0.0 && std::isfinite(shape)))
    return fail(fmt::format("the shape exponent must be > 0, got {}", shape));
  if (!(upper_shape > 0.0 && std::isfinite(upper_shape)))
    return fail(fmt::format("the upper shape exponent must be > 0, got {}", upper_shape));
  if (!(importance > 0.0 && std::isfinite(importance)))
    return fail(fmt::format("the importance must be > 0, got {}", importance));
  return true;
}

double Desirability(const DesirabilitySpec& spec, double y) {
  std::string error;
  SOILBIN_CHECK(spec.IsValid(&error)) << error;
  if (std::isnan(y)) return 0.0;
  const double L = spec.lower;
  const double U = spec.upper;
  switch (spec.goal) {
    case Goal::kMinimize:
      if (y <= L) return 1.0;
      if (y >= U) return 0.0;
      return std::pow((U - y) / (U - L), spec.shape);
    case Goal::kMaximize:
      if (y <= L) return 0.0;
      if (y >= U) return 1.0;
      return std::pow((y - L) / (U - L), spec.shape);
    case Goal::kTarget:
      if (y < L || y > U) return 0.0;
      if (y <= spec.target) return std::pow((y - L) / (spec.target - L), spec.shape);
      return std::pow((U - y) / (U - spec.target), spec.upper_shape);
    case Goal::kInRange:
      return (y >= L && y <= U) ? 1.0 : 0.0;
  }
  return 0.0;
}

double CombineDesirabilities(const std::vector<double>& d, const std::vector<double>& importance) {
  SOILBIN_CHECK_EQ(d.size(), importance.size());
  SOILBIN_CHECK(!d.empty());
  double log_sum = 0.0;
  double w_sum = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    SOILBIN_CHECK(d[i] >= 0.0 && d[i] <= 1.0) << d[i];
    if (d[i] == 0.0) return 0.0;
    log_sum += importance[i] * std::log(d[i]);
    w_sum += importance[i];
  }
  return std::exp(log_sum / w_sum);
}

Result<double> OverallDesirability(const std::vector<DesirabilitySpec>& specs,
                                   const std::vector<double>& responses) {
  if (specs.empty()) return InvalidArgumentError("no desirability specifications");
  if (specs.size() != responses.size())
    return InvalidArgumentError(
        fmt::format("{} specifications for {} responses", specs.size(), responses.size()));
  std::vector<double> d, w;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    std::string error;
    if (!specs[i].IsValid(&error))
      return InvalidArgumentError(fmt::format("response {}: {}", i + 1, error));
    d.push_back(Desirability(specs[i], responses[i]));
    w.push_back(specs[i].importance);
  }
  return CombineDesirabilities(d, w);
}

}  // namespace soilbin::stats
