// The resolution check of the soil bin (docs/resolution.md): one condition at a ladder of
// particle sizes, several seeds (packings) per size, and a verdict on whether the answer has
// stopped depending on the size.
//
// Per level (diameter d, tool width w = shank.thickness): the steady draft and the rupture area
// of every seed, their mean, SD, CV and standard error of the mean, against d / w.
// Extrapolation (Richardson, with the observed order as in Roache's grid-convergence index): on
// the three finest levels h1 < h2 < h3 (h = d) with means f1, f2, f3 and ratios r21 = h2 / h1,
// r32 = h3 / h2, the model f(h) = f0 + C h^p gives
//   e21 = f2 - f1, e32 = f3 - f2, sgn = sign(e32 / e21),
//   p = |ln|e32 / e21| + q(p)| / ln r21,  q(p) = ln((r21^p - sgn) / (r32^p - sgn))
// (solved by fixed-point iteration; q = 0 for a constant ratio, then p = ln(e32/e21) / ln r),
//   f0 = f1 + (f1 - f2) / (r21^p - 1),  the finest level's error E1 = |f1 - f0| / |f0|.
// Verdict, in this order:
//  1. fewer than three levels with a value: not judged;
//  2. both steps within the seed noise (|e| <= 2 sqrt(SE_a^2 + SE_b^2)): the ladder is flat
//     within the scatter; converged when the finest level's 2 SE / mean is within the tolerance
//     (the noise, not the size, limits it), else "noise-limited: more seeds";
//  3. the steps change sign (e32 / e21 < 0): non-monotone, not converged (no order);
//  4. the steps do not shrink toward the fine end (p <= 0): diverging, not converged;
//  5. otherwise converged when E1 <= tolerance; the size that reaches the tolerance is
//     h_tol = h1 (tol / E1)^(1/p) (the largest size within it: above h1 when converged).
#ifndef SOILBIN_SOIL_BIN_RESOLUTION_H_
#define SOILBIN_SOIL_BIN_RESOLUTION_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/soil_bin/soil_bin.h"

namespace soilbin::soil_bin {

// Mean, sample SD, CV and standard error of the finite values of `v`.
struct SeedStats {
  int n = 0;
  double mean = 0, sd = 0, cv = 0, se = 0;  // NaN where undefined (n < 1 or n < 2).
};
SeedStats StatsOf(const std::vector<double>& v);

enum class ConvergenceVerdict {
  kNotJudged,
  kConverged,
  kNoiseLimited,
  kNonMonotone,
  kDiverging,
  kNotConverged
};
const char* ToString(ConvergenceVerdict v);

struct Extrapolation {
  ConvergenceVerdict verdict = ConvergenceVerdict::kNotJudged;
  bool converged = false;
  double order = 0;               // p (NaN when not determined).
  double extrapolated = 0;        // f0 (NaN when not determined).
  double finest_error = 0;        // E1 (relative; NaN when not determined).
  double size_for_tolerance = 0;  // h_tol (NaN when not determined).
  std::string reason;             // One sentence for humans.
};

// The verdict on a ladder: h (sizes, any order, > 0), means and standard errors of the means
// (NaN mean: the level is skipped; SE 0 or NaN: no noise check), tolerance (relative, > 0).
Extrapolation ExtrapolateLadder(const std::vector<double>& h, const std::vector<double>& mean,
                                const std::vector<double>& se, double tolerance);

struct ResolutionOptions {
  std::vector<double> diameters;  // m; at least three distinct.
  std::vector<std::uint64_t> seeds = {1, 2, 3};
  Condition condition;
  double tolerance = 0.05;  // Relative.
  // Seed-to-seed CVs aimed at (the article bin's targets): each level reports the travel that
  // would reach them.
  double target_draft_cv = 0.02, target_rupture_cv = 0.05;
  int num_threads = 1;            // DEM threads per run.
  double checkpoint_every_s = 0;  // Each run's mid-run checkpoints (RunBinOptions); 0: none.
  bool progress = false;
  bool figure = true;
  bool IsValid(std::string* error) const;
};

struct ResolutionRun {
  double diameter = 0;
  std::uint64_t seed = 0;
  std::size_t particles = 0;
  bool steady_found = false, rupture_found = false;
  double draft_N = 0, rupture_mm2 = 0;  // NaN where not found; rupture: mean over sections.
  double rupture_section_sd_mm2 = 0;    // Section-to-section SD (NaN with one section).
  double bulk_density = 0;
  int domain_warnings = 0;
  double wall_seconds = 0;  // Bed (unless reused) + run.
};

struct ResolutionLevel {
  double diameter = 0;
  double size_ratio = 0;  // d / w.
  double coarse_graining_factor = 1;
  double particles = 0;  // Mean over the seeds.
  SeedStats draft, rupture;
  // Travel (m) for the target seed-to-seed CV, L (CV / CV_target)^2 with L the bin's travel: the
  // steady part averages over failure cycles that are independent from one packing to the next,
  // so the scatter of the mean falls as 1 / sqrt(travel) (an estimate; NaN without a CV).
  double draft_travel_for_target_m = 0, rupture_travel_for_target_m = 0;
  double wall_seconds = 0;  // Mean per seed.
};

struct ResolutionSummary {
  std::string bin;
  Condition condition;
  double tool_width = 0;  // m.
  double tolerance = 0;
  double travel = 0;  // m.
  double target_draft_cv = 0, target_rupture_cv = 0;
  std::vector<ResolutionRun> runs;
  std::vector<ResolutionLevel> levels;  // Coarse to fine.
  Extrapolation draft, rupture;
  std::vector<std::filesystem::path> outputs;
  std::string ToString() const;
};

// The level statistics and verdicts of a set of runs (no DEM; exposed for tests).
ResolutionSummary SummarizeRuns(const BinSettings& s, const std::vector<ResolutionRun>& runs,
                                const Condition& c, double tolerance, double target_draft_cv = 0.02,
                                double target_rupture_cv = 0.05);

// Runs the ladder: for every diameter and seed a bed (cached in bed_cache) and the condition,
// into out_dir/d<mm>_s<seed>/; writes resolution_runs.csv, resolution.csv, resolution.md,
// resolution.json and (with figure) resolution.png/.svg into out_dir. A run that fails is an
// error (the ladder needs every level).
Result<ResolutionSummary> RunResolutionStudy(const BinSettings& s, const ResolutionOptions& o,
                                             const std::filesystem::path& out_dir,
                                             const std::filesystem::path& bed_cache);

// Writes the tables, JSON and figure of `sum` (figure only when `figure`).
Status WriteResolutionOutputs(ResolutionSummary* sum, const std::filesystem::path& out_dir,
                              bool figure);

}  // namespace soilbin::soil_bin

#endif  // SOILBIN_SOIL_BIN_RESOLUTION_H_
