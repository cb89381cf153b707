#include "soilbin/profile/envelope.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

namespace soilbin::profile {

bool EnvelopeOptions::IsValid(std::string* error) const {
  if (!(bin_mm > 0) || !std::isfinite(bin_mm)) {
    *error = fmt::format("bin_mm must be > 0, got {}", bin_mm);
    return false;
  }
  if (!std::isfinite(z_offset_mm)) {
    *error = "z_offset_mm must be finite";
    return false;
  }
  if (min_points_per_bin < 1) {
    *error = fmt::format("min_points_per_bin must be >= 1, got {}", min_points_per_bin);
    return false;
  }
  if (std::isfinite(x_min_mm) && std::isfinite(x_max_mm) && !(x_max_mm > x_min_mm)) {
    *error = fmt::format("x_max_mm ({}) must exceed x_min_mm ({})", x_max_mm, x_min_mm);
    return false;
  }
  return true;
}

Result<std::vector<ProfilePoint>> UpperEnvelope(const std::vector<ProfilePoint>& cloud,
                                                const EnvelopeOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError("envelope options: " + error);
  if (cloud.empty()) return InvalidArgumentError("envelope: the point cloud is empty");
  double lo = options.x_min_mm, hi = options.x_max_mm;
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    double cmin = std::numeric_limits<double>::infinity(), cmax = -cmin;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const auto& p = cloud[i];
      if (!std::isfinite(p.x_mm) || !std::isfinite(p.z_mm)) {
        return DataError(
            fmt::format("envelope: point {} is not finite ({}, {})", i, p.x_mm, p.z_mm));
      }
      cmin = std::min(cmin, p.x_mm);
      cmax = std::max(cmax, p.x_mm);
    }
    if (!std::isfinite(lo)) lo = cmin;
    if (!std::isfinite(hi)) hi = cmax + 1e-9;
  }
  const auto bins = static_cast<std::size_t>(std::ceil((hi - lo) / options.bin_mm));
  if (bins == 0) return DataError("envelope: the points span no x range");
  if (bins > 10'000'000) return InvalidArgumentError("envelope: more than 10^7 bins; raise bin_mm");
  std::vector<double> top(bins, -std::numeric_limits<double>::infinity());
  std::vector<int> count(bins, 0);
  for (const auto& p : cloud) {
    if (!std::isfinite(p.x_mm) || !std::isfinite(p.z_mm)) {
      return DataError(fmt::format("envelope: a point is not finite ({}, {})", p.x_mm, p.z_mm));
    }
    if (p.x_mm < lo || p.x_mm >= hi) continue;
    const auto k = std::min(bins - 1, static_cast<std::size_t>((p.x_mm - lo) / options.bin_mm));
    top[k] = std::max(top[k], p.z_mm);
    ++count[k];
  }
  std::vector<ProfilePoint> out;
  for (std::size_t k = 0; k < bins; ++k) {
    if (count[k] < options.min_points_per_bin) continue;
    out.push_back(
        {lo + (static_cast<double>(k) + 0.5) * options.bin_mm, top[k] + options.z_offset_mm});
  }
  if (out.empty()) {
    return DataError(
        fmt::format("envelope: no bin has {} or more points", options.min_points_per_bin));
  }
  return out;
}

}  // namespace soilbin::profile
