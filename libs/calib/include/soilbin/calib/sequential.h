// Direct calibration: bounded least squares on the target residuals with Ceres Solver, the
// model behind a surrogate refined where the optimiser goes (sequential design, in the spirit of
// efficient global optimisation, Jones et al. 1998, with a least-squares acquisition).
//
//   minimise  ½ Σ_i r_i(x)² + ½ ρ ‖x − x_0‖²      over the coded box  −1 ≤ x_k ≤ 1,
//   r_i(x) = (ŝ_i(x) − T_i) / s_i                (problem.h; ŝ_i: RBF surrogate, surrogate.h)
// The small ρ (default 1e-4) picks, among the many x that hit the targets when there are more
// parameters than targets, the one nearest the current best run x_0, so the search moves as
// little as the targets require. Ceres's trust-region Levenberg–Marquardt with parameter bounds
// and the surrogate's exact gradient solves it from several starts (the best runs and the box
// centre).
//
// Loop:
//  1. initial design: a maximin Latin hypercube of `initial_runs` points (default k + 2);
//  2. fit the surrogates on every run so far; solve; the minimiser is the next run. When it lies
//     within `min_distance` (coded, default 0.002) of a run already made, the surrogate has nothing
//     left to learn there, so the next run is instead the candidate farthest from all runs among
//     those whose predicted residual is within a factor of 4 of the best (a space-filling step);
//  3. run the model there (up to `batch_size` distinct minimisers per round, run as one batch);
//  4. stop when a run's max_i |RE_i| ≤ 100·problem.tolerance % (that run is the answer, confirmed
//     by the model, not by the surrogate), or at `max_runs`.
#ifndef SOILBIN_CALIB_SEQUENTIAL_H_
#define SOILBIN_CALIB_SEQUENTIAL_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "soilbin/calib/problem.h"
#include "soilbin/calib/response_model.h"
#include "soilbin/calib/surrogate.h"
#include "soilbin/core/status.h"

namespace soilbin::calib {

struct SequentialOptions {
  int initial_runs = 0;  // 0: k + 2.
  int max_runs = 40;
  int batch_size = 1;  // Runs per round (parallel DEM).
  double regularisation = 1e-4;
  double min_distance = 0.002;  // Coded.
  int starts = 6;
  std::uint64_t seed = 1;
  bool progress = false;  // One line per round on stderr.

  bool IsValid(std::string* error) const;
};

// Ceres on a fitted surrogate only (no model runs): the minimiser in coded free units.
struct SurrogateSolution {
  std::vector<double> coded;
  std::vector<double> predicted;
  double cost = 0.0;  // ½ Σ r_i² at the minimiser (without the regularisation).
};
Result<SurrogateSolution> SolveOnSurrogate(const CalibrationProblem& problem,
                                           const MultiSurrogate& surrogate,
                                           const std::vector<std::vector<double>>& starts,
                                           const std::vector<double>& anchor,
                                           double regularisation);

struct SequentialRound {
  int runs_so_far = 0;
  bool exploration = false;
  std::vector<double> coded;
  std::vector<double> responses;
  double max_abs_re_pct = 0.0;
};

struct SequentialSummary {
  bool converged = false;
  std::string termination;
  std::vector<std::vector<double>> points;  // Full natural vectors of every run, in order.
  Eigen::MatrixXd responses;                // runs × targets.
  std::vector<SequentialRound> rounds;      // Every run after the initial design.
  int best_run = -1;                        // Index of the run with the smallest max |RE|.
  std::vector<double> chosen;               // Full natural vector of best_run.
  std::vector<double> responses_at_chosen;
  std::vector<double> relative_error_pct;
  int model_runs = 0;
  double model_wall_seconds = 0.0;
  double wall_seconds = 0.0;
};

Result<SequentialSummary> RunSequentialCalibration(const CalibrationProblem& problem,
                                                   ResponseModel* model,
                                                   const SequentialOptions& options);

// The first run index (1-based count of runs) at which max |RE| ≤ `pct`; −1 if never.
int RunsToReach(const CalibrationProblem& problem, const Eigen::MatrixXd& responses, double pct);

}  // namespace soilbin::calib

#endif  // SOILBIN_CALIB_SEQUENTIAL_H_
