// The optimisation problem of soilbin-optimize: which factors span the search box, which
// responses are fitted (a response surface per response, from its own data table) and the
// Derringer-Suich desirability of each (goal, limits L/T/U, shapes s/t, importance w_i of the
// article's Eq. 3). The file format is data_schema/optimize_problem.schema.json (JSON or YAML,
// loaded by io/config_file.h, so every error names the file, line and column), documented in
// docs/soilbin-optimize.md. Data paths are relative to the problem file.
#ifndef SOILBIN_OPTIMIZE_PROBLEM_H_
#define SOILBIN_OPTIMIZE_PROBLEM_H_

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/stats/design.h"
#include "soilbin/stats/desirability.h"
#include "soilbin/stats/optimize.h"
#include "soilbin/stats/response_surface.h"

namespace soilbin::optimize {

struct ResponseSpec {
  std::string name;
  std::filesystem::path data;  // Resolved against the problem file's folder.
  std::string column;          // Response column of `data` (default: name).
  stats::FitOptions fit;
  stats::DesirabilitySpec desirability;
  bool lower_given = false;  // Else L is the observed minimum of the column.
  bool upper_given = false;  // Else U is the observed maximum.
};

struct Problem {
  std::vector<stats::Factor> factors;  // Ranges may be filled from the data.
  std::vector<bool> range_given;       // Per factor: low and high were given.
  std::vector<ResponseSpec> responses;
  stats::OptimizeOptions options;
  int grid_points = 101;
  std::string grid_x, grid_y;  // Factor names of the contour map's axes ("" = first, second).
  std::vector<std::vector<double>> evaluate;  // Factor settings (natural units) to report D at.
  std::vector<std::map<std::string, double>> evaluate_responses;  // Response values to rate.
};

// Parses a problem (JSON when `syntax_json`, else YAML) named `source`. Errors: kParseError with
// "FILE:LINE:COLUMN: key.path: what was expected".
Result<Problem> ParseProblem(std::string_view text, const std::filesystem::path& source,
                             bool syntax_json = true);
// Reads and parses a problem file (JSON for .json, YAML otherwise).
Result<Problem> LoadProblem(const std::filesystem::path& path);

}  // namespace soilbin::optimize

#endif  // SOILBIN_OPTIMIZE_PROBLEM_H_
