#include "soilbin/signal/replicates.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace soilbin::signal {
namespace {

// Continued fraction for the regularised incomplete beta function (Lentz's method).
double BetaContinuedFraction(double a, double b, double x) {
  constexpr int kMaxIterations = 300;
  constexpr double kEps = 1e-15, kTiny = 1e-300;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0, d = 1.0 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kMaxIterations; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < kEps) break;
  }
  return h;
}

double RegularizedIncompleteBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double ln_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(ln_front);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

}  // namespace

double StudentTCdf(double t, double df) {
  const double x = df / (df + t * t);
  const double tail = 0.5 * RegularizedIncompleteBeta(0.5 * df, 0.5, x);
  return t >= 0.0 ? 1.0 - tail : tail;
}

double StudentTQuantile(double p, double df) {
  SOILBIN_CHECK(p > 0.0 && p < 1.0) << "p = " << p;
  SOILBIN_CHECK(df >= 1.0) << "df = " << df;
  // Bracket then bisect: the CDF is monotone, and 200 halvings exhaust double precision.
  double lo = -1.0, hi = 1.0;
  while (StudentTCdf(lo, df) > p) lo *= 2.0;
  while (StudentTCdf(hi, df) < p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * std::max(1.0, std::abs(hi)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (StudentTCdf(mid, df) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

bool ReplicateOptions::IsValid(std::string* error) const {
  if (!(alpha > 0.0 && alpha < 1.0)) {
    *error = fmt::format("alpha {}, expected in (0, 1)", alpha);
    return false;
  }
  if (!(min_relative_sd >= 0.0)) {
    *error = "min_relative_sd must be >= 0";
    return false;
  }
  return true;
}

Result<ReplicateSummary> AggregateReplicates(std::span<const double> x,
                                             const ReplicateOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError("replicate options: " + error);
  if (x.empty()) return FailedPreconditionError("no replicates, expected at least 1");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      return DataError(fmt::format("replicate {} is {}, expected a finite value", i + 1, x[i]));
  ReplicateSummary s;
  s.n = x.size();
  double sum = 0.0;
  for (double v : x) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  double ss = 0.0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.sd = s.n > 1 ? std::sqrt(ss / static_cast<double>(s.n - 1)) : 0.0;
  s.outlier.assign(s.n, false);
  s.score.assign(s.n, 0.0);
  if (s.n < 3) return s;
  const double others = static_cast<double>(s.n - 1);
  s.critical = StudentTQuantile(1.0 - options.alpha / 2.0, others - 1.0);
  for (std::size_t j = 0; j < s.n; ++j) {
    const double m = (sum - x[j]) / others;
    double sso = 0.0;
    for (std::size_t i = 0; i < s.n; ++i)
      if (i != j) sso += (x[i] - m) * (x[i] - m);
    const double sd = std::sqrt(sso / (others - 1.0));
    const double floor_sd = std::max(sd, options.min_relative_sd * std::abs(m));
    if (!(floor_sd > 0.0)) {
      s.score[j] = x[j] == m ? 0.0 : std::numeric_limits<double>::infinity();
    } else {
      s.score[j] = std::abs(x[j] - m) / (floor_sd * std::sqrt(1.0 + 1.0 / others));
    }
    s.outlier[j] = s.score[j] > s.critical;
  }
  return s;
}

}  // namespace soilbin::signal
