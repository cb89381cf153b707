// soilbin-optimize's work (docs/soilbin-optimize.md): a response surface per response fitted to
// its data table, the Derringer-Suich overall desirability D = (Π d_i^{w_i})^{1/Σ w_i} (the
// article's Eq. 3) maximised over the factor box (stats::MaximizeDesirability), and the outputs
// written atomically into one folder: optimum.json, local_optima.csv, per response
// <name>_coefficients.csv, <name>_anova.csv, <name>_report.txt and, with two or more factors,
// desirability_grid.csv/.dat and the gnuplot script desirability_contour.gp.
#ifndef SOILBIN_OPTIMIZE_SOLVE_H_
#define SOILBIN_OPTIMIZE_SOLVE_H_

#include <filesystem>
#include <ostream>
#include <string>

#include "soilbin/core/status.h"
#include "soilbin/optimize/problem.h"

namespace soilbin::optimize {

struct SolveOptions {
  std::filesystem::path out_dir = "optimize";
  std::string problem_name;             // Recorded as "problem" in optimum.json.
  std::ostream* fit_reports = nullptr;  // Each fit's text report also goes here (--print).
};

// Factor ranges that the problem does not give are the union of the observed ranges of the data;
// desirability limits not given are the observed range of each response. Errors name the
// problem, the response or the table (kInvalidArgument for an unusable problem).
Status SolveAndWrite(Problem problem, const SolveOptions& options);

}  // namespace soilbin::optimize

#endif  // SOILBIN_OPTIMIZE_SOLVE_H_
