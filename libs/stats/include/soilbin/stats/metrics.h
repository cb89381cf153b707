// Validation metrics: how far a model's predictions are from paired measurements.
//
// For conditions i = 1..N with measured values y_i (optionally the replicate standard deviation
// s_i and replicate count n_i) and simulated values ŷ_i:
//
//   RE_i   = (ŷ_i − y_i) / y_i × 100 %            (the article's Eq. 2: relative to the
//   measurement) RE_i'  = (ŷ_i − y_i) / ŷ_i × 100 %            (ReDenominator::kSimulated: what the
//   article's
//                                                  published RE columns actually compute)
//   AARE   = (1/N) Σ |RE_i|
//   RMSE   = sqrt((1/N) Σ (ŷ_i − y_i)²)
//   MAE    = (1/N) Σ |ŷ_i − y_i|
//   bias   = (1/N) Σ (ŷ_i − y_i)
//   R²     = 1 − Σ (y_i − ŷ_i)² / Σ (y_i − ȳ)²     (the article's Eq. 1; can be negative)
//
// Uncertainty: where s_i and n_i are known, SE_i = s_i / sqrt(n_i) is the standard error of the
// measured mean and z_i = (ŷ_i − y_i) / SE_i is the residual in units of it. |z_i| ≲ 2 means the
// model is within measurement scatter; χ² = Σ z_i² over the rows that have an SE, with N_SE degrees
// of freedom, gives the p-value of "the model agrees within the uncertainty" (the simulated values
// are taken as exact; combining with a model's own scatter is the caller's job through
// `simulated_sd`).
//
// Every input problem (no rows, a NaN or infinite value, a zero denominator, a negative SD, n < 1)
// is an error naming the row; nothing is silently skipped. R² alone is undefined when all y are
// equal (one condition, say): ComputeMetrics then leaves r_squared empty and says why in
// r_squared_note, since the other metrics are still meaningful; RSquared() returns the error.
#ifndef SOILBIN_STATS_METRICS_H_
#define SOILBIN_STATS_METRICS_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::stats {

enum class ReDenominator {
  kMeasured,   // Eq. 2 as written: divide by the measurement.
  kSimulated,  // Divide by the simulated value (reproduces the article's published RE columns).
};
const char* ToString(ReDenominator d);  // "measured" / "simulated"
Result<ReDenominator> ReDenominatorFromString(std::string_view s);

// One condition: a measured mean with its scatter, and the model's value.
struct PairedValue {
  std::string
      label;  // How the row is named in errors and tables, e.g. "speed_mm_s=350 depth_mm=100".
  double measured = 0.0;
  double simulated = 0.0;
  std::optional<double> measured_sd;   // Replicate standard deviation (n − 1), same unit as y.
  std::optional<int> measured_n;       // Replicate count.
  std::optional<double> simulated_sd;  // The model's run-to-run scatter, if known.
  std::optional<int> simulated_n;      // Number of model runs behind `simulated`.
};

struct MetricsOptions {
  ReDenominator denominator = ReDenominator::kMeasured;
  bool IsValid(std::string* error) const;
};

struct RowMetrics {
  double residual = 0.0;  // ŷ − y.
  double re_pct = 0.0;    // With the chosen denominator.
  // sqrt(SE_meas² + SE_sim²), where each part is present; absent when no SD is known.
  std::optional<double> standard_error;
  std::optional<double> z;  // residual / standard_error.
};

struct ValidationMetrics {
  ReDenominator denominator = ReDenominator::kMeasured;
  std::vector<RowMetrics> rows;  // Same order as the input.
  int n = 0;
  double aare_pct = 0.0;
  double rmse = 0.0;
  double mae = 0.0;
  double mean_bias = 0.0;
  std::optional<double> r_squared;  // Empty when Σ(y − ȳ)² = 0; see r_squared_note.
  std::string r_squared_note;
  // Uncertainty-aware summary over the rows that have a standard error.
  int n_with_se = 0;
  std::optional<double> chi_square;
  std::optional<double> chi_square_p;  // P(χ²_{n_with_se} ≥ chi_square).
  int n_beyond_2se = 0;
  int n_beyond_3se = 0;
};

// Single-value and vector forms, for callers that need one metric. They fail on the same inputs
// as ComputeMetrics, with the row index in the message.
Result<double> RelativeErrorPct(double measured, double simulated, ReDenominator denominator);
Result<double> Rmse(const std::vector<double>& measured, const std::vector<double>& simulated);
Result<double> RSquared(const std::vector<double>& measured, const std::vector<double>& simulated);

Result<ValidationMetrics> ComputeMetrics(const std::vector<PairedValue>& pairs,
                                         const MetricsOptions& options = {});

// Upper tail of the χ² distribution with `dof` degrees of freedom (dof ≥ 1).
double ChiSquareUpperTail(double x, int dof);

}  // namespace soilbin::stats

#endif  // SOILBIN_STATS_METRICS_H_
