// Derringer–Suich desirability functions (Derringer & Suich, J. Qual. Technol. 12 (1980) 214).
//
// Each response y gets a desirability d ∈ [0, 1] from its limits L < U (same unit as y):
//   minimise   d = 1 for y ≤ L,   ((U − y)/(U − L))^s for L < y < U,   0 for y ≥ U
//   maximise   d = 0 for y ≤ L,   ((y − L)/(U − L))^s for L < y < U,   1 for y ≥ U
//   target T   d = ((y − L)/(T − L))^s for L ≤ y ≤ T,   ((U − y)/(U − T))^t for T < y ≤ U,
//              0 outside [L, U]                                      (L < T < U)
//   in range   d = 1 for L ≤ y ≤ U, 0 outside
// The shape exponents s, t > 0 bend the ramps (s < 1: lenient, s > 1: demanding; Design-Expert
// calls them "weights"). The overall desirability is the weighted geometric mean of the article's
// Eq. 3 with importances w_i > 0:
//   D = (Π d_i^{w_i})^{1/Σ w_i}
// so D = 0 as soon as one d_i = 0, and equal importances give the plain geometric mean.
#ifndef SOILBIN_STATS_DESIRABILITY_H_
#define SOILBIN_STATS_DESIRABILITY_H_

#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::stats {

enum class Goal { kMinimize, kMaximize, kTarget, kInRange };
const char* ToString(Goal goal);                  // "minimize", "maximize", "target", "in-range"
Result<Goal> GoalFromString(std::string_view s);  // Also accepts "minimise", "maximise".

struct DesirabilitySpec {
  Goal goal = Goal::kMaximize;
  double lower = 0.0;        // L
  double upper = 1.0;        // U
  double target = 0.5;       // T, kTarget only.
  double shape = 1.0;        // s: the ramp exponent (the lower ramp for kTarget).
  double upper_shape = 1.0;  // t: the upper ramp exponent, kTarget only.
  double importance = 1.0;   // w in Eq. 3.

  bool IsValid(std::string* error) const;
};

// d(y) for one response; `spec` must be valid (checked).
double Desirability(const DesirabilitySpec& spec, double y);

// D = (Π d_i^{w_i})^{1/Σ w_i}; the error names the invalid spec or a size mismatch.
Result<double> OverallDesirability(const std::vector<DesirabilitySpec>& specs,
                                   const std::vector<double>& responses);
// The same from already computed d_i (each in [0, 1]).
double CombineDesirabilities(const std::vector<double>& d, const std::vector<double>& importance);

}  // namespace soilbin::stats

#endif  // SOILBIN_STATS_DESIRABILITY_H_
