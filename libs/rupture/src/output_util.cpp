#include "output_util.h"

#include <fmt/format.h>

#include <cctype>
#include <cmath>

namespace soilbin::rupture::internal {

using nlohmann::json;

std::string Fmt(double v, int digits) {
  if (!std::isfinite(v)) return "";
  return fmt::format("{:.{}f}", v, digits);
}

std::string SafeName(std::string s) {
  for (char& c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  }
  return s.empty() ? "frame" : s;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
}

Stats MeanSd(const std::vector<double>& v) {
  Stats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / s.n;
  if (s.n > 1) {
    double ss = 0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / (s.n - 1));
  }
  return s;
}

json JsonNumber(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json RuptureJson(const profile::RuptureSummary& r) {
  return {{"area_mm2", r.area_mm2},
          {"area_sd_mm2", r.area_sd_mm2},
          {"width_mm", r.width_mm},
          {"depth_mm", r.depth_mm},
          {"x_left_mm", r.x_left_mm},
          {"x_right_mm", r.x_right_mm},
          {"x_deepest_mm", r.x_deepest_mm},
          {"z_deepest_mm", r.z_deepest_mm},
          {"surface",
           {{"intercept_mm", r.surface.intercept_mm},
            {"slope", r.surface.slope},
            {"residual_sd_mm", r.surface.residual_sd_mm},
            {"points", r.surface.num_points},
            {"inliers", r.surface.num_inliers}}},
          {"profile_points", r.num_profile_points},
          {"boundary_points", r.boundary.size()}};
}

}  // namespace soilbin::rupture::internal
