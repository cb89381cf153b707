#include "soilbin/stats/metrics.h"

#include <fmt/format.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>

namespace soilbin::stats {

const char* ToString(ReDenominator d) {
  switch (d) {
    case ReDenominator::kMeasured:
      return "measured";
    case ReDenominator::kSimulated:
      return "simulated";
  }
  return "unknown";
}

Result<ReDenominator> ReDenominatorFromString(std::string_view s) {
  if (s == "measured") return ReDenominator::kMeasured;
  if (s == "simulated") return ReDenominator::kSimulated;
  return InvalidArgumentError(
      fmt::format("unknown RE denominator '{}', expected 'measured' or 'simulated'", s));
}

bool MetricsOptions::IsValid(std::string* error) const {
  if (denominator != ReDenominator::kMeasured && denominator != ReDenominator::kSimulated) {
    if (error) *error = "denominator must be kMeasured or kSimulated";
    return false;
  }
  return true;
}

namespace {

std::string RowName(const std::vector<PairedValue>& pairs, std::size_t i) {
  if (i < pairs.size() && !pairs[i].label.empty())
    return fmt::format("row {} ({})", i + 1, pairs[i].label);
  return fmt::format("row {}", i + 1);
}

Status CheckFinite(double v, const char* what, const std::string& row) {
  if (!std::isfinite(v))
    return DataError(fmt::format("{}: {} is {}, expected a finite number", row, what, v));
  return Status::Ok();
}

Status CheckSizes(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size())
    return InvalidArgumentError(fmt::format(
        "{} measured values but {} simulated values, expected pairs", a.size(), b.size()));
  if (a.empty()) return FailedPreconditionError("no pairs of values, expected at least one");
  for (std::size_t i = 0; i < a.size(); ++i) {
    SOILBIN_RETURN_IF_ERROR(CheckFinite(a[i], "the measured value", fmt::format("row {}", i + 1)));
    SOILBIN_RETURN_IF_ERROR(CheckFinite(b[i], "the simulated value", fmt::format("row {}", i + 1)));
  }
  return Status::Ok();
}

}  // namespace

Result<double> RelativeErrorPct(double measured, double simulated, ReDenominator denominator) {
  if (!std::isfinite(measured) || !std::isfinite(simulated))
    return DataError(
        fmt::format("relative error of measured {} and simulated {}: expected finite values",
                    measured, simulated));
  const double denom = denominator == ReDenominator::kMeasured ? measured : simulated;
  if (denom == 0.0)
    return DataError(fmt::format("relative error: the {} value is 0, so RE is undefined",
                                 ToString(denominator)));
  return (simulated - measured) / denom * 100.0;
}

Result<double> Rmse(const std::vector<double>& measured, const std::vector<double>& simulated) {
  SOILBIN_RETURN_IF_ERROR(CheckSizes(measured, simulated));
  double ss = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const double r = simulated[i] - measured[i];
    ss += r * r;
  }
  return std::sqrt(ss / static_cast<double>(measured.size()));
}

Result<double> RSquared(const std::vector<double>& measured, const std::vector<double>& simulated) {
  SOILBIN_RETURN_IF_ERROR(CheckSizes(measured, simulated));
  double mean = 0.0;
  for (double y : measured) mean += y;
  mean /= static_cast<double>(measured.size());
  double ss_res = 0.0;
  double ss_tot = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    ss_res += (measured[i] - simulated[i]) * (measured[i] - simulated[i]);
    ss_tot += (measured[i] - mean) * (measured[i] - mean);
  }
  if (ss_tot == 0.0)
    return DataError(
        fmt::format("R²: all {} measured values equal {}, so Σ(y − ȳ)² = 0 and R² is undefined",
                    measured.size(), mean));
  return 1.0 - ss_res / ss_tot;
}

double ChiSquareUpperTail(double x, int dof) {
  SOILBIN_CHECK_GE(dof, 1);
  if (x <= 0.0) return 1.0;
  const boost::math::chi_squared dist(static_cast<double>(dof));
  return boost::math::cdf(boost::math::complement(dist, x));
}

Result<ValidationMetrics> ComputeMetrics(const std::vector<PairedValue>& pairs,
                                         const MetricsOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  if (pairs.empty())
    return FailedPreconditionError("no conditions to compare, expected at least one");

  ValidationMetrics m;
  m.denominator = options.denominator;
  m.n = static_cast<int>(pairs.size());
  m.rows.reserve(pairs.size());
  std::vector<double> measured;
  std::vector<double> simulated;
  double chi2 = 0.0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const PairedValue& p = pairs[i];
    const std::string row = RowName(pairs, i);
    SOILBIN_RETURN_IF_ERROR(CheckFinite(p.measured, "the measured value", row));
    SOILBIN_RETURN_IF_ERROR(CheckFinite(p.simulated, "the simulated value", row));
    RowMetrics r;
    r.residual = p.simulated - p.measured;
    auto re = RelativeErrorPct(p.measured, p.simulated, options.denominator);
    if (!re.ok()) return re.status().WithContext(row);
    r.re_pct = *re;

    // Standard error of each mean that has a scatter estimate.
    double variance = 0.0;
    bool has_se = false;
    auto add_part = [&](const std::optional<double>& sd, const std::optional<int>& n,
                        const char* what) -> Status {
      if (!sd.has_value()) return Status::Ok();
      if (!std::isfinite(*sd) || *sd < 0.0)
        return DataError(
            fmt::format("{}: {} SD is {}, expected a finite value ≥ 0", row, what, *sd));
      const int count = n.value_or(1);
      if (count < 1)
        return DataError(
            fmt::format("{}: {} replicate count is {}, expected ≥ 1", row, what, count));
      variance += (*sd) * (*sd) / static_cast<double>(count);
      has_se = true;
      return Status::Ok();
    };
    SOILBIN_RETURN_IF_ERROR(add_part(p.measured_sd, p.measured_n, "measured"));
    SOILBIN_RETURN_IF_ERROR(add_part(p.simulated_sd, p.simulated_n, "simulated"));
    if (has_se && variance > 0.0) {
      r.standard_error = std::sqrt(variance);
      r.z = r.residual / *r.standard_error;
      chi2 += (*r.z) * (*r.z);
      ++m.n_with_se;
      if (std::abs(*r.z) > 2.0) ++m.n_beyond_2se;
      if (std::abs(*r.z) > 3.0) ++m.n_beyond_3se;
    }
    measured.push_back(p.measured);
    simulated.push_back(p.simulated);
    m.aare_pct += std::abs(r.re_pct);
    m.mae += std::abs(r.residual);
    m.mean_bias += r.residual;
    m.rows.push_back(r);
  }
  const double n = static_cast<double>(pairs.size());
  m.aare_pct /= n;
  m.mae /= n;
  m.mean_bias /= n;
  SOILBIN_ASSIGN_OR_RETURN(m.rmse, Rmse(measured, simulated));
  auto r_squared = RSquared(measured, simulated);
  if (r_squared.ok()) {
    m.r_squared = *r_squared;
  } else {
    m.r_squared_note = r_squared.status().message();
  }
  if (m.n_with_se > 0) {
    m.chi_square = chi2;
    m.chi_square_p = ChiSquareUpperTail(chi2, m.n_with_se);
  }
  return m;
}

}  // namespace soilbin::stats
