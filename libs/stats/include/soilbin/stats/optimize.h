// Multi-response optimisation: maximise the overall desirability D (desirability.h) of several
// fitted response surfaces (response_surface.h) over the factor box.
//
// Every surface must be fitted on the same factors (names and ranges); the search box is each
// factor's [low, high] (coded [−1, 1]). D(x) = (Π d_i(ŷ_i(x))^{w_i})^{1/Σw_i} is piecewise smooth
// with flat regions (where some d_i is 0 or 1), so the search is multi-start: a full grid of
// scan_points^k points (capped, see below) is evaluated, the best `starts`/2 distinct grid points
// and `starts`/2 uniformly random points (seeded std::mt19937_64) start a box-constrained
// Nelder–Mead simplex (coordinates clamped to the box) that is restarted once from its result.
// Distinct local optima (coded distance > 1e-3) are returned best first. Ties in D (e.g. a
// plateau where D = 1) are broken by the lowest coded distance to the box centre, so the answer
// is reproducible.
#ifndef SOILBIN_STATS_OPTIMIZE_H_
#define SOILBIN_STATS_OPTIMIZE_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/stats/desirability.h"
#include "soilbin/stats/response_surface.h"

namespace soilbin::stats {

struct OptimizeOptions {
  int starts = 20;             // Local searches (≥ 1).
  std::uint64_t seed = 1;      // For the random starts.
  int scan_points = 41;        // Per factor for the start scan; the scan holds at most 1e6 points.
  int max_evaluations = 4000;  // Per local search.
  double tolerance = 1e-12;    // Simplex stops when the spread of D over its vertices is below.

  bool IsValid(std::string* error) const;
};

// D and its parts at one point.
struct DesirabilityPoint {
  std::vector<double> coded;
  std::vector<double> natural;
  std::vector<double> responses;       // ŷ_i.
  std::vector<double> desirabilities;  // d_i.
  double overall = 0.0;                // D.
};

struct OptimizeSummary {
  DesirabilityPoint best;
  std::vector<DesirabilityPoint> local_optima;  // Distinct, best first (best is the first).
  int evaluations = 0;
  int starts = 0;
};

// Evaluates D at a natural-unit point (inside the box or not: the surfaces extrapolate).
Result<DesirabilityPoint> EvaluateDesirability(const std::vector<const ResponseSurface*>& surfaces,
                                               const std::vector<DesirabilitySpec>& specs,
                                               const std::vector<double>& natural);

Result<OptimizeSummary> MaximizeDesirability(const std::vector<const ResponseSurface*>& surfaces,
                                             const std::vector<DesirabilitySpec>& specs,
                                             const OptimizeOptions& options = {});

// D on a regular nx × ny grid over factors fx (columns) and fy (rows), the other factors held at
// `fixed_natural` (size k; entries fx and fy ignored). For contour maps like the article's Fig. 6.
struct DesirabilityGrid {
  int factor_x = 0;
  int factor_y = 1;
  std::vector<double> x;                  // Natural units, nx values.
  std::vector<double> y;                  // Natural units, ny values.
  std::vector<DesirabilityPoint> points;  // Row-major: points[iy * nx + ix].
};
Result<DesirabilityGrid> EvaluateDesirabilityGrid(
    const std::vector<const ResponseSurface*>& surfaces, const std::vector<DesirabilitySpec>& specs,
    int factor_x, int factor_y, int nx, int ny, const std::vector<double>& fixed_natural);

}  // namespace soilbin::stats

#endif  // SOILBIN_STATS_OPTIMIZE_H_
