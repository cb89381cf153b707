// Aggregation of replicate runs of one condition (speed, depth) and the replicate outlier flag.
//
// mean = (1/n) sum x_i; sd = sqrt(sum (x_i - mean)^2 / (n - 1)) (0 for n = 1).
// Outlier rule (leave-one-out prediction interval, n >= 3): for replicate j let m_j and s_j be the
// mean and SD of the other n - 1 replicates and s'_j = max(s_j, min_relative_sd * |m_j|) (a floor
// so that two siblings that agree by chance do not condemn a third). Replicate j disagrees when
//   |x_j - m_j| / (s'_j * sqrt(1 + 1/(n - 1))) > t_{1 - alpha/2, n - 2},
// the two-sided Student-t quantile: x_j lies outside the (1 - alpha) prediction interval that the
// others' scatter gives for one more replicate. With n < 3 no replicate can be judged.
#ifndef SOILBIN_SIGNAL_REPLICATES_H_
#define SOILBIN_SIGNAL_REPLICATES_H_

#include <span>
#include <string>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::signal {

struct ReplicateOptions {
  double alpha = 0.05;
  double min_relative_sd = 0.01;
  bool IsValid(std::string* error) const;
};

struct ReplicateSummary {
  std::size_t n = 0;
  double mean = 0.0;
  double sd = 0.0;            // n - 1 denominator.
  std::vector<bool> outlier;  // Per input value.
  std::vector<double> score;  // |x_j - m_j| / (s'_j sqrt(1 + 1/(n-1))); 0 when n < 3.
  double critical = 0.0;      // t_{1 - alpha/2, n - 2}; 0 when n < 3.
};

Result<ReplicateSummary> AggregateReplicates(std::span<const double> values,
                                             const ReplicateOptions& options = {});

// Student-t distribution (exposed for tests): CDF and quantile for df >= 1.
double StudentTCdf(double t, double df);
double StudentTQuantile(double p, double df);

}  // namespace soilbin::signal

#endif  // SOILBIN_SIGNAL_REPLICATES_H_
