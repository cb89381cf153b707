// Soil strength from the lab's tests (soil_strength.h).
#include "soilbin/tine/soil_strength.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "soilbin/core/numbers.h"
#include "soilbin/io/csv_table.h"

namespace soilbin::tine {

Result<MohrCoulombFit> FitMohrCoulomb(const std::vector<double>& sigma,
                                      const std::vector<double>& tau) {
  if (sigma.size() != tau.size())
    return InvalidArgumentError("direct shear: as many normal as shear stresses are needed");
  const int n = static_cast<int>(sigma.size());
  if (n < 2) return FailedPreconditionError("direct shear: at least two specimens are needed");
  double mx = 0, my = 0;
  for (int i = 0; i < n; ++i) {
    mx += sigma[i];
    my += tau[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0, syy = 0;
  for (int i = 0; i < n; ++i) {
    sxx += (sigma[i] - mx) * (sigma[i] - mx);
    sxy += (sigma[i] - mx) * (tau[i] - my);
    syy += (tau[i] - my) * (tau[i] - my);
  }
  if (!(sxx > 0))
    return FailedPreconditionError(
        "direct shear: the specimens need at least two different normal stresses");
  const double slope = sxy / sxx;
  if (slope < 0)
    return DataError(
        "direct shear: the shear strength falls with the normal stress (negative friction)");
  MohrCoulombFit fit;
  fit.num_points = n;
  fit.cohesion = my - slope * mx;
  fit.friction_angle_deg = std::atan(slope) / kRadPerDeg;
  double sse = 0;
  for (int i = 0; i < n; ++i) {
    const double e = tau[i] - (fit.cohesion + slope * sigma[i]);
    sse += e * e;
  }
  fit.r_squared = syy > 0 ? 1.0 - sse / syy : 1.0;
  if (n > 2) {
    const double s = std::sqrt(sse / (n - 2));
    const double se_slope = s / std::sqrt(sxx);
    fit.cohesion_se = s * std::sqrt(1.0 / n + mx * mx / sxx);
    fit.friction_angle_se_deg =
        se_slope / (1.0 + slope * slope) / kRadPerDeg;  // dφ = d(tanφ)·cos²φ.
  } else {
    fit.cohesion_se = std::numeric_limits<double>::quiet_NaN();
    fit.friction_angle_se_deg = std::numeric_limits<double>::quiet_NaN();
  }
  return fit;
}

Result<MohrCoulombFit> ReadDirectShear(const std::filesystem::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(io::CsvTable t, io::ReadCsvFile(path));
  SOILBIN_ASSIGN_OR_RETURN(std::size_t cs, t.ColumnIndex("normal_stress_kPa"));
  SOILBIN_ASSIGN_OR_RETURN(std::size_t ct, t.ColumnIndex("shear_stress_kPa"));
  std::vector<double> sigma, tau;
  for (std::size_t r = 0; r < t.num_rows(); ++r) {
    SOILBIN_ASSIGN_OR_RETURN(double s, t.Number(r, cs));
    SOILBIN_ASSIGN_OR_RETURN(double x, t.Number(r, ct));
    if (s < 0 || x < 0) return DataError(fmt::format("{}: stresses must be >= 0 kPa", t.Where(r)));
    sigma.push_back(s * 1000.0);
    tau.push_back(x * 1000.0);
  }
  auto fit = FitMohrCoulomb(sigma, tau);
  if (!fit.ok()) return fit.status().WithContext(path.string());
  return fit;
}

BearingFactors CircularBearingFactors(double friction_angle_deg) {
  BearingFactors f;
  const double phi = friction_angle_deg * kRadPerDeg;
  const double tp = std::tan(phi);
  const double t = std::tan(std::numbers::pi / 4 + phi / 2);
  f.n_q = std::exp(std::numbers::pi * tp) * t * t;
  f.n_c = phi < 1e-6 ? std::numbers::pi + 2.0 : (f.n_q - 1.0) / tp;
  f.n_gamma = 2.0 * (f.n_q + 1.0) * tp;
  f.s_c = 1.0 + f.n_q / f.n_c;
  f.s_q = 1.0 + tp;
  f.s_gamma = 0.6;
  return f;
}

double CohesionUpperBound(double stress, double friction_angle_deg, double unit_weight,
                          double diameter, double depth) {
  const BearingFactors f = CircularBearingFactors(friction_angle_deg);
  const double frictional =
      f.s_q * f.n_q * unit_weight * depth + 0.5 * f.s_gamma * unit_weight * diameter * f.n_gamma;
  return (stress - frictional) / (f.s_c * f.n_c);
}

}  // namespace soilbin::tine
